# report/viewer.html in a real headless Chromium (Debian's `chromium`, installed by
# scripts/install-deps.sh): a real small study, its report, the page's DOM after the animation and
# its screenshot against the trial files (tests/viewer/viewer_test.py). About 40 s, mostly
# Chromium's start-up; label `browser` (the Release pass only).
add_test(NAME viewer_browser
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.py $<TARGET_FILE:mightysim>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(viewer_browser PROPERTIES LABELS browser TIMEOUT 600)
