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
// 3: the default physics is the articulated tree (reduced coordinates,
//    worker/sim/articulated_world.h) in two substeps of 10 iterations per
//    time_step_s, driven by the Dynamixel AX-12A's DC line (1.5 N*m
//    stall, 6.2 rad/s no load) under a velocity loop with a position loop
//    of 10/s; it was the rigid groups' hinge rows and velocity motors of
//    4.85 N*m in one step of 20 (docs/simulation.md, "The default physics");
//    a contact between two of the world's bodies warm-starts from no more
//    than 10x the world's weight over a substep (worker/sim/articulated_world.cc).
inline constexpr int kPhysicsVersion = 3;

}  // namespace molecube
