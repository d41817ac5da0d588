# Fails when a file under DIR includes a header matching FORBID (a regex of
# include paths; default: the simulator, Box2D, the ARCOS backend and the
# scenario file — what nav/ must not see).
if(NOT FORBID)
  set(FORBID "sectornav/sim/|sectornav/arcos/|box2d/|scenario/")
endif()
file(GLOB_RECURSE files "${DIR}/*.cpp" "${DIR}/*.hpp")
if(NOT files)
  message(FATAL_ERROR "no sources under ${DIR}")
endif()
foreach(f IN LISTS files)
  file(STRINGS "${f}" hits REGEX "#include [<\"](${FORBID})")
  if(hits)
    message(FATAL_ERROR "${f} includes what its module may not use: ${hits}")
  endif()
endforeach()
list(LENGTH files n)
message(STATUS "${n} files of ${DIR} checked")
