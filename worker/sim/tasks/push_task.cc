#include "worker/sim/tasks/push_task.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "worker/sim/fitness.h"
#include "worker/sim/group_bodies.h"
#include "worker/sim/tasks/locomotion_task.h"

namespace molecube::sim {

namespace {

class PushTask final : public Task {
 public:
  explicit PushTask(const SimConfig& config) : config_(config) {}

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    start_ = CentreOfMass(layout, world);
    const BoxBody box = PlaceBox(layout, world, config_);
    box_start_ = box.pose.translation();
    box_ = world.AddBox(box);
  }

  std::string Observe(const CreatureLayout&, const CreatureWorld& world) override {
    const GroupState s = world.Box(box_);
    if (!s.com.allFinite() || !s.linear_velocity.allFinite())
      return "the box: position or velocity is not finite";
    if (s.linear_velocity.norm() > config_.max_speed_m_s) {
      return fmt::format("the box: speed {:.1f} m/s above {} m/s", s.linear_velocity.norm(),
                         config_.max_speed_m_s);
    }
    if (s.com.z() < -config_.sink_limit_modules * config_.module_size_m)
      return fmt::format("the box sank {:.3f} m below the ground", -s.com.z());
    return "";
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const double s = config_.module_size_m;
    const Eigen::Vector3d box_end = world.Box(box_).com;
    TaskScore score{PushFitness(box_start_, box_end, config_),
                    DisplacementMetrics(start_, CentreOfMass(layout, world), s)};
    for (Metric& m : DisplacementMetrics(box_start_, box_end, s, "box_"))
      score.metrics.push_back(std::move(m));
    return score;
  }

  std::optional<Eigen::Vector3d> Marker() const override {
    if (box_ < 0)
      return std::nullopt;
    return box_start_;
  }

 private:
  const SimConfig config_;
  int box_ = -1;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_start_ = Eigen::Vector3d::Zero();
};

}  // namespace

BoxBody PlaceBox(const CreatureLayout& layout, const CreatureWorld& world,
                 const SimConfig& config) {
  const double s = config.module_size_m;
  // The creature's bounding box from its parts' true corners.
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, max_y = -min_x;
  for (const Part& part : layout.parts) {
    const Eigen::Isometry3d pose = world.Group(part.group).pose;
    const int orientation = layout.orientation_of_module[static_cast<size_t>(part.module)];
    for (const Eigen::Vector3d& v : ShrunkPartVertices(part.kind, orientation, s, 0.0)) {
      const Eigen::Vector3d w = pose * (part.module_centre + part.axes * v);
      min_x = std::min(min_x, w.x());
      max_x = std::max(max_x, w.x());
      max_y = std::max(max_y, w.y());
    }
  }
  const PushSpec& p = config.task.Get<PushSpec>();
  BoxBody box;
  box.size = Eigen::Vector3d(p.box_width_modules, p.box_depth_modules, p.box_height_modules) * s;
  box.mass_kg = p.box_mass_kg;
  box.friction = p.box_friction;
  box.pose.translation() = Eigen::Vector3d(
      (min_x + max_x) / 2, max_y + p.gap_modules * s + box.size.y() / 2, box.size.z() / 2);
  return box;
}

double PushFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                   const SimConfig& config) {
  return LocomotionFitness(start, end, config);
}

namespace {

const bool kRegistered =
    RegisterTask(PushSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<PushTask>(config);
    });

}  // namespace

}  // namespace molecube::sim
