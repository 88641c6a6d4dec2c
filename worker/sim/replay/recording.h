// One replay: the creature evaluated by the very simulator the workers use
// (worker/sim), with the pose of every rigid group and the centre of mass
// recorded after every step, with the task's scene (its ground, boxes and
// marker). What the viewer shows is what was scored.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"
#include "worker/sim/creature_layout.h"
#include "worker/sim/ground_surface.h"
#include "worker/sim/task.h"

namespace molecube::replay {

struct Frame {
  std::vector<Eigen::Isometry3d> group_poses;  // assembly-time world -> now
  Eigen::Vector3d com;                         // world (m)
  std::vector<Eigen::Isometry3d> box_poses;    // the task's boxes (box frame -> world)
  double fitness_so_far = 0.0;                 // Task::ScoreSoFar; 0 while resting
  // With connectors: both faces of every weld that holds (docs/reconfiguration.md).
  std::vector<WeldFace> welded_faces;
  std::string stage;              // Task::Stage; "" while resting and for a task of one stage
  std::vector<int> placed_boxes;  // the boxes the task counts as placed (Task::PlacedBoxes)
};

struct Recording {
  // The nominal config and the trial replayed: the trial's physics (its
  // friction, torque, slope) are TrialConfig(config, DrawTrial(config, trial)).
  SimConfig config;
  int trial = 0;
  sim::CreatureLayout layout;
  std::vector<Frame> frames;  // frames[s]: after step s
  EvaluationResult result;
  Eigen::Vector3d start_com;  // at the end of the rest phase: the fitness origin
  // The task's scene (worker/sim/task.h): its ground (null: the plane z = 0),
  // its boxes' edge lengths, its marked point (Task::Marker) and its goal
  // slots.
  std::shared_ptr<const sim::GroundSurface> ground;
  std::vector<Eigen::Vector3d> box_sizes;
  std::optional<Eigen::Vector3d> marker;
  std::vector<sim::GoalSlot> slots;  // Task::GoalSlots: ghost cubes

  double Seconds(int frame) const { return (frame + 1) * config.time_step_s; }
  bool InMotion(int frame) const { return frame + 1 > config.RestSteps(); }
  // The task's fitness so far (module units, Task::ScoreSoFar): 0 during
  // the rest phase; the last frame's is the trial's fitness.
  double FitnessSoFar(int frame) const;
  // The frame shown at `seconds` into the replay.
  int FrameAt(double seconds) const;
};

// A task's terrain sampled on a square grid about the start, for drawing.
struct TerrainSamples {
  int per_module = 0, side = 0;     // grid points per module length; per side
  double step = 0, x0 = 0, y0 = 0;  // m: spacing, the first point
  std::vector<double> heights;      // side x side, row (y) major, m
  double Height(int i, int j) const { return heights[static_cast<size_t>(j) * side + i]; }
};
// `per_module` points a module length over 2 half_modules each way; empty
// on flat ground.
TerrainSamples SampleTerrain(const Recording& recording, int per_module, int half_modules);

// Trial `trial` of the config's (0: the nominal physics). Precondition: the
// genome is valid for the config (check first).
Recording Record(const Genome& genome, const SimConfig& config, int trial = 0);

}  // namespace molecube::replay
