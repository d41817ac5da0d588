# robot: the Robot backend interface, robot descriptions and robot-level
# behaviours (motions, the 360-degree scan). Uses core only.
add_library(sectornav_robot src/description.cpp src/motion.cpp src/scan.cpp)
add_library(sectornav::robot ALIAS sectornav_robot)
target_include_directories(sectornav_robot PUBLIC include)
target_link_libraries(sectornav_robot PUBLIC sectornav::core PRIVATE sectornav_warnings)
