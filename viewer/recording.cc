#include "viewer/recording.h"

#include <algorithm>
#include <cmath>

#include "worker/sim/fitness.h"
#include "worker/sim/simulator.h"

namespace molecube::view {

double Recording::FitnessSoFar(int frame) const {
  if (!InMotion(frame) || frames.empty())
    return 0.0;
  return sim::LocomotionFitness(start_com, frames[static_cast<size_t>(frame)].com, config);
}

int Recording::FrameAt(double seconds) const {
  const int frame = static_cast<int>(std::lround(seconds / config.time_step_s)) - 1;
  return std::clamp(frame, 0, static_cast<int>(frames.size()) - 1);
}

Recording Record(const Genome& genome, const SimConfig& config, int trial) {
  Recording recording;
  recording.config = config;
  // The layout Evaluate builds for itself: BuildLayout is deterministic.
  recording.layout = sim::Prepare(genome, config, trial).layout;
  const int groups = recording.layout.group_count;
  recording.result =
      sim::Evaluate(genome, config, trial, [&](int, const sim::CreatureWorld& world) {
        Frame frame;
        frame.group_poses.reserve(static_cast<size_t>(groups));
        for (int g = 0; g < groups; ++g)
          frame.group_poses.push_back(world.Group(g).pose);
        frame.com = sim::CentreOfMass(recording.layout, world);
        recording.frames.push_back(std::move(frame));
      });
  const int rest = config.RestSteps();
  recording.start_com = recording.frames.empty() ? Eigen::Vector3d::Zero()
                        : rest > 0 && rest <= static_cast<int>(recording.frames.size())
                            ? recording.frames[static_cast<size_t>(rest - 1)].com
                            : recording.frames.front().com;
  return recording;
}

}  // namespace molecube::view
