# sim: the lockstep kernel. Its seams are private headers of one translation unit, so the hot
# lane loop is inlined whole: lane math (src/lanes.hpp), the coverage bitmaps on world's cell
# rule (src/coverage.hpp) and the kernel (src/evaluator.cpp: network, kinematics and sensors,
# robust episodes, the listing's order). Uses config, fitness, nn, world and core.
add_library(mightysim_sim src/evaluator.cpp)
add_library(mightysim::sim ALIAS mightysim_sim)
mightysim_package_library(mightysim_sim)
target_link_libraries(mightysim_sim PUBLIC mightysim::config mightysim::fitness mightysim::nn
                                           mightysim::world mightysim::core PRIVATE Eigen3::Eigen)
# GCC 12 reports false "uninitialized" warnings inside its own AVX-512 intrinsics headers when
# Eigen's packet code is inlined (a known GCC issue); they say nothing about our code.
set_source_files_properties(src/evaluator.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")
