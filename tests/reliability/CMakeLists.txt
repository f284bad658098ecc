# Reliability tests (docs/reliability.md): the bad-input corpus (tests/data/bad), fault tests
# (kill -9 and resume, unwritable output, a failing write, concurrent studies), scale, and
# regression tests of the parser bugs they found. The first three run the real binary as child
# processes. Suites named *Long carry the label `long` (several seconds to minutes): the
# sanitizer pass skips them.
set(reliability_defs MIGHTYSIM_BINARY="$<TARGET_FILE:mightysim>"
                     MIGHTYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(name bad_inputs faults scale parsers)
  add_executable(reliability_${name}_tests ${name}_test.cpp)
  target_link_libraries(reliability_${name}_tests PRIVATE GTest::gtest_main fmt::fmt
                                                          nlohmann_json::nlohmann_json)
  target_compile_definitions(reliability_${name}_tests PRIVATE ${reliability_defs})
  add_dependencies(reliability_${name}_tests mightysim)
  gtest_discover_tests(reliability_${name}_tests TEST_FILTER "-*Long.*"
                       PROPERTIES TIMEOUT 600)
  gtest_discover_tests(reliability_${name}_tests TEST_FILTER "*Long.*"
                       PROPERTIES LABELS long TIMEOUT 1800)
endforeach()
target_link_libraries(reliability_parsers_tests PRIVATE mightysim::lib mightysim::results)
