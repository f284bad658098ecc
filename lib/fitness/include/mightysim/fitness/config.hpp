#pragma once
// The [fitness] section, and the narrow view of the rest of the model a fitness function gets.
#include <map>
#include <string>
#include <vector>

#include "mightysim/world/world.hpp"

namespace mightysim {

enum class CoverageTest { at_least, exactly };
enum class EvaluationState { clean, carried };  // carried: the listing's one shared robot

// What a fitness function sees of the rest of the model (ModelConfig::fitness_context()).
struct FitnessContext {
  int cells = 400;                               // coverage cells of the world
  double world_width = 100, world_height = 100;  // the world's size
  double battery_high =
      1;  // the network's battery input in the coverage phase (+1 text, -1 listing)
  std::vector<Rect> obstacles;  // the world's (robust: the start box must not lie inside them)
};

struct FitnessConfig {
  std::string function = "two_phase";  // the fitness function's name
  int coverage_steps = 5000;           // phase 1 step budget, [1, 1e8] (text: 5000)
  int charge_steps = 5000;             // phase 2 step budget, [0, 1e8] (text: 5000)
  int coverage_target = 0;  // cells that end phase 1; 0 = all cells (text: 400; listing: 100)
  CoverageTest coverage_test = CoverageTest::at_least;  // listing: exactly (Hits == 100)
  // carried: heading, displacement and sensor flags carry over from the previous evaluation
  // of the same swarm, in particle order (listing Q1); only the position is reset.
  EvaluationState state = EvaluationState::clean;
  // Each function's own keys (fitness.alpha, fitness.episodes, ...) as canonical text; a key
  // not given here takes its registered default (lib/fitness/src/).
  std::map<std::string, std::string> params;

  // The cells that end phase 1 in a world of `cells` cells.
  int target(int cells) const { return coverage_target > 0 ? coverage_target : cells; }
  // The shared keys' rules, then the function's own (fitness_functions()); throws InputError
  // naming the key, the value and the rule broken.
  void validate(const FitnessContext& context) const;
};

}  // namespace mightysim
