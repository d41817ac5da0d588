cmake_minimum_required(VERSION 3.20)
project(sectornav VERSION 0.1.0 LANGUAGES CXX)

# sectornav: sonar-based indoor navigation with scannable sectors.
# Module folders and the direction of their dependencies are fixed in
# docs/design.md: core <- sectors, robot <- sim; everything <- tools. CGAL is used only inside sectors/src.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SECTORNAV_WERROR "Treat warnings as errors" OFF)
option(SECTORNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SECTORNAV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SECTORNAV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SECTORNAV_TCMALLOC "Link the programs against tcmalloc (see sectors/CMakeLists.txt)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(sectornav_warnings INTERFACE)
target_compile_options(sectornav_warnings INTERFACE -Wall -Wextra -Wpedantic
                                                    $<$<BOOL:${SECTORNAV_WERROR}>:-Werror>)
if(SECTORNAV_SANITIZE)
  # -fno-sanitize=vptr: CGAL's arrangement DCEL downcasts its base records to
  # the extended types by design, which the vptr check reports inside CGAL.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
  # AddressSanitizer brings its own allocator.
  set(SECTORNAV_TCMALLOC OFF)
endif()
if(SECTORNAV_TCMALLOC)
  find_library(SECTORNAV_TCMALLOC_LIBRARY NAMES tcmalloc_minimal REQUIRED)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_subdirectory(core)
add_subdirectory(sectors)
add_subdirectory(robot)
add_subdirectory(arcos)
add_subdirectory(sim)
add_subdirectory(nav)
add_subdirectory(tools)

# nav/ never links sim/, Box2D or the ARCOS backend (docs/design.md): it sees
# a robot only through the Robot interface. Walk its link closure.
function(sectornav_check_no_sim target)
  get_target_property(libs ${target} LINK_LIBRARIES)
  foreach(lib IN LISTS libs)
    if(lib MATCHES "sectornav(::|_)(sim|arcos)|box2d")
      message(FATAL_ERROR "sectornav::nav links ${lib} through ${target}; nav may use only the Robot interface")
    endif()
    if(TARGET ${lib} AND lib MATCHES "^sectornav")
      sectornav_check_no_sim(${lib})
    endif()
  endforeach()
endfunction()
sectornav_check_no_sim(sectornav_nav)

if(SECTORNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SECTORNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
