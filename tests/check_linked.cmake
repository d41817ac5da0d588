# Fails unless the program FILE loads the shared library whose name contains LIB.
execute_process(COMMAND ldd "${FILE}" OUTPUT_VARIABLE out RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ldd ${FILE} failed (${rc})")
endif()
if(NOT out MATCHES "${LIB}")
  message(FATAL_ERROR "${FILE} does not load ${LIB}:\n${out}")
endif()
message(STATUS "${FILE} loads ${LIB}")
