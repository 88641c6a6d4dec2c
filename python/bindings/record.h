// simulate(record=True)'s trajectory: one trial's state at every control
// tick (rest and motion), read from the episode as it runs. Reading changes
// nothing in the simulation: the result is the trial's bit for bit.
#pragma once

#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/sim_config.h"

namespace molecube::python {

struct Trajectory {
  int groups = 0, joints = 0;
  // Per tick: the time from the start of the motion (negative while resting)...
  std::vector<double> time_s;
  std::vector<double> com;                     // ticks x 3 (m, world)
  std::vector<double> positions, quaternions;  // ticks x groups x 3, 4 (w, x, y, z)
  std::vector<double> joint_angles;            // ticks x joints (rad)
  std::vector<double> joint_velocities;        // ticks x joints: the encoders' (rad/s)
  std::vector<double> commands;                // ticks x joints: the tick's (rad/s)
  std::vector<uint8_t> latches;                // ticks x joints: its latch commands (1 on)
  std::vector<int> ground_contacts;            // ticks x groups: contact points
};

// Trial `trial` of the genome, recorded; an invalid genome gives its
// INVALID result and no ticks.
EvaluationResult RecordTrial(const Genome& genome, const SimConfig& config, int trial,
                             Trajectory* trajectory);

}  // namespace molecube::python
