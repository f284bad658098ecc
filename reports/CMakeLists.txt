# Reports (Markdown, CSV, SVG); depends on stats/ and on the results-folder reader of lib/
# (mightysim::results, with world's geometry types) and on lib/core (errors, fault points, the text
# grammar); the reports must not depend on the simulator.
add_library(mightysim_reports
  src/iohprofiler.cpp
  src/plot.cpp
  src/report.cpp
)
add_library(mightysim::reports ALIAS mightysim_reports)
target_include_directories(mightysim_reports PUBLIC include)
target_link_libraries(mightysim_reports PUBLIC mightysim::results mightysim::stats PRIVATE mightysim::core fmt::fmt nlohmann_json::nlohmann_json)
