#include "worker/sim/servo_loop.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace molecube::sim {

double ServoLoop::Lag(int joint, double angle) const {
  // remainder: an angle may be reported within one turn.
  return std::remainder(reference_[static_cast<size_t>(joint)] - angle, 2 * std::numbers::pi);
}

double ServoLoop::Target(int joint, double command, double angle, double dt) {
  if (gain_ == 0)
    return command;
  double& reference = reference_[static_cast<size_t>(joint)];
  const double lag = std::clamp(Lag(joint, angle), -max_lag_, max_lag_);
  reference = angle + lag;
  const double target = command + gain_ * lag;
  reference += command * dt;
  return target;
}

}  // namespace molecube::sim
