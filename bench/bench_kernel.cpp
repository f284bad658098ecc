// Robot-step cost of the lockstep kernel: network forward + kinematics + sensors + coverage +
// the fitness task, over one generation of random controllers (weights U(-3, 3), so most drive
// around). Every benchmark reports `ns_per_step`: CPU nanoseconds per robot step of the timed
// loop (moves skipped as exact repeats count as steps: they are steps of the model).
//
//   build/release/bench/mightysim_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true [--benchmark_format=json]   (one line)
//
// Names: generation_10_particles/delay:D (one swarm of the paper's size), lane_fill/particles:N
// (1 = one robot alone, latency-bound; 8 = one full SIMD block; 16 = two),
// study_batch/delay:D (a group of 4 trials of 10 particles, the batch `study` evaluates; the
// issue's target is the worst of the three delays), listing_libm_math (the listing profile's
// libm exp, sin and cos).
#include <benchmark/benchmark.h>

#include <ctime>
#include <vector>

#include "mightysim/core/rng.hpp"
#include "mightysim/sim/evaluator.hpp"

namespace {

using namespace mightysim;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<double> random_swarm(const NetworkShape& shape, int particles, std::uint64_t seed,
                                 double scale) {
  Rng rng(seed);
  std::vector<double> positions(static_cast<std::size_t>(particles) * shape.weight_count());
  for (double& w : positions) w = rng.uniform(-scale, scale);
  return positions;
}

// One generation of `particles` networks evaluated in lockstep; reports ns per robot step.
void generation(benchmark::State& state, int delay, int particles, MathMode math) {
  ModelConfig config;
  config.network.delay = delay;
  config.numerics.math = math;
  Evaluator evaluator(config);
  // Scale 3 gives decisive controllers that drive around (scale 0.5 mostly spins in place).
  const auto positions = random_swarm(evaluator.shape(), particles, 7, 3.0);
  std::vector<EpisodeResult> results(particles);
  double steps = 0;
  const double start = thread_cpu_seconds();
  for (auto _ : state) {
    evaluator.evaluate(positions, results);
    benchmark::DoNotOptimize(results.data());
    for (const auto& r : results) steps += r.steps_coverage + r.steps_charge;
  }
  // This thread's CPU time, as the benchmark's own CPU column (a plain counter, so that the
  // console shows no misleading unit and the JSON holds nanoseconds).
  state.counters["ns_per_step"] = (thread_cpu_seconds() - start) * 1e9 / steps;
  state.counters["steps"] = steps / static_cast<double>(state.iterations());
}

void generation_10_particles(benchmark::State& state) {
  generation(state, static_cast<int>(state.range(0)), 10, MathMode::vector);
}
void lane_fill(benchmark::State& state) {
  generation(state, 0, static_cast<int>(state.range(0)), MathMode::vector);
}
void study_batch(benchmark::State& state) {
  generation(state, static_cast<int>(state.range(0)), 40, MathMode::vector);
}
void listing_libm_math(benchmark::State& state) {
  generation(state, 0, 10, MathMode::libm);
}

}  // namespace

BENCHMARK(generation_10_particles)
    ->ArgName("delay")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(lane_fill)->ArgName("particles")->Arg(1)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);
// 40 = a group of 4 trials of 10 particles batched by train_group, as the study runner does.
BENCHMARK(study_batch)->ArgName("delay")->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(listing_libm_math)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
