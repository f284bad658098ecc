# fitness: EpisodeResult, Phase, PathPoint, the [fitness] config, the task types the kernel runs,
# the registry and one file per function. A function sees FitnessConfig and a FitnessContext
# (cells, world size, battery input, obstacles), not the whole model. Uses world, core.
add_library(mightysim_fitness
  src/registry.cpp
  src/two_phase.cpp
  src/coverage_only.cpp
  src/charge_only.cpp
  src/weighted.cpp
  src/battery.cpp
  src/robust.cpp
)
add_library(mightysim::fitness ALIAS mightysim_fitness)
mightysim_package_library(mightysim_fitness)
target_link_libraries(mightysim_fitness PUBLIC mightysim::world mightysim::core PRIVATE fmt::fmt)
