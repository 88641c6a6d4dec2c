// The version of the physics: what a genome and a sim config give when
// simulated. It is bumped by every change of the simulator that changes a
// fitness for the same genome and config at the defaults (a new default, a
// new solver, a motor model), and by nothing else. A run dir, its
// summary.json and its creature files are stamped with the version they
// were made under: a run made under another version is still read (report,
// serve, molecube-view), never resumed, and a creature file of another
// version says so when its stored fitness is not met
// (docs/simulation.md, "Physics versions").
#pragma once

namespace molecube {

// 1: the physics of every run dir made before the versions were stamped
//    (run.db schema 4 and older read as 1).
// 2: a controller reads each joint's velocity as its encoder gives it at
//    the control tick (the angle's change since the last tick over the
//    time between), not the instantaneous velocity: NEURAL's fitness
//    changes (worker/sim/controller.h, Sensors::JointVelocity); and
//    TERRAIN's rough ground is a quadratic B-spline over its nodes, not
//    bilinear facets (worker/sim/terrain.h).
inline constexpr int kPhysicsVersion = 2;

}  // namespace molecube
