#pragma once
// The whole model's configuration: an aggregate of the modules' configs, each with its own
// validate() (world, robot, network, pso, fitness), plus the simulator's numerics.
#include "mightysim/fitness/config.hpp"
#include "mightysim/nn/config.hpp"
#include "mightysim/pso/config.hpp"
#include "mightysim/world/world.hpp"

namespace mightysim {

// How the kernel computes exp, sin and cos. `vector` is the fast default (SIMD polynomials,
// about 1 ulp from libm); `libm` calls the C library one lane at a time, like the listing.
enum class MathMode { vector, libm };

struct NumericsConfig {
  MathMode math = MathMode::vector;
};

struct ModelConfig {
  WorldConfig world;
  RobotConfig robot;
  NetworkConfig network;
  NumericsConfig numerics;
  PsoConfig pso;
  FitnessConfig fitness;

  // Each part's validate() in this order: world, robot, network, pso, fitness. Throws
  // InputError naming the key, the value and the rule broken.
  void validate() const;
  int coverage_target() const { return fitness.target(world.cells()); }
  // What the fitness function sees of the rest of the model.
  FitnessContext fitness_context() const {
    return {world.cells(), world.width, world.height,
            network.battery_input == BatteryInput::text ? 1.0 : -1.0, world.obstacles};
  }
};

}  // namespace mightysim
