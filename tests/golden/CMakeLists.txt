# Golden result hashes (issue 15, item 5): five small studies through the real binary, every
# result file's SHA-256 against hashes.txt. About 15 s in the Release build; the sanitizer pass
# (MIGHTYSIM_TEST_BUDGET=small) checks three of the five (golden.sh).
add_test(NAME golden_hashes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh $<TARGET_FILE:mightysim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(golden_hashes PROPERTIES LABELS long TIMEOUT 900)
