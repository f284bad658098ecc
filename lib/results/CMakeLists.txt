# results: the results folder as the reports read it (manifest, provenance, trial files), with no
# part of the simulator, so that the reports link it alone. Uses world (Rect, PathPoint) and core.
add_library(mightysim_results src/reader.cpp)
add_library(mightysim::results ALIAS mightysim_results)
mightysim_package_library(mightysim_results)
target_link_libraries(mightysim_results PUBLIC mightysim::world mightysim::core PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
