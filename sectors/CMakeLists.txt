# sectors: features, visibility regions, the sector overlay and SectorMap
# queries. CGAL is used only in the three translation units marked below;
# its types never appear in a public header.
find_package(CGAL REQUIRED)
add_library(sectornav_sectors
  src/features.cpp
  src/sector_map.cpp
  src/visibility.cpp  # CGAL
  src/overlay.cpp     # CGAL
  src/reference.cpp   # CGAL
)
add_library(sectornav::sectors ALIAS sectornav_sectors)
target_include_directories(sectornav_sectors PUBLIC include)
target_link_libraries(sectornav_sectors PUBLIC sectornav::core PRIVATE CGAL::CGAL sectornav_warnings)
# The exact kernel's lazy evaluation is made thread-safe with std::call_once
# when CGAL believes threads are in use; that costs about a sixth of the run
# time here. Sector construction is single-threaded and its CGAL objects never
# leave this library, so the thread-safety is switched off for it.
target_compile_definitions(sectornav_sectors PRIVATE CGAL_HAS_NO_THREADS)
# g++ 12 reports false "may be used uninitialized" warnings inside CGAL's own
# headers (Polygon_2, Lazy kernel) at -O2; they are not in our code.
set_source_files_properties(src/visibility.cpp src/overlay.cpp src/reference.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
