# arcos: the ARCOS protocol (codec), the byte transports (TCP, serial,
# pseudo-terminal) and ArcosRobot, the Robot backend over them. Uses robot
# (the interface it implements) and core.
add_library(sectornav_arcos src/codec.cpp src/transport.cpp src/arcos_robot.cpp)
add_library(sectornav::arcos ALIAS sectornav_arcos)
target_include_directories(sectornav_arcos PUBLIC include)
target_link_libraries(sectornav_arcos PUBLIC sectornav::robot PRIVATE sectornav_warnings)
