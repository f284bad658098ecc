add_executable(engine_tests
  allocation_test.cpp
  cells_test.cpp
  fitness_functions_test.cpp
  fitness_test.cpp
  kinematics_test.cpp
  listing_state_test.cpp
  network_test.cpp
  pso_test.cpp
  pso_variants_test.cpp
  reference_model_test.cpp
  training_test.cpp
)
target_link_libraries(engine_tests PRIVATE mightysim::experiment mightysim::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# The train and evaluate commands, end to end through the real binary.
add_executable(engine_cli_tests cli_test.cpp)
target_link_libraries(engine_cli_tests PRIVATE mightysim::gtest_main)
target_compile_definitions(engine_cli_tests PRIVATE MIGHTYSIM_BIN="$<TARGET_FILE:mightysim>"
                                                   MIGHTYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(engine_cli_tests mightysim)
gtest_discover_tests(engine_cli_tests DISCOVERY_TIMEOUT 60)

# The listing profile against the listing's own code, built out of tree from ../shared.
add_executable(listing_oracle_tests listing_oracle_test.cpp)
target_link_libraries(listing_oracle_tests PRIVATE mightysim::gtest_main)
target_compile_definitions(listing_oracle_tests PRIVATE MIGHTYSIM_BIN="$<TARGET_FILE:mightysim>"
                                                       MIGHTYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(listing_oracle_tests mightysim)
gtest_discover_tests(listing_oracle_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
