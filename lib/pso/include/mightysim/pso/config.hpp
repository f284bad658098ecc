#pragma once
// The particle swarm's parameters (paper text, Figure 5) with their one validate().

namespace mightysim {

struct PsoConfig {
  int particles = 10;       // swarm size, [1, 1e5] (listing: 10; the text does not say)
  int generations = 1000;   // [0, 1e8] (text: 1000); generation 0 is the initial swarm
  double w = 0.8;           // inertia, [0, 2) (text: 0.8)
  double c1 = 2.0;          // cognitive coefficient, >= 0 (text: 2.0; listing: 1.2)
  double c2 = 2.0;          // social coefficient, >= 0 (text: 2.0; listing: 1.2)
  double init_range = 0.5;  // initial positions U(-r, r), > 0 (listing: rand()/RAND_MAX - 0.5)
  double vmax = 0;          // velocity clamp per dimension, >= 0; 0 = off (listing: none)

  // Throws InputError naming the key (pso.w, ...), the value and the rule broken.
  void validate() const;
};

}  // namespace mightysim
