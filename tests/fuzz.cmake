# Builds the ARCOS packet-reader fuzzer with clang and runs it for a fixed
# number of iterations on the seed corpus (a copy, so the tree stays clean).
# -DSOURCE=<project root> -DBINARY=<work dir> -DRUNS=<n>
find_program(CLANGXX NAMES clang++ clang++-14 REQUIRED)
set(exe ${BINARY}/fuzz_arcos)
execute_process(
  COMMAND ${CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${SOURCE}/robot/include -I${SOURCE}/core/include
          ${SOURCE}/tests/fuzz/fuzz_arcos.cpp ${SOURCE}/robot/src/arcos.cpp -o ${exe}
  RESULT_VARIABLE built)
if(NOT built EQUAL 0)
  message(FATAL_ERROR "building the fuzzer failed")
endif()
file(REMOVE_RECURSE ${BINARY}/fuzz_corpus)
file(COPY ${SOURCE}/tests/fuzz/corpus/ DESTINATION ${BINARY}/fuzz_corpus)
execute_process(COMMAND ${exe} -runs=${RUNS} -seed=1 -max_len=512 ${BINARY}/fuzz_corpus
                RESULT_VARIABLE ran)
if(NOT ran EQUAL 0)
  message(FATAL_ERROR "the fuzzer found a failure (exit ${ran})")
endif()
