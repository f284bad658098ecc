# Reliability tests (docs/reliability.md): the bad-input corpus (tests/data/bad), fault tests
# (fault injection points and resume, processes racing on one folder, kill -9, unwritable
# output, a failing write, concurrent studies), scale, and regression tests of the parser bugs
# they found. All but the last run the real binary as child processes.
foreach(name bad_inputs faults scale parsers)
  add_executable(reliability_${name}_tests ${name}_test.cpp)
  target_link_libraries(reliability_${name}_tests PRIVATE mightysim_test_support mightysim::gtest_main
                                                          nlohmann_json::nlohmann_json)
  add_dependencies(reliability_${name}_tests mightysim)
endforeach()
target_link_libraries(reliability_parsers_tests PRIVATE mightysim::options mightysim::experiment mightysim::results)
target_link_libraries(reliability_faults_tests PRIVATE mightysim::core)

mightysim_add_tests(reliability_bad_inputs_tests "*" "" 600)
mightysim_add_tests(reliability_parsers_tests "*" "" 600)
mightysim_add_tests(reliability_scale_tests "*" "long;scale" 1800)
mightysim_add_tests(reliability_faults_tests "StudyFaults.*:StudyFolderRace.*" "concurrency" 600)
mightysim_add_tests(reliability_faults_tests "*StudyFaultPointsLong.*:StudyFolderRaceLong.*"
                    "long;concurrency" 1800)
mightysim_add_tests(reliability_faults_tests "StudyFaultsRandomKillLong.*" "long;release-only"
                    1800)
