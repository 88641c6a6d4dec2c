// SPIN: every molecube turns at a constant velocity, its gene's one value
// times velocity_step, for the whole motion phase: a body of wheels. The
// smallest controller, added in its own files only (docs/controllers.md).
// Runtime: worker/sim/controllers/spin_controller.cc.
#pragma once

namespace molecube {

// Mirrors molecube.v1.SpinSpec.
struct SpinSpec {
  static constexpr const char* kKind = "SPIN";
  double velocity_step = 0.5;  // rad/s per step
  int max_velocity_steps = 8;  // |steps| <= this: [-4, 4] rad/s
  friend bool operator==(const SpinSpec&, const SpinSpec&) = default;
};

}  // namespace molecube
