# The modules, bottom to top (docs/architecture.md); each has its own include folder, so a
# module sees only the headers of the modules it links.
add_subdirectory(core)
add_subdirectory(results)
add_subdirectory(world)
add_subdirectory(nn)
add_subdirectory(pso)
add_subdirectory(fitness)
add_subdirectory(config)
add_subdirectory(sim)

# The engine part not split yet: the experiment (training, study runner, manifest, trial files,
# config loading).
add_library(mightysim_lib
  src/config_loader.cpp
  src/manifest.cpp
  src/slurm.cpp
  src/study.cpp
  src/study_config.cpp
  src/study_merge.cpp
  src/training.cpp
  src/trial_files.cpp
)
add_library(mightysim::lib ALIAS mightysim_lib)
target_include_directories(mightysim_lib PUBLIC include)
target_link_libraries(mightysim_lib PUBLIC mightysim::sim mightysim::config mightysim::core Boost::program_options fmt::fmt nlohmann_json::nlohmann_json)
