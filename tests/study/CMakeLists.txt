# Study runner tests. Unit tests go through the library; the CLI tests run the built binary as
# separate processes (kill -9, concurrent runs, shards). Those with "Long" in their suite name
# run whole tiny studies and carry the label `long` (the sanitizer pass skips it).
add_executable(study_config_tests study_config_test.cpp)
target_link_libraries(study_config_tests PRIVATE mightysim::lib GTest::gtest_main)
gtest_discover_tests(study_config_tests)

add_executable(study_cli_tests study_cli_test.cpp)
target_link_libraries(study_cli_tests PRIVATE GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(study_cli_tests PRIVATE MIGHTYSIM_BINARY="$<TARGET_FILE:mightysim>"
                                                   MIGHTYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(study_cli_tests mightysim)
gtest_discover_tests(study_cli_tests TEST_FILTER "StudyCli.*")
gtest_discover_tests(study_cli_tests TEST_FILTER "StudyCliLong.*" PROPERTIES LABELS long)
