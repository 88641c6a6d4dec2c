// A replay as JSON, for the dashboard's 3D view in the browser (three.js):
// every part's triangles once, in assembly-time world coordinates with its
// colour, the task's scene (its boxes' sizes, its marker, its goal slots,
// its terrain's heights), then each rigid group's and box's pose per frame
// (with the boxes the task counts as placed, when it has slots), sampled
// at a frame rate. All in the simulation's world, with the turn that draws it
// upright ("upright_from_world", worker/sim/replay/upright_frame.h): on a tilted
// ground, the reader applies it to the whole scene to show the slope.
// Made by `molecube-sim CREATURE --replay-json FILE`, from the very
// simulation the workers run, so the replay's fitness is the stored one.
#pragma once

#include <nlohmann/json.hpp>

#include "worker/sim/replay/recording.h"

namespace molecube::replay {

// The format's name, in the JSON's "format" field: a reader checks it.
inline constexpr const char* kReplayFormat = "molecube-replay-1";

// Frames sampled every round(1 / (fps * time step)) steps (at least one).
// Coordinates are integers of a unit the JSON names (position_unit_m: 10 µm
// for the parts, pose_unit_m: 0.1 mm for the poses and the centre of mass,
// quaternion_unit: 1e-5), which the eye cannot tell from the full bits and
// which keeps a 20 s replay small.
nlohmann::json ReplayJson(const Recording& recording, int frames_per_second);

}  // namespace molecube::replay
