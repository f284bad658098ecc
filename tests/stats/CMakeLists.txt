# Unit tests of the statistics library, with reference values from SciPy
# (reference/make_reference.py), and tests of the `mightysim stats` command line.
add_executable(stats_unit_tests
  anova_effect_test.cpp
  bootstrap_series_test.cpp
  compare_test.cpp
  data_reader_test.cpp
  descriptive_test.cpp
  paper_test.cpp
  power_test.cpp
  rank_tests_test.cpp
  two_sample_test.cpp
)
target_include_directories(stats_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stats_unit_tests PRIVATE mightysim::stats mightysim::gtest_main)
gtest_discover_tests(stats_unit_tests)

if(TARGET mightysim)
  add_executable(stats_cli_tests cli_test.cpp)
  target_link_libraries(stats_cli_tests PRIVATE mightysim::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(stats_cli_tests PRIVATE
    MIGHTYSIM_BIN="$<TARGET_FILE:mightysim>"
    STATS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_dependencies(stats_cli_tests mightysim)
  gtest_discover_tests(stats_cli_tests)
endif()
