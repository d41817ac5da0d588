# nav: belief and motion model, scan features, localizers, the roadmap planner
# (OMPL) and the navigator loop. Uses core, sectors, the robot interface, Eigen
# and OMPL — never sim (tests/CMakeLists.txt checks the link line).
find_package(ompl REQUIRED)

add_library(sectornav_nav src/def_names.cpp src/belief.cpp src/scan_features.cpp src/localizer.cpp src/sector_localizer.cpp src/ekf_localizer.cpp src/mcl.cpp
            src/roadmap.cpp src/subgoal.cpp src/navigator.cpp src/obstacle_layer.cpp
            src/local_controller.cpp src/global_localizer.cpp src/likelihood_field.cpp src/expected_regions.cpp)
add_library(sectornav::nav ALIAS sectornav_nav)
target_include_directories(sectornav_nav PUBLIC include)
target_include_directories(sectornav_nav SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(sectornav_nav PUBLIC sectornav::sectors sectornav::robot sectornav::core Eigen3::Eigen
                      PRIVATE ${OMPL_LIBRARIES} sectornav_warnings)
