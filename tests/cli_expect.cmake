# Runs CMD with ARGS ('|'-separated); checks the exit status and that stdout+stderr match REGEX.
string(REPLACE "|" ";" ARGS "${ARGS}")
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 600)
if(NOT code EQUAL EXPECT)
  message(FATAL_ERROR "exit status ${code}, expected ${EXPECT}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}'\nstdout:\n${out}\nstderr:\n${err}")
endif()
