# Writes OUT, a C++ source defining sectornav::tools::program_version(), from
# VERSION and the git commit of SOURCE_DIR; rewrites it only when it changes,
# so that a build at the same commit compiles nothing.
execute_process(
  COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE commit
  ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "no git")
endif()
set(text "// Written by tools/version.cmake at build time.\n#include \"cli/common.hpp\"\n\nconst char* sectornav::tools::program_version() { return \"${VERSION} (${commit})\"; }\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
