// ASSEMBLE: copies of the creature under test, and any partners the config
// gives (SimConfig::partners), standing apart, find each other and weld
// into one robot, which then holds together and walks
// (docs/reconfiguration.md, molecube.v1.AssembleSpec). The fitness has
// stages, each worth more than any progress in the one before it:
//   1. approach, while no two creatures have welded: the share of the
//      distance between the two nearest ones' centres of mass that they
//      closed, at best (0 to 1; 1 once they weld);
//   2. weld: weld_weight for each distinct pair of creatures welded at
//      once, the most there ever were (welding, letting go and welding again
//      earns nothing more); the largest welded group then (most
//      creatures, the first among equals) is the robot;
//   3. hold: hold_weight times the share of the motion phase that robot
//      was whole (its creatures welded together, directly or through each
//      other), from the step it formed in: a weld let go of at once builds
//      nothing, and one that ends the motion holding builds the most;
//   4. walk: how far (paper eq. 2, module units, at least 0) the robot's
//      centre of mass moved from where it formed to where it last was whole.
// Metrics: approach, pairs_welded_max, group_copies (the robot's
// creatures, copies or partners), group_formed_s (-1 if none),
// group_held_s, group_forward_modules, and the connectors' counts
// (captures, releases, breaks, welds_at_end).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "common/portable_math.h"
#include "common/tasks/assemble_spec.h"
#include "worker/sim/fitness.h"
#include "worker/sim/scene_layout.h"
#include "worker/sim/task.h"
#include "worker/sim/weld_parts.h"

namespace molecube::sim {
namespace {

class AssembleTask final : public Task {
 public:
  explicit AssembleTask(const SimConfig& config)
      : config_(config), spec_(config.task.Get<AssembleSpec>()) {}

  // The copies of the genome under test, then the config's partners.
  std::vector<Genome> SceneGenomes(const Genome& tested) const override {
    std::vector<Genome> genomes(static_cast<size_t>(spec_.copies), tested);
    genomes.insert(genomes.end(), config_.partners.begin(), config_.partners.end());
    return genomes;
  }

  // On a circle about the origin, each facing its centre, neighbours'
  // footprints gap_modules apart: copy k at the angle -90° + k 360° / n,
  // turned so that its +y points at the centre.
  std::vector<Eigen::Isometry3d> Place(const std::vector<CreatureLayout>& layouts) const override {
    const double s = config_.module_size_m;
    double reach = 0;
    for (const CreatureLayout& layout : layouts)
      reach = std::max(reach, FootprintRadius(layout, s));
    const auto n = static_cast<double>(layouts.size());
    const double spacing = 2 * reach + spec_.gap_modules * s;  // neighbours' centres
    const double radius = spacing / (2 * portable::Sin(std::numbers::pi / n));
    std::vector<Eigen::Isometry3d> poses;
    for (size_t k = 0; k < layouts.size(); ++k) {
      const double angle =
          -std::numbers::pi / 2 + 2 * std::numbers::pi * static_cast<double>(k) / n;
      const double yaw = angle + std::numbers::pi / 2;
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() << portable::Cos(yaw), -portable::Sin(yaw), 0, portable::Sin(yaw),
          portable::Cos(yaw), 0, 0, 0, 1;
      pose.translation() << radius * portable::Cos(angle), radius * portable::Sin(angle), 0;
      poses.push_back(pose);
    }
    return poses;
  }

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    group_mass_.assign(static_cast<size_t>(layout.group_count), 0.0);
    for (const Part& part : layout.parts)
      group_mass_[static_cast<size_t>(part.group)] += part.mass.mass;
    creature_mass_.clear();
    for (const CreatureRange& creature : layout.creatures) {
      double mass = 0;
      for (int g = creature.first_group; g < creature.first_group + creature.group_count; ++g)
        mass += group_mass_[static_cast<size_t>(g)];
      creature_mass_.push_back(mass);
    }
    start_gap_ = NearestPairDistance(layout, world);
    closest_gap_ = start_gap_;
  }

