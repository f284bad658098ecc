#include "mightysim/config/model.hpp"

namespace mightysim {

void ModelConfig::validate() const {
  world.validate();
  robot.validate();
  network.validate();
  pso.validate();
  fitness.validate(fitness_context());
}

}  // namespace mightysim
