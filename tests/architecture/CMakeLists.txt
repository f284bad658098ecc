# The dependency rule of docs/architecture.md: no module includes a header of a module that is
# not below it (cmake/check_module_includes.cmake holds the table).
add_test(NAME module_includes
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_module_includes.cmake)
# The check can fail: a core header that includes the results module is refused, by name.
add_test(NAME module_includes_refuses
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DONLY_DIR=tests/architecture/bad_core -DONLY_MODULE=core
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_module_includes.cmake)
set_tests_properties(module_includes_refuses PROPERTIES
  PASS_REGULAR_EXPRESSION "tests/architecture/bad_core/wrong_include.hpp \\(module core\\) includes mightysim/results/reader.hpp \\(module results\\)")
# Boost.Program_options outside apps/ is refused, by name.
add_test(NAME module_includes_refuses_program_options
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DONLY_DIR=tests/architecture/bad_experiment -DONLY_MODULE=experiment
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_module_includes.cmake)
set_tests_properties(module_includes_refuses_program_options PROPERTIES
  PASS_REGULAR_EXPRESSION "tests/architecture/bad_experiment/parses_options.hpp \\(module experiment\\) includes Boost.Program_options; only apps/ may")
