// Robot-step cost of the lockstep kernel: network forward + kinematics + sensors + coverage.
// Run: build/release/bench/mightysim_bench --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "mightysim/evaluator.hpp"
#include "mightysim/rng.hpp"

namespace {

using namespace mightysim;

std::vector<double> random_swarm(const NetworkShape& shape, int particles, std::uint64_t seed,
                                 double scale) {
  Rng rng(seed);
  std::vector<double> positions(static_cast<std::size_t>(particles) * shape.weight_count());
  for (double& w : positions) w = rng.uniform(-scale, scale);
  return positions;
}

// One generation of `particles` networks evaluated in lockstep; reports ns per robot step.
void generation(benchmark::State& state, MathMode math) {
  ModelConfig config;
  config.network.delay = static_cast<int>(state.range(0));
  config.numerics.math = math;
  const int particles = static_cast<int>(state.range(1));
  Evaluator evaluator(config);
  // Scale 3 gives decisive controllers that drive around (scale 0.5 mostly spins in place).
  const auto positions = random_swarm(evaluator.shape(), particles, 7, 3.0);
  std::vector<EpisodeResult> results(particles);
  double steps = 0;
  for (auto _ : state) {
    evaluator.evaluate(positions, results);
    benchmark::DoNotOptimize(results.data());
    for (const auto& r : results) steps += r.steps_coverage + r.steps_charge;
  }
  state.counters["ns_per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["steps"] = steps / static_cast<double>(state.iterations());
}

void BM_Generation(benchmark::State& state) {
  generation(state, MathMode::vector);
}
void BM_GenerationLibm(benchmark::State& state) {
  generation(state, MathMode::libm);
}

}  // namespace

// Args: delay, particles.
BENCHMARK(BM_Generation)->ArgsProduct({{0, 1, 2}, {10}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Generation)->ArgsProduct({{0}, {1, 8, 16, 40}})->Unit(benchmark::kMillisecond);
// 40 = a group of 4 trials of 10 particles batched by train_group, as the study runner does.
BENCHMARK(BM_Generation)->ArgsProduct({{1, 2}, {40}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GenerationLibm)->ArgsProduct({{0}, {10}})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
