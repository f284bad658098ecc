# mightysim export --format iohprofiler on two real studies, read back by an independent reader
# (tests/export/iohprofiler_reader.py); a few seconds in the Release build.
add_test(NAME iohprofiler_export
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/export.sh $<TARGET_FILE:mightysim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(iohprofiler_export PROPERTIES TIMEOUT 600)
