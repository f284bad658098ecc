# Statistics library: depends on Boost.Math (header-only) and nothing of the simulator.
add_library(mightysim_stats
  src/anova.cpp
  src/bootstrap.cpp
  src/compare.cpp
  src/data_reader.cpp
  src/descriptive.cpp
  src/effect_size.cpp
  src/multiple_testing.cpp
  src/paper.cpp
  src/power.cpp
  src/random.cpp
  src/rank_tests.cpp
  src/series.cpp
  src/two_sample.cpp
)
add_library(mightysim::stats ALIAS mightysim_stats)
mightysim_package_library(mightysim_stats)
target_link_libraries(mightysim_stats PUBLIC Boost::headers)
