#include "worker/sim/tasks/locomotion_task.h"

#include <string>

#include "worker/sim/fitness.h"

namespace molecube::sim {

namespace {

class LocomotionTask final : public Task {
 public:
  explicit LocomotionTask(const SimConfig& config) : config_(config) {}

  void Begin(const CreatureLayout& layout, CreatureWorld& world) override {
    start_ = CentreOfMass(layout, world);
  }

  TaskScore Score(const CreatureLayout& layout, const CreatureWorld& world) const override {
    const Eigen::Vector3d end = CentreOfMass(layout, world);
    return {LocomotionFitness(start_, end, config_),
            DisplacementMetrics(start_, end, config_.module_size_m)};
  }

 private:
  const SimConfig config_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
};

const bool kRegistered =
    RegisterTask(LocomotionSpec::kKind, [](const SimConfig& config, int) -> std::unique_ptr<Task> {
      return std::make_unique<LocomotionTask>(config);
    });

}  // namespace

std::vector<Metric> DisplacementMetrics(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                        double module_size_m, const char* prefix) {
  const std::string p(prefix);
  return {{p + "dx_modules", (end.x() - start.x()) / module_size_m},
          {p + "dy_modules", (end.y() - start.y()) / module_size_m}};
}

}  // namespace molecube::sim
