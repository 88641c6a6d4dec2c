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
inline constexpr int kPhysicsVersion = 1;

}  // namespace molecube
