# nn: the network config, its shape, the weights file and the reference forward pass (the
# lockstep forward pass is the simulator's). Uses core.
add_library(mightysim_nn src/network.cpp)
add_library(mightysim::nn ALIAS mightysim_nn)
mightysim_package_library(mightysim_nn)
target_link_libraries(mightysim_nn PUBLIC mightysim::core PRIVATE fmt::fmt)
