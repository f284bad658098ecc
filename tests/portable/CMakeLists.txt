# The portable build against this one (issue 15, item 4): label `portable`, run in CI's Release
# pass (scripts/test.sh builds the `portable` preset first), skipped by the sanitizer pass.
add_test(NAME portable_results_identical
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/portable.sh $<TARGET_FILE:mightysim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(portable_results_identical PROPERTIES LABELS portable TIMEOUT 1200)
