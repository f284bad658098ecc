# sim: the lockstep kernel, split along its seams (docs/architecture.md). What the lane loop
# (src/kernel.cpp) runs every step is in header-only private parts, so the hot loop is inlined
# whole: lane math (src/lanes.hpp), the input layout (src/inputs.hpp), the network in lanes
# (src/network.hpp), the robot's kinematics and sensors (src/robot.hpp), exact repeats
# (src/repeats.hpp), the coverage bitmaps on world's cell rule (src/coverage.hpp), the listing's
# libm math (src/listing_math.hpp). Robust episodes (src/robust.cpp), the listing's order
# (src/listing_order.cpp) and the Evaluator's orchestration (src/evaluator.cpp) run batches
# through it. Uses config, fitness, nn, world and core.
add_library(mightysim_sim src/kernel.cpp src/robust.cpp src/listing_order.cpp src/evaluator.cpp)
add_library(mightysim::sim ALIAS mightysim_sim)
mightysim_package_library(mightysim_sim)
target_link_libraries(mightysim_sim PUBLIC mightysim::config mightysim::fitness mightysim::nn
                                           mightysim::world mightysim::core PRIVATE Eigen3::Eigen)
# GCC 12 reports false "uninitialized" warnings inside its own AVX-512 intrinsics headers when
# Eigen's packet code is inlined (a known GCC issue); they say nothing about our code.
# -Wno-psabi: GCC notes that passing 64-byte vectors (the kernel's `Vec`) by value would change
# the ABI without AVX-512; they never cross a library boundary. -mprefer-vector-width=512: GCC
# vectorises loops with 256-bit registers on AVX-512 CPUs unless told otherwise; the lanes are
# 8 doubles, one 512-bit register (a tuning choice only: the same operations, the same bits).
set_source_files_properties(src/kernel.cpp src/robust.cpp src/listing_order.cpp src/evaluator.cpp
                            PROPERTIES COMPILE_OPTIONS
  "-Wno-maybe-uninitialized;-Wno-uninitialized;-Wno-psabi;-mprefer-vector-width=512")
