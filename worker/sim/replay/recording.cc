#include "worker/sim/replay/recording.h"

#include <algorithm>
#include <cmath>

#include "worker/sim/fitness.h"
#include "worker/sim/simulator.h"

namespace molecube::replay {

double Recording::FitnessSoFar(int frame) const {
  if (frames.empty())
    return 0.0;
  return frames[static_cast<size_t>(std::clamp(frame, 0, static_cast<int>(frames.size()) - 1))]
      .fitness_so_far;
}

int Recording::FrameAt(double seconds) const {
  const int frame = static_cast<int>(std::lround(seconds / config.time_step_s)) - 1;
  return std::clamp(frame, 0, static_cast<int>(frames.size()) - 1);
}

TerrainSamples SampleTerrain(const Recording& recording, int per_module, int half_modules) {
  TerrainSamples m;
  if (!recording.ground || recording.frames.empty())
    return m;
  const double size = recording.config.module_size_m;
  const Eigen::Vector3d centre = recording.frames.front().com;
  m.per_module = per_module;
  m.step = size / per_module;
  const int half = half_modules * per_module;
  m.side = 2 * half + 1;
  m.x0 = std::round(centre.x() / size) * size - half * m.step;
  m.y0 = std::round(centre.y() / size) * size - half * m.step;
  m.heights.resize(static_cast<size_t>(m.side) * m.side);
  for (int j = 0; j < m.side; ++j)
    for (int i = 0; i < m.side; ++i)
      m.heights[static_cast<size_t>(j) * m.side + i] =
          recording.ground->Height(m.x0 + i * m.step, m.y0 + j * m.step);
  return m;
}

Recording Record(const Genome& genome, const SimConfig& config, int trial) {
  Recording recording;
  recording.config = config;
  recording.trial = trial;
  // The layout Evaluate builds for itself: BuildLayout is deterministic.
  sim::PreparedCreature prepared = sim::Prepare(genome, config, trial);
  recording.layout = std::move(prepared.layout);
  recording.ground = prepared.ground;
  const int groups = recording.layout.group_count;
  const int rest_steps = config.RestSteps();
  recording.result = sim::Evaluate(
      genome, config, trial, [&](int step, const sim::CreatureWorld& world, const sim::Task& task) {
        Frame frame;
        frame.group_poses.reserve(static_cast<size_t>(groups));
        for (int g = 0; g < groups; ++g)
          frame.group_poses.push_back(world.Group(g).pose);
        frame.com = sim::CentreOfMass(recording.layout, world);
        for (int b = 0; b < world.BoxCount(); ++b) {
          frame.box_poses.push_back(world.Box(b).pose);
          if (static_cast<int>(recording.box_sizes.size()) <= b)
            recording.box_sizes.push_back(world.BoxSize(b));
        }
        for (const sim::WeldState& weld : world.Welds())
          frame.welded_faces.insert(frame.welded_faces.end(), {weld.latching, weld.other});
        if (step >= rest_steps) {
          frame.fitness_so_far = task.ScoreSoFar(recording.layout, world);
          frame.stage = task.Stage();
          if (!recording.marker)
            recording.marker = task.Marker();
          if (step == rest_steps)
            recording.slots = task.GoalSlots();
          const std::vector<bool> placed = task.PlacedBoxes(world);
          for (size_t b = 0; b < placed.size(); ++b) {
            if (placed[b])
              frame.placed_boxes.push_back(static_cast<int>(b));
          }
        }
        recording.frames.push_back(std::move(frame));
      });
  recording.start_com = recording.frames.empty() ? Eigen::Vector3d::Zero()
                        : rest_steps > 0 && rest_steps <= static_cast<int>(recording.frames.size())
                            ? recording.frames[static_cast<size_t>(rest_steps - 1)].com
                            : recording.frames.front().com;
  return recording;
}

}  // namespace molecube::replay
