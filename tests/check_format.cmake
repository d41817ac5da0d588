# Fails when any C++ source of the project is not clang-format clean.
find_program(CLANG_FORMAT clang-format REQUIRED)
file(GLOB_RECURSE files ${ROOT}/core/*.[ch]pp ${ROOT}/sectors/*.[ch]pp ${ROOT}/tools/*.[ch]pp
     ${ROOT}/tests/*.[ch]pp ${ROOT}/bench/*.[ch]pp ${ROOT}/robot/*.[ch]pp ${ROOT}/arcos/*.[ch]pp ${ROOT}/sim/*.[ch]pp
     ${ROOT}/nav/*.[ch]pp)
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${files} RESULT_VARIABLE code
                ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "clang-format differences:\n${err}")
endif()
