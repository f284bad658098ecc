# `mightysim slurm` (docs/cluster.md). slurm_script_tests need no Slurm: the command's
# arguments, the scripts it writes, and those scripts run by bash as Slurm would run them.
# slurm_cluster_tests submit the scripts to a real single-node Slurm that scripts/slurm-local.sh
# starts for them (the fixture slurm_cluster, stopped even when a test fails); they carry the
# label `slurm`, run in the Release pass only (the asan preset excludes the label) and need the
# Debian packages slurm-wlm and munge (scripts/install-deps.sh).
add_library(mightysim_slurm_test_support STATIC support.cpp)
target_link_libraries(mightysim_slurm_test_support PUBLIC mightysim_test_support
                                                          nlohmann_json::nlohmann_json)

add_executable(slurm_script_tests script_test.cpp sha256_test.cpp)
target_link_libraries(slurm_script_tests PRIVATE mightysim::experiment mightysim_slurm_test_support
                                                 mightysim::gtest_main)
add_dependencies(slurm_script_tests mightysim)
mightysim_add_tests(slurm_script_tests "*" "" 300)

option(MIGHTYSIM_SLURM_TESTS "Test mightysim slurm against a local Slurm cluster (label slurm)" ON)
if(MIGHTYSIM_SLURM_TESTS)
  # The cluster's folder (config, state, logs, pid files) in the build tree.
  set(slurm_cluster_dir ${CMAKE_CURRENT_BINARY_DIR}/cluster)
  set(slurm_local ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh)
  add_executable(slurm_cluster_tests cluster_test.cpp)
  target_link_libraries(slurm_cluster_tests PRIVATE mightysim_slurm_test_support
                                                    mightysim::gtest_main)
  target_compile_definitions(slurm_cluster_tests PRIVATE MIGHTYSIM_SLURM_DIR="${slurm_cluster_dir}")
  add_dependencies(slurm_cluster_tests mightysim)

  # A cluster left behind by an interrupted earlier run is stopped first.
  add_test(NAME slurm_cluster_start
           COMMAND bash -c "bash \"$0\" stop >/dev/null 2>&1; exec bash \"$0\" start" ${slurm_local})
  add_test(NAME slurm_cluster_stop COMMAND bash ${slurm_local} stop)
  set_tests_properties(slurm_cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster)
  set_tests_properties(slurm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster)
  set_tests_properties(slurm_cluster_start slurm_cluster_stop PROPERTIES
    LABELS slurm RESOURCE_LOCK slurm_cluster TIMEOUT 180
    ENVIRONMENT MIGHTYSIM_SLURM_DIR=${slurm_cluster_dir})
  gtest_discover_tests(slurm_cluster_tests DISCOVERY_TIMEOUT 60 PROPERTIES
    LABELS slurm FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster TIMEOUT 300)
endif()
