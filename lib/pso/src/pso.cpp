#include "mightysim/pso/pso.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mightysim/core/error.hpp"
#include "mightysim/core/text.hpp"

namespace mightysim {

void PsoConfig::validate() const {
  require(particles >= 1 && particles <= 100000, "pso.particles", particles,
          "must be in [1, 100000]");
  require(generations >= 0 && generations <= 100000000, "pso.generations", generations,
          "must be in [0, 1e8]");
  require(std::isfinite(w) && w >= 0 && w < 2, "pso.w", w, "must be in [0, 2)");
  require(std::isfinite(c1) && c1 >= 0, "pso.c1", c1, "must be >= 0");
  require(std::isfinite(c2) && c2 >= 0, "pso.c2", c2, "must be >= 0");
  require(std::isfinite(init_range) && init_range > 0, "pso.init_range", init_range, "must be > 0");
  require(std::isfinite(vmax) && vmax >= 0, "pso.vmax", vmax, "must be >= 0 (0 = no clamp)");
}

BatchObjective batch_of(std::function<double(std::span<const double>)> per_vector, int dimension) {
  return [per_vector = std::move(per_vector), dimension](std::span<const double> positions,
                                                         std::span<double> fitness) {
    for (std::size_t p = 0; p < fitness.size(); ++p)
      fitness[p] = per_vector(positions.subspan(p * dimension, dimension));
  };
}

Pso::Pso(const PsoConfig& config, int dimension, std::uint64_t seed)
    : config_(config), dimension_(dimension), rng_(seed) {
  config.validate();
  if (dimension < 1) throw std::invalid_argument("Pso: dimension must be >= 1");
  const std::size_t n = static_cast<std::size_t>(config.particles) * dimension;
  positions_.assign(n, 0.0);
  velocities_.assign(n, 0.0);
  pbest_positions_.assign(n, 0.0);
  pbest_fitness_.assign(config.particles, 0.0);
  fitness_.assign(config.particles, 0.0);
  gbest_position_.assign(dimension, 0.0);
}

std::span<const double> Pso::start() {
  for (double& x : positions_) x = rng_.uniform(-config_.init_range, config_.init_range);
  std::fill(velocities_.begin(), velocities_.end(), 0.0);
  initialised_ = false;
  last_ = GenerationRecord{};
  return positions_;
}

std::span<const double> Pso::advance() {
  if (!initialised_) throw std::logic_error("Pso::advance before the initial swarm was accepted");
  move();
  return positions_;
}

void Pso::initialise(const BatchObjective& objective) {
  start();
  objective(positions_, fitness_);
  accept(fitness_);
}

void Pso::step(const BatchObjective& objective) {
  advance();
  objective(positions_, fitness_);
  accept(fitness_);
}

void Pso::run(const BatchObjective& objective,
              const std::function<void(const GenerationRecord&)>& observer) {
  initialise(objective);
  if (observer) observer(last_);
  for (int g = 1; g <= config_.generations; ++g) {
    step(objective);
    if (observer) observer(last_);
  }
}

const GenerationRecord& Pso::accept(std::span<const double> fitness) {
  if (static_cast<int>(fitness.size()) != config_.particles)
    throw std::invalid_argument("Pso::accept: one fitness per particle");
  if (fitness.data() != fitness_.data())
    std::copy(fitness.begin(), fitness.end(), fitness_.begin());
  GenerationRecord record;
  record.generation = initialised_ ? last_.generation + 1 : 0;
  double sum = 0;
  double best = fitness_[0];
  for (int p = 0; p < config_.particles; ++p) {
    const double f = fitness_[p];
    sum += f;
    best = std::max(best, f);
    const auto row =
        std::span(positions_).subspan(static_cast<std::size_t>(p) * dimension_, dimension_);
    if (!initialised_ || f > pbest_fitness_[p]) {
      pbest_fitness_[p] = f;
      std::copy(row.begin(), row.end(),
                pbest_positions_.begin() + static_cast<std::ptrdiff_t>(p) * dimension_);
    }
    if ((!initialised_ && p == 0) || f > gbest_fitness_) {
      gbest_fitness_ = f;
      std::copy(row.begin(), row.end(), gbest_position_.begin());
      record.gbest_improved_by = p;
    }
  }
  record.gbest_fitness = gbest_fitness_;
  record.population_mean = sum / config_.particles;
  record.population_best = best;
  last_ = record;
  initialised_ = true;
  return last_;
}

void Pso::move() {
  // Draw order: particle by particle, dimension by dimension, r1 then r2.
  random_pairs_.resize(positions_.size() * 2);
  for (double& r : random_pairs_) r = rng_.uniform01();
  move_with(random_pairs_);
}

void Pso::move_with(std::span<const double> random_pairs) {
  if (random_pairs.size() != positions_.size() * 2)
    throw std::invalid_argument("move_with: need 2 numbers per dimension");
  std::size_t next = 0;
  for (int p = 0; p < config_.particles; ++p) {
    const std::size_t base = static_cast<std::size_t>(p) * dimension_;
    for (int d = 0; d < dimension_; ++d) {
      const double r1 = random_pairs[next++];
      const double r2 = random_pairs[next++];
      double& v = velocities_[base + d];
      const double x = positions_[base + d];
      v = config_.w * v + config_.c1 * r1 * (pbest_positions_[base + d] - x) +
          config_.c2 * r2 * (gbest_position_[d] - x);
      if (config_.vmax > 0) v = std::clamp(v, -config_.vmax, config_.vmax);
      positions_[base + d] = x + v;
    }
  }
}

}  // namespace mightysim
