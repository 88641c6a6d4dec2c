// EXTERNAL: no genes; the motors' commands come from outside the simulator
// at each control tick (worker/sim/episode.h's SetCommands, which the Python
// package's CreatureEnv calls). A genome for it is a body alone. Evolution
// refuses it (ExperimentConfigError), and so does an evaluation with nobody
// to drive it (sim::WhyNotEvaluable).
#pragma once

namespace molecube {

// Mirrors molecube.v1.ExternalSpec.
struct ExternalSpec {
  static constexpr const char* kKind = "EXTERNAL";
  double max_velocity_rad_s = 8.0;  // commands are clamped to +-this
  friend bool operator==(const ExternalSpec&, const ExternalSpec&) = default;
};

}  // namespace molecube
