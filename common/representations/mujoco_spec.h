// MUJOCO's settings (molecube.v1.MujocoSpec, whose comments give each one's
// meaning and range): the creature in MuJoCo, for checking what evolved in
// one engine in the other (docs/cross-engine.md). Its world is
// worker/sim/mujoco/mujoco_world.cc, built when libmujoco-dev is present.
#pragma once

namespace molecube {

struct MujocoSpec {
  static constexpr const char* kKind = "MUJOCO";
  enum class Solver { kNewton = 0, kCg = 1, kPgs = 2 };
  enum class Cone { kElliptic = 0, kPyramidal = 1 };
  Solver solver = Solver::kNewton;
  int iterations = 100;
  double tolerance = 1e-10;
  Cone cone = Cone::kElliptic;
  double contact_time_constant_s = 0.02;
  double contact_damping_ratio = 1.0;
  double impratio = 100.0;
  int noslip_iterations = 0;
  friend bool operator==(const MujocoSpec&, const MujocoSpec&) = default;
};

// Whether this build has MuJoCo's world (CMake's MOLECUBE_MUJOCO).
bool MujocoBuilt();

}  // namespace molecube
