# The modules, bottom to top (docs/architecture.md); each has its own include folder, so a
# module sees only the headers of the modules it links.
add_subdirectory(core)
add_subdirectory(results)

# The engine: world, robot, controllers, PSO, fitness and the experiment glue.
add_library(mightysim_lib
  src/config_loader.cpp
  src/evaluator.cpp
  src/manifest.cpp
  src/model.cpp
  src/network.cpp
  src/parameters.cpp
  src/pso.cpp
  src/sha256.cpp
  src/slurm.cpp
  src/study.cpp
  src/study_config.cpp
  src/study_merge.cpp
  src/training.cpp
  src/trial_files.cpp
  src/fitness/registry.cpp
  src/fitness/two_phase.cpp
  src/fitness/coverage_only.cpp
  src/fitness/charge_only.cpp
  src/fitness/weighted.cpp
  src/fitness/battery.cpp
  src/fitness/robust.cpp
)
add_library(mightysim::lib ALIAS mightysim_lib)
target_include_directories(mightysim_lib PUBLIC include)
target_link_libraries(mightysim_lib PUBLIC mightysim::core Eigen3::Eigen Boost::program_options fmt::fmt nlohmann_json::nlohmann_json)
# GCC 12 reports false "uninitialized" warnings inside its own AVX-512 intrinsics headers when
# Eigen's packet code is inlined (a known GCC issue); they say nothing about our code.
set_source_files_properties(src/evaluator.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")
