// DISTANCE: walk as far as possible in any direction. Fitness: the
// horizontal distance of the centre of mass from where it settled, plus
// height_weight times the height it gained, in module units (no heading is
// preferred, as in undirected-locomotion benchmarks). Metrics: dx_modules,
// dy_modules, dz_modules.
#include <memory>

#include "common/tasks/distance_spec.h"
#include "worker/sim/fitness.h"
#include "worker/sim/task.h"
#include "worker/sim/tasks/locomotion_task.h"

namespace molecube::sim {
namespace {

class DistanceTask final : public Task {
 public:
  explicit DistanceTask(const SimConfig& config)
      : spec_(config.task.Get<DistanceSpec>()), module_size_m_(config.module_size_m) {}

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    start_ = CentreOfMass(layout, world);
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const Eigen::Vector3d end = CentreOfMass(layout, world);
    const Eigen::Vector3d d = (end - start_) / module_size_m_;
    TaskScore score{d.head<2>().norm() + spec_.height_weight * d.z(),
                    DisplacementMetrics(start_, end, module_size_m_)};
    score.metrics.push_back({"dz_modules", d.z()});
    return score;
  }

 private:
  const DistanceSpec spec_;
  const double module_size_m_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
};

const bool kRegistered =
    RegisterTask(DistanceSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<DistanceTask>(config);
    });

}  // namespace
}  // namespace molecube::sim
