# sim: the Box2D world, the drive and slip model, the acoustic sonar and the
# simulated Robot backend. Uses core, robot and Box2D (only here).
find_package(box2d REQUIRED)
add_library(sectornav_sim src/world_def.cpp src/acoustic_sonar.cpp src/drive.cpp src/world.cpp src/sim_robot.cpp src/arcos_server.cpp)
add_library(sectornav::sim ALIAS sectornav_sim)
target_include_directories(sectornav_sim PUBLIC include)
target_link_libraries(sectornav_sim PUBLIC sectornav::robot sectornav::arcos PRIVATE box2d::box2d sectornav_warnings)
