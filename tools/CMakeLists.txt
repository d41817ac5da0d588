# tools: the sectornav command line, rendering (OpenCV, only here), exports.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The program's version with the commit it is built from, refreshed at every build.
set(SECTORNAV_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(sectornav_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${SECTORNAV_VERSION_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${SECTORNAV_VERSION_CPP}
  COMMENT "sectornav version"
  VERBATIM)

# The scenario file: one file read into every module's definitions.
add_library(sectornav_scenario STATIC scenario/scenario.cpp)
add_library(sectornav::scenario ALIAS sectornav_scenario)
target_include_directories(sectornav_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sectornav_scenario PUBLIC sectornav::sim sectornav::nav sectornav::core
                      PRIVATE yaml-cpp sectornav_warnings)

add_library(sectornav_tools_lib STATIC ${SECTORNAV_VERSION_CPP} src/opencv_canvas.cpp src/style.cpp src/draw.cpp src/geojson.cpp src/cmd_sectors.cpp
            src/cmd_sim.cpp src/cmd_localize.cpp src/cmd_run.cpp src/run_json.cpp src/cmd_batch.cpp
            src/run_scene.cpp src/run_video.cpp src/cmd_report.cpp src/run_stats.cpp src/report_tracks.cpp
            src/map_io.cpp src/cmd_map.cpp)
target_include_directories(sectornav_tools_lib PUBLIC src)
add_dependencies(sectornav_tools_lib sectornav_version)
target_link_libraries(sectornav_tools_lib PUBLIC sectornav::scenario sectornav::sectors sectornav::sim sectornav::arcos sectornav::nav nlohmann_json::nlohmann_json
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio PRIVATE yaml-cpp sectornav_warnings)

add_executable(sectornav src/main.cpp)
target_link_libraries(sectornav PRIVATE sectornav_tools_lib CLI11::CLI11 sectornav_warnings)
# The report's plotting script is read from the source tree.
target_compile_definitions(sectornav_tools_lib PRIVATE SECTORNAV_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
