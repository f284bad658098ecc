// Robust episodes: K noisy episodes per evaluation, drawn per key (robust.hpp).
#include "robust.hpp"

#include <cmath>
#include <stdexcept>

#include "kernel.hpp"
#include "mightysim/core/rng.hpp"

namespace mightysim::detail {

// Episode k of the episodes keyed `key`: a start pose and the noise of every step, drawn from
// xoshiro256** seeded with splitmix64(key ^ splitmix64(k + 1)). Draw order: the start x, y
// (redrawn while inside an obstacle) and heading, then per step dx, dy noise, the two flip
// tests and the two motor noises. Gaussians by Box-Muller: sqrt(-2 ln(1 - u1)) cos(2 pi u2).
void RobustEpisodes::draw_episode(std::uint64_t key, int k, EpisodeSetup& setup,
                                  NoiseTable& table) const {
  Rng rng(splitmix64(key ^ splitmix64(static_cast<std::uint64_t>(k) + 1)));
  const auto gauss = [&rng](double sd) {
    const double u1 = 1.0 - rng.uniform01(), u2 = rng.uniform01();
    return sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  };
  setup.start = world_.start;
  if (protocol_.random_start) {
    for (int attempt = 0;; ++attempt) {
      setup.start.x = rng.uniform(protocol_.start_low, protocol_.start_high);
      setup.start.y = rng.uniform(protocol_.start_low, protocol_.start_high);
      bool blocked = false;
      for (const Rect& o : world_.obstacles)
        blocked = blocked || o.contains(setup.start.x, setup.start.y);
      if (!blocked) break;
      if (attempt > 10000)  // validate() refuses a box less than 1% free of obstacles
        throw std::logic_error("robust: 10000 start poses in a row inside obstacles");
    }
    setup.start.heading = rng.uniform(0.0, kTwoPi);
  }
  const std::size_t n = static_cast<std::size_t>(max_moves_);
  for (auto* v : {&table.dx, &table.dy, &table.motor_left, &table.motor_right}) v->resize(n);
  table.flip_left.resize(n);
  table.flip_right.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    table.dx[t] = gauss(protocol_.sensor_sd);
    table.dy[t] = gauss(protocol_.sensor_sd);
    table.flip_left[t] = rng.uniform01() < protocol_.flip_p;
    table.flip_right[t] = rng.uniform01() < protocol_.flip_p;
    table.motor_left[t] = gauss(protocol_.motor_sd);
    table.motor_right[t] = gauss(protocol_.motor_sd);
  }
  setup.noise = &table;
}

void RobustEpisodes::run(Kernel& kernel, std::span<const double> positions,
                         std::span<EpisodeResult> results, const Recording* record,
                         std::span<const std::uint64_t> keys) const {
  const std::size_t count = results.size();
  std::vector<std::uint64_t> distinct;
  for (std::size_t p = 0; p < count; ++p) {
    const std::uint64_t key = keys.empty() ? 0 : keys[p];
    if (std::find(distinct.begin(), distinct.end(), key) == distinct.end()) distinct.push_back(key);
  }
  std::vector<EpisodeResult> sum(count), one(count);
  std::vector<NoiseTable> tables(distinct.size());
  std::vector<EpisodeSetup> by_key(distinct.size()), setups(count);
  const int episodes = protocol_.episodes;
  for (int k = 0; k < episodes; ++k) {
    for (std::size_t d = 0; d < distinct.size(); ++d)
      draw_episode(distinct[d], k, by_key[d], tables[d]);
    for (std::size_t p = 0; p < count; ++p) {
      const std::uint64_t key = keys.empty() ? 0 : keys[p];
      setups[p] = by_key[std::find(distinct.begin(), distinct.end(), key) - distinct.begin()];
    }
    kernel.run(positions, one, k == 0 ? record : nullptr, setups);  // the first one recorded
    for (std::size_t p = 0; p < count; ++p) {
      EpisodeResult& s = sum[p];
      const EpisodeResult& r = one[p];
      s.fitness += r.fitness;
      s.coverage += r.coverage;
      s.charge += r.charge;
      s.cells += r.cells;
      s.coverage_bonus += r.coverage_bonus;
      s.charge_bonus += r.charge_bonus;
      s.steps_coverage += r.steps_coverage;
      s.steps_charge += r.steps_charge;
    }
  }
  for (std::size_t p = 0; p < count; ++p) {
    results[p] = sum[p];
    results[p].fitness /= episodes;
    results[p].coverage /= episodes;
    results[p].charge /= episodes;
  }
}

}  // namespace mightysim::detail
