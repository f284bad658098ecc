cmake_minimum_required(VERSION 3.25)
project(mightysim VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The instruction set: native (the host CPU's widest SIMD, the default) or a named level such as
# x86-64-v2 (the `portable` preset). Results are bit-identical across levels: the kernel's only
# fused multiply-adds are std::fma, and the compiler never contracts on its own (below).
set(MIGHTYSIM_MARCH "native" CACHE STRING "-march= value (native, x86-64-v2, x86-64-v3, ...)")
option(MIGHTYSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MIGHTYSIM_TSAN "Build with ThreadSanitizer" OFF)
option(MIGHTYSIM_BENCHMARKS "Build the Google Benchmark executable" ON)
option(MIGHTYSIM_TESTS "Build the test suite" ON)
option(MIGHTYSIM_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# Deterministic floating point: never let the compiler fuse a*b+c into an FMA behind our back,
# so results depend neither on the optimisation level nor on the CPU (docs/architecture.md,
# "The FMA rule"; the same reason Box2D sets it globally).
add_compile_options(-ffp-contract=off -Wall -Wextra -Wno-missing-field-initializers)
if(MIGHTYSIM_MARCH)
  add_compile_options(-march=${MIGHTYSIM_MARCH})
endif()
if(MIGHTYSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MIGHTYSIM_TSAN)
  if(MIGHTYSIM_SANITIZE)
    message(FATAL_ERROR "MIGHTYSIM_TSAN and MIGHTYSIM_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)

# The compile options above are the directories', not the targets' usage requirements, so the
# installed package passes none of them (-march=..., sanitizers) to its consumers.
include(cmake/package.cmake)
add_subdirectory(stats)
add_subdirectory(lib)
# The sanitizer presets compile at -O0 -g1 (asan) and -O1 -g1 (tsan), with line tables so that
# stack traces keep file and line: their compile time is most of CI's (docs/reliability.md, "CI
# cost"). Under ASan + UBSan a large test file took 34 s at -O0, 82 s at -O1 and 2.2 times that
# at -O2 -g. The simulator kernel, where the tests spend their run time, keeps -O2. So does the
# SHA-256, uninstrumented: `mightysim slurm` hashes its own binary, 90 MB in these builds, and
# instrumented that took 3 s a call (the Sha256 tests check its digests against sha256sum's).
if(MIGHTYSIM_SANITIZE OR MIGHTYSIM_TSAN)
  target_compile_options(mightysim_sim PRIVATE -O2)
  set_source_files_properties(lib/core/src/sha256.cpp TARGET_DIRECTORY mightysim_core
                              PROPERTIES COMPILE_OPTIONS "-O2;-fno-sanitize=all")
endif()
add_subdirectory(reports)
add_subdirectory(apps)
mightysim_install_package()

if(MIGHTYSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MIGHTYSIM_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# libFuzzer targets and their bounded CTest runs (label `fuzz`); the `fuzz` preset turns this on.
if(MIGHTYSIM_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()
