// The hot loop allocates nothing: once the kernel has seen a batch of a size, evaluating
// another batch of that size (every step of every lane, the fitness task, compaction) makes no
// heap allocation. Counted by replacing the global operator new of this test program.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "mightysim/core/rng.hpp"
#include "mightysim/sim/evaluator.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace mightysim {
namespace {

TEST(Evaluator, ABatchOfASizeSeenBeforeAllocatesNothing) {
  for (const char* function : {"two_phase", "battery"})
    for (int delay : {0, 2}) {
      ModelConfig c;
      c.fitness.function = function;
      c.fitness.coverage_steps = 300;
      c.fitness.charge_steps = 300;
      c.fitness.params["horizon"] = "600";  // battery
      c.network.delay = delay;
      Evaluator evaluator(c);
      const int count = 21;  // two full blocks of 8 lanes and a part-filled one
      std::vector<double> positions(static_cast<std::size_t>(count) *
                                    evaluator.shape().weight_count());
      Rng rng(7);
      for (double& v : positions) v = rng.uniform(-3, 3);
      std::vector<EpisodeResult> first(count), second(count);
      const long start = allocations.load();
      evaluator.evaluate(positions, first);
      EXPECT_GT(allocations.load() - start, 0) << "the count must see the first batch's storage";
      const long before = allocations.load();
      evaluator.evaluate(positions, second);
      EXPECT_EQ(allocations.load() - before, 0) << function << ", delay " << delay;
      for (int p = 0; p < count; ++p) EXPECT_EQ(first[p].fitness, second[p].fitness);
      long moves = 0;
      for (const EpisodeResult& r : second) moves += r.steps_coverage + r.steps_charge;
      EXPECT_GT(moves, count * 10) << "the batch must really run";
    }
}

}  // namespace
}  // namespace mightysim
