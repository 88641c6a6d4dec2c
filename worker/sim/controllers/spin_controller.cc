// SPIN (common/controllers/spin_genes.h): each joint's target is its
// module's constant velocity. Reads no sensor.

#include <vector>

#include "common/controllers/spin_genes.h"
#include "worker/sim/controller.h"

namespace molecube::sim {
namespace {

class SpinController final : public Controller {
 public:
  SpinController(const Genome& genome, const CreatureLayout& layout, const SimConfig& config) {
    const double step = config.controller.Get<SpinSpec>().velocity_step;
    for (const Joint& joint : layout.joints)
      velocity_.push_back(step * genome.modules[static_cast<size_t>(joint.module)].gene[0]);
  }

  void Targets(const Sensors&, std::span<double> targets) override {
    for (size_t j = 0; j < velocity_.size(); ++j)
      targets[j] = velocity_[j];
  }

 private:
  std::vector<double> velocity_;  // rad/s, per joint
};

std::unique_ptr<Controller> MakeSpinController(const Genome& genome, const CreatureLayout& layout,
                                               const SimConfig& config) {
  return std::make_unique<SpinController>(genome, layout, config);
}

const bool kRegistered = RegisterControllerRuntime(SpinSpec::kKind, MakeSpinController);

}  // namespace
}  // namespace molecube::sim