  std::string Observe(const CreatureLayout& layout, const CreatureWorld& world) override {
    const std::vector<std::pair<int, int>> pairs = WeldedPartPairs(layout, world.Welds());
    const auto copies = static_cast<int>(layout.creatures.size());
    ++steps_;
    if (pairs_max_ == 0)
      closest_gap_ = std::min(closest_gap_, NearestPairDistance(layout, world));
    const std::vector<int> groups = WeldedGroups(copies, pairs);
    if (static_cast<int>(pairs.size()) > pairs_max_) {
      pairs_max_ = static_cast<int>(pairs.size());
      group_.clear();
      for (int label = 0; label < copies; ++label) {
        std::vector<int> members;
        for (int c = 0; c < copies; ++c) {
          if (groups[static_cast<size_t>(c)] == label)
            members.push_back(c);
        }
        if (members.size() > group_.size())
          group_ = std::move(members);
      }
      group_start_ = GroupCentre(layout, world);
      group_end_ = group_start_;
      group_formed_step_ = steps_;
      held_steps_ = 1;
      whole_now_ = true;
    } else if (!group_.empty()) {
      bool whole = true;
      for (int c : group_)
        whole =
            whole && groups[static_cast<size_t>(c)] == groups[static_cast<size_t>(group_.front())];
      if (whole) {
        group_end_ = GroupCentre(layout, world);
        ++held_steps_;
      }
      whole_now_ = whole;
    }
    return "";
  }

  TaskScore Score(const CreatureLayout&, const CreatureWorld&) const override {
    const double approach =
        pairs_max_ > 0 ? 1.0
                       : std::clamp((start_gap_ - closest_gap_) / start_gap_, 0.0, 1.0 - 1e-9);
    const double forward =
        group_.empty() ? 0.0 : std::max(0.0, LocomotionFitness(group_start_, group_end_, config_));
    const double hold = static_cast<double>(held_steps_) / config_.MotionSteps();
    TaskScore score{approach + spec_.weld_weight * pairs_max_ + spec_.hold_weight * hold + forward,
                    {}};
    score.metrics = {
        {"approach", approach},
        {"pairs_welded_max", static_cast<double>(pairs_max_)},
        {"group_copies", static_cast<double>(group_.size())},
        {"group_formed_s",
         group_.empty() ? -1.0 : static_cast<double>(group_formed_step_ - 1) * config_.time_step_s},
        {"group_forward_modules", forward},
        {"group_held_s", static_cast<double>(held_steps_) * config_.time_step_s},
    };
    return score;
  }

  std::string Stage() const override {
    const double held_s = static_cast<double>(held_steps_) * config_.time_step_s;
    if (pairs_max_ == 0) {
      return fmt::format("approach: {:.0f}% of the gap closed",
                         100 * std::max(0.0, (start_gap_ - closest_gap_) / start_gap_));
    }
    if (whole_now_) {
      return fmt::format("welded: {} creatures as one robot, held {:.1f} s, walked {:+.2f} modules",
                         group_.size(), held_s,
                         LocomotionFitness(group_start_, group_end_, config_));
    }
    return fmt::format("apart again, after holding {:.1f} s", held_s);
  }

 private:
  Eigen::Vector3d CreatureCentre(const CreatureRange& creature, const CreatureWorld& world) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double mass = 0;
    for (int g = creature.first_group; g < creature.first_group + creature.group_count; ++g) {
      sum += group_mass_[static_cast<size_t>(g)] * world.Group(g).com;
      mass += group_mass_[static_cast<size_t>(g)];
    }
    return sum / mass;
  }

  Eigen::Vector3d GroupCentre(const CreatureLayout& layout, const CreatureWorld& world) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double mass = 0;
    for (int c : group_) {
      const double m = creature_mass_[static_cast<size_t>(c)];
      sum += m * CreatureCentre(layout.creatures[static_cast<size_t>(c)], world);
      mass += m;
    }
    return sum / mass;
  }

  // The smallest horizontal distance between two creatures' centres of mass.
  double NearestPairDistance(const CreatureLayout& layout, const CreatureWorld& world) const {
    std::vector<Eigen::Vector3d> centres;
    for (const CreatureRange& creature : layout.creatures)
      centres.push_back(CreatureCentre(creature, world));
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t a = 0; a < centres.size(); ++a) {
      for (size_t b = a + 1; b < centres.size(); ++b)
        nearest = std::min(nearest, (centres[a] - centres[b]).head<2>().norm());
    }
    return nearest;
  }

  const SimConfig config_;
  const AssembleSpec spec_;
  std::vector<double> group_mass_;     // by rigid group of the layout
  std::vector<double> creature_mass_;  // by creature of the scene
  double start_gap_ = 1, closest_gap_ = 1;
  long steps_ = 0;  // motion steps observed
  int pairs_max_ = 0;
  std::vector<int> group_;  // the largest welded group's creatures when pairs_max_ first held
  long group_formed_step_ = 0;
  bool whole_now_ = false;
  long held_steps_ = 0;  // motion steps the group was whole, from the one it formed in on
  Eigen::Vector3d group_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d group_end_ = Eigen::Vector3d::Zero();
};

const bool kRegistered =
    RegisterTask(AssembleSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<AssembleTask>(config);
    });

}  // namespace
}  // namespace molecube::sim
