include(GoogleTest)

# The test programs' own code is glue around the libraries, which keep -O3: at -O0 a large test
# file compiles in well under half the time (tests/reports/report_test.cpp: 44.7 s at -O3,
# 27.6 s at -O1, 17.1 s at -O0), and the suite runs no slower.
add_compile_options($<$<CONFIG:Release>:-O0>)

# main() of every test program: GoogleTest's, where a failed SetUpTestSuite fails the suite's
# tests instead of skipping them (support/gtest_main.cpp).
add_library(mightysim_gtest_main STATIC support/gtest_main.cpp)
add_library(mightysim::gtest_main ALIAS mightysim_gtest_main)
target_link_libraries(mightysim_gtest_main PUBLIC GTest::gtest)

# tests/support: running the real binary as a child process and checking results folders
# (tests/study, tests/reliability).
add_library(mightysim_test_support INTERFACE)
target_include_directories(mightysim_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(mightysim_test_support INTERFACE GTest::gtest fmt::fmt)
target_compile_definitions(mightysim_test_support INTERFACE
                           MIGHTYSIM_BINARY="$<TARGET_FILE:mightysim>"
                           MIGHTYSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Registers the tests of TARGET matching the GoogleTest FILTER with LABELS (a list, may be
# empty) and TIMEOUT seconds. Labels: `long` (whole studies, seconds to minutes), `concurrency`
# (study runner, locks, shards, resume, fault injection: also run under ThreadSanitizer),
# `release-only` (not in the sanitizer passes). scripts/test.sh says which pass runs what.
function(mightysim_add_tests target filter labels timeout)
  string(MAKE_C_IDENTIFIER "${target}_${filter}" list)
  gtest_discover_tests(${target} TEST_FILTER "${filter}" TEST_LIST ${list} DISCOVERY_TIMEOUT 60
                       NO_PRETTY_VALUES
                       PROPERTIES TIMEOUT ${timeout})
  if(labels)
    # gtest_discover_tests flattens a list given in PROPERTIES (LABELS "a;b" becomes LABELS a
    # and a property b), so the labels are set by a script CTest reads after the tests' list.
    set(script "${CMAKE_CURRENT_BINARY_DIR}/${list}_labels.cmake")
    file(WRITE "${script}"
         "if(${list})\n  set_tests_properties(\${${list}} PROPERTIES LABELS \"${labels}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
  endif()
endfunction()

# Unit tests of lib/ (engine).
add_subdirectory(lib)
# Unit tests of stats/ (statistics library and its CLI).
add_subdirectory(stats)
# Study runner: config, seeding, results folder, resume, shards, merge.
add_subdirectory(study)
# Reports: Markdown, CSV, SVG.
add_subdirectory(reports)
# Reliability: bad-input corpus, faults (fault injection, kill -9, failing writes, locks), scale.
add_subdirectory(reliability)
# Golden result hashes of small studies: the engine's behaviour, pinned bit for bit.
add_subdirectory(golden)
# The portable (x86-64-v2) build's result files against this build's.
add_subdirectory(portable)
# mightysim slurm: the scripts, and (label `slurm`) a real single-node Slurm cluster.
add_subdirectory(slurm)
# mightysim export --format iohprofiler, checked by an independent reader.
add_subdirectory(export)
# The module dependency rule (docs/architecture.md), checked on the sources.
add_subdirectory(architecture)
# report/viewer.html in a real headless Chromium (label `browser`).
add_subdirectory(viewer)
# The installed CMake package, built against by a downstream project (label `package`).
add_subdirectory(package)
