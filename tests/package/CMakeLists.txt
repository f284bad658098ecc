# The installed CMake package used by a downstream project (tests/package/package.sh); label
# `package`: the Release pass only (scripts/test.sh).
add_test(NAME package_downstream
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_CXX_COMPILER})
set_tests_properties(package_downstream PROPERTIES LABELS package TIMEOUT 300)
