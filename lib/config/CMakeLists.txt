# config: ModelConfig, the aggregate of the modules' configs, and the one parameter table (INI
# keys, options, overrides, canonical text, --help); model options from plain key -> values text
# (loader.hpp). Uses world, nn, pso, fitness and core.
add_library(mightysim_config src/loader.cpp src/model.cpp src/parameters.cpp)
add_library(mightysim::config ALIAS mightysim_config)
mightysim_package_library(mightysim_config)
target_link_libraries(mightysim_config PUBLIC mightysim::world mightysim::nn mightysim::pso
                                              mightysim::fitness mightysim::core PRIVATE fmt::fmt)
