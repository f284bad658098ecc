# Runs one libFuzzer target for a bounded time (the CTest tests labelled `fuzz`).
#   cmake -DFUZZER=exe -DSEEDS=src/fuzz/corpus/T -DWORK=build/fuzz/fuzz-work/T -DSECONDS=30 -P run_fuzzer.cmake
# New inputs go to WORK/corpus (a writable copy in the build tree; the seed folder in the source
# tree is only read, so it may be read-only), crashes to WORK/artifacts/.
file(MAKE_DIRECTORY "${WORK}/corpus" "${WORK}/artifacts")
if(NOT DEFINED SECONDS)
  set(SECONDS 30)
endif()
execute_process(
  COMMAND "${FUZZER}" -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
          -print_final_stats=1 "-artifact_prefix=${WORK}/artifacts/" "${WORK}/corpus" "${SEEDS}"
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (status ${status}); the input is in ${WORK}/artifacts/")
endif()
