# sectors: features, visibility regions, the sector overlay and SectorMap
# queries. CGAL is used only in the three translation units marked below;
# its types never appear in a public header.
# Exact numbers: CGAL's reference-counted Gmpq rather than GMP's C++ classes
# (mpq_class copies deeply: a sixth of the build went to copying rationals).
set(CGAL_WITH_GMPXX OFF CACHE BOOL "Use GMP's C++ classes in CGAL" FORCE)
find_package(CGAL REQUIRED)
add_library(sectornav_sectors
  src/line_of_sight.cpp   # Occluders, ScannabilityOracle
  src/sector_queries.cpp  # SectorMap's queries (expected features, ellipses)
  src/visibility.cpp      # CGAL: visibility regions
  src/sector_map.cpp      # CGAL: SectorMap::build (the sweep overlay) and locate
  src/overlay_fig4.cpp    # CGAL: the paper's Fig. 4 overlay (the reference)
)
add_library(sectornav::sectors ALIAS sectornav_sectors)
target_include_directories(sectornav_sectors PUBLIC include)
target_link_libraries(sectornav_sectors PUBLIC sectornav::core PRIVATE CGAL::CGAL sectornav_warnings)
# The exact kernel's lazy evaluation is made thread-safe with std::call_once
# when CGAL believes threads are in use; that costs about a sixth of the run
# time here. Sector construction is single-threaded and its CGAL objects never
# leave this library, so the thread-safety is switched off for it.
target_compile_definitions(sectornav_sectors PRIVATE CGAL_HAS_NO_THREADS CGAL_DO_NOT_USE_BOOST_MP)
# The exact kernel is allocation-bound: every lazy number and construction
# is a small heap node, and glibc's allocator spends a third of the sector
# build in malloc and free (the 100-room floor: 4.0-6.0 s with it, 2.6-2.7 s
# with tcmalloc). Every program that links this library links tcmalloc, which
# then serves the whole process.
if(SECTORNAV_TCMALLOC)
  target_link_libraries(sectornav_sectors INTERFACE ${SECTORNAV_TCMALLOC_LIBRARY})
endif()
# g++ 12 reports false "may be used uninitialized" warnings inside CGAL's own
# headers (Polygon_2, Lazy kernel) at -O2; they are not in our code.
set_source_files_properties(src/visibility.cpp src/sector_map.cpp src/overlay_fig4.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
