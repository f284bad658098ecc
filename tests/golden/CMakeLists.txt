# Golden result hashes (issue 15, item 5): five small studies through the real binary, every
# result file's SHA-256 against hashes.txt. About 10 s of CPU in the Release build; label `long`
# so the sanitizer pass skips it (CI's Release pass runs it).
add_test(NAME golden_hashes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden.sh $<TARGET_FILE:mightysim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(golden_hashes PROPERTIES LABELS long TIMEOUT 900)
