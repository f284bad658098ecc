#pragma once
// The network's input layout (private to lib/sim; NetworkShape's order): which slot of a block's
// inputs holds what. The robot writes the sensor slots (robot.hpp), the fitness task the
// battery, the network its delay lines (network.hpp).
namespace mightysim::detail {

// The robot's inputs are kDx .. kFirstDelaySlot - 1 (the displacement, then the sensors): a new
// sensor is a slot before kFirstDelaySlot here, NetworkShape::kSensors one more and its code
// in robot.hpp.
enum Input : int { kBattery = 0, kDx, kDy, kLeftWhisker, kRightWhisker, kIr, kFirstDelaySlot };

}  // namespace mightysim::detail
