# pso: the swarm's config with its validate() and the update (global best, maximising). Uses core.
add_library(mightysim_pso src/pso.cpp)
add_library(mightysim::pso ALIAS mightysim_pso)
mightysim_package_library(mightysim_pso)
target_link_libraries(mightysim_pso PUBLIC mightysim::core PRIVATE fmt::fmt)
