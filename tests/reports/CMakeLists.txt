# Tests of reports/ and of the results-folder reader. Some run the mightysim binary (a real
# small study, the exit status of `report`) and rsvg-convert (librsvg2-bin) on the figures.
find_package(ZLIB REQUIRED)
add_executable(reports_tests
  markup_test.cpp
  plot_test.cpp
  report_test.cpp
  many_conditions_test.cpp
  study_section_test.cpp
  test_support.cpp
  viewer_test.cpp
)
target_link_libraries(reports_tests PRIVATE mightysim::reports mightysim::results mightysim::stats fmt::fmt
                                            nlohmann_json::nlohmann_json ZLIB::ZLIB mightysim::gtest_main)
target_compile_definitions(reports_tests PRIVATE MIGHTYSIM_EXE="$<TARGET_FILE:mightysim>"
                                                 MIGHTYSIM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(reports_tests mightysim)
gtest_discover_tests(reports_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
