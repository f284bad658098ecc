add_executable(mightysim
  main.cpp
  cli_common.cpp
  cmd_train.cpp
  cmd_evaluate.cpp
  cmd_fitness.cpp
  cmd_export.cpp
  cmd_report.cpp
  cmd_stats.cpp
  stats_output.cpp
  cmd_study.cpp
  cmd_slurm.cpp
)
target_link_libraries(mightysim PRIVATE mightysim::lib mightysim::stats mightysim::reports fmt::fmt Boost::program_options nlohmann_json::nlohmann_json)
target_compile_definitions(mightysim PRIVATE MIGHTYSIM_VERSION="${PROJECT_VERSION}")
