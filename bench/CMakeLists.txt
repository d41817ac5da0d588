find_package(benchmark REQUIRED)
add_executable(bench_sectors bench_sectors.cpp)
target_link_libraries(bench_sectors PRIVATE sectornav::scenario sectornav::sectors benchmark::benchmark sectornav_warnings)
target_compile_definitions(bench_sectors PRIVATE SECTORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE sectornav::scenario sectornav::sim benchmark::benchmark sectornav_warnings)
target_compile_definitions(bench_sim PRIVATE SECTORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_nav bench_nav.cpp)
target_link_libraries(bench_nav PRIVATE sectornav::scenario sectornav::nav sectornav::sim benchmark::benchmark sectornav_warnings)
target_compile_definitions(bench_nav PRIVATE SECTORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_navigation bench_navigation.cpp)
target_link_libraries(bench_navigation PRIVATE sectornav::scenario sectornav::nav sectornav::sim benchmark::benchmark sectornav_warnings)
target_compile_definitions(bench_navigation PRIVATE SECTORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_arcos bench_arcos.cpp)
target_link_libraries(bench_arcos PRIVATE sectornav::scenario sectornav::sim benchmark::benchmark sectornav_warnings)

add_executable(bench_maps bench_maps.cpp)
target_link_libraries(bench_maps PRIVATE sectornav_tools_lib benchmark::benchmark sectornav_warnings)

add_executable(bench_pictures bench_pictures.cpp)
target_link_libraries(bench_pictures PRIVATE sectornav_tools_lib benchmark::benchmark sectornav_warnings)
target_compile_definitions(bench_pictures PRIVATE SECTORNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
