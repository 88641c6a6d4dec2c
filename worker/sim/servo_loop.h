// A molecube servo's position loop (MotorSpec.position_gain_per_s). The
// controllers command velocities (the paper's directives are target
// velocities), and a motor that only tracks a velocity keeps every error
// it makes: a stall, a slip or a saturated line leaves the joint behind
// its commands for good, so the posture drifts with each of them, and a
// gait with it. A servo drive closes a position loop around the same
// command instead (the integral term of a PI velocity loop, or a position
// servo following the command's profile, as a Dynamixel in joint mode
// does): it turns at the command plus the gain times its lag behind the
// integral of the commands, and makes the error up. The lag it makes up
// is held within ±max_lag_rad (anti-windup): past it the reference moves
// with the joint, so a joint held for long does not lunge when freed.
#pragma once

#include <vector>

#include "common/sim_config.h"

namespace molecube::sim {

class ServoLoop {
 public:
  explicit ServoLoop(const MotorSpec& spec)
      : gain_(spec.position_gain_per_s), max_lag_(spec.max_lag_rad) {}

  // Starts each joint's reference at its angle now: no lag.
  void Start(const std::vector<double>& angles) { reference_ = angles; }

  // The velocity joint j's motor is to hold over the next step of dt under
  // `command`, the joint at `angle`; then the reference moves on by
  // command · dt. With no gain this is the command itself, bit for bit.
  double Target(int joint, double command, double angle, double dt);

  // The joint's lag behind its reference now (reference − angle, within
  // one turn and within ±max_lag_rad once Target has run).
  double Lag(int joint, double angle) const;

 private:
  double gain_;
  double max_lag_;
  std::vector<double> reference_;  // by joint: the integral of its commands
};

}  // namespace molecube::sim
