#include "python/bindings/record.h"

#include <chrono>

#include "worker/sim/episode.h"

namespace molecube::python {

EvaluationResult RecordTrial(const Genome& genome, const SimConfig& config, int trial,
                             Trajectory* out) {
  const auto started = std::chrono::steady_clock::now();
  EvaluationResult result;
  if (std::string why = sim::WhyNotEvaluable(genome, config, trial); !why.empty()) {
    result.status = EvalStatus::kInvalid;
    result.reason = std::move(why);
    return result;
  }
  sim::Episode episode(genome, config, trial);
  const sim::CreatureLayout& layout = episode.layout();
  const sim::CreatureWorld& world = episode.world();
  out->groups = layout.group_count;
  out->joints = static_cast<int>(layout.joints.size());
  const double dt = episode.config().time_step_s;
  while (!episode.ended()) {
    const bool tick = episode.AtTick();
    if (tick) {
      out->time_s.push_back((episode.steps() - episode.rest_steps()) * dt);
      const Eigen::Vector3d com = sim::CentreOfMass(layout, world);
      out->com.insert(out->com.end(), com.data(), com.data() + 3);
      for (int g = 0; g < layout.group_count; ++g) {
        const Eigen::Isometry3d pose = world.Group(g).pose;
        const Eigen::Vector3d p = pose.translation();
        const Eigen::Quaterniond q(pose.rotation());
        out->positions.insert(out->positions.end(), p.data(), p.data() + 3);
        out->quaternions.insert(out->quaternions.end(), {q.w(), q.x(), q.y(), q.z()});
      }
      episode.PeekSensors([&](const sim::Sensors& sensors) {
        for (int j = 0; j < out->joints; ++j) {
          out->joint_angles.push_back(sensors.JointAngle(j));
          out->joint_velocities.push_back(sensors.JointVelocity(j));
        }
      });
      const std::vector<int> contacts = world.GroundContactPoints();
      out->ground_contacts.insert(out->ground_contacts.end(), contacts.begin(), contacts.end());
    }
    const bool sane = episode.Step();
    if (tick) {
      // The commands the tick gave, from the state recorded above.
      const std::vector<double>& commands = episode.Commands();
      out->commands.insert(out->commands.end(), commands.begin(), commands.end());
      const std::vector<uint8_t>& latches = episode.LatchCommands();
      out->latches.insert(out->latches.end(), latches.begin(), latches.end());
    }
    if (!sane)
      break;
  }
  result = episode.Result();
  result.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace molecube::python
