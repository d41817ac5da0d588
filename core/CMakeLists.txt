# core: value types, the map, units, the sonar's definition. Uses Eigen.
add_library(sectornav_core src/geometry.cpp src/features.cpp src/rng.cpp src/map.cpp src/units.cpp src/floorplan.cpp src/stats.cpp src/simplify.cpp src/length_text.cpp src/ray_cast.cpp src/region_grid.cpp)
add_library(sectornav::core ALIAS sectornav_core)
target_include_directories(sectornav_core PUBLIC include)
target_link_libraries(sectornav_core PUBLIC Eigen3::Eigen PRIVATE sectornav_warnings)
