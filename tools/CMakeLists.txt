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

# Everything the subcommands share: rendering (render/), file formats
# (formats/), studies and reports (batch/), backends (backends/), the command
# line's helpers (cli/). The tests link it.
add_library(sectornav_tools_lib STATIC ${SECTORNAV_VERSION_CPP}
            cli/common.cpp cli/command.cpp
            render/opencv_canvas.cpp render/style.cpp render/draw.cpp render/run_scene.cpp
            render/run_video.cpp render/report_tracks.cpp
            formats/geojson.cpp formats/run_json.cpp formats/map_io.cpp
            batch/run_stats.cpp batch/study.cpp batch/report.cpp
            backends/robots.cpp backends/run_exec.cpp backends/global_trial.cpp)
target_include_directories(sectornav_tools_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(sectornav_tools_lib sectornav_version)
target_link_libraries(sectornav_tools_lib PUBLIC sectornav::scenario sectornav::sectors sectornav::sim sectornav::arcos sectornav::nav nlohmann_json::nlohmann_json
                      CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio PRIVATE yaml-cpp sectornav_warnings)

# One file per subcommand, each registering itself (cli/command.hpp): they are
# compiled into the program itself, so that the linker keeps every one.
file(GLOB SECTORNAV_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(sectornav main.cpp ${SECTORNAV_COMMANDS})
target_link_libraries(sectornav PRIVATE sectornav_tools_lib CLI11::CLI11 sectornav_warnings)
# The report's plotting script is read from the source tree.
target_compile_definitions(sectornav_tools_lib PRIVATE SECTORNAV_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
