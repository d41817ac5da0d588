# nav: belief and motion model, scan features, localizers, planner, navigator.
# Uses core, sectors, the robot interface and Eigen — never sim.
add_library(sectornav_nav src/belief.cpp src/scan_features.cpp src/sector_localizer.cpp src/mcl.cpp)
add_library(sectornav::nav ALIAS sectornav_nav)
target_include_directories(sectornav_nav PUBLIC include)
target_link_libraries(sectornav_nav PUBLIC sectornav::sectors sectornav::robot sectornav::core Eigen3::Eigen
                      PRIVATE sectornav_warnings)
