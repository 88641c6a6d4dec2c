#include "worker/sim/controllers/external_controller.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "common/controllers/external_genes.h"

namespace molecube::sim {

void ExternalController::Set(std::span<const double> velocities, std::span<const uint8_t> latches) {
  MOLECUBE_CHECK(velocities.size() == commands_.size(), "{} commands for {} joints",
                 velocities.size(), commands_.size());
  MOLECUBE_CHECK(latches.empty() || latches.size() == latches_.size(),
                 "{} latch commands for {} joints", latches.size(), latches_.size());
  for (size_t j = 0; j < commands_.size(); ++j) {
    MOLECUBE_CHECK(std::isfinite(velocities[j]), "command {} is not finite", j);
    commands_[j] = std::clamp(velocities[j], -max_velocity_, max_velocity_);
    latches_[j] = latches.empty() ? 0 : static_cast<uint8_t>(latches[j] != 0);
  }
}

void ExternalController::Targets(const Sensors&, std::span<double> targets) {
  std::copy(commands_.begin(), commands_.end(), targets.begin());
}

void ExternalController::Latches(const Sensors&, std::span<uint8_t> latches) {
  std::copy(latches_.begin(), latches_.end(), latches.begin());
}

namespace {

std::unique_ptr<Controller> MakeExternalController(const Genome&, const CreatureLayout& layout,
                                                   const SimConfig& config) {
  return std::make_unique<ExternalController>(
      layout.joints.size(), config.controller.Get<ExternalSpec>().max_velocity_rad_s);
}

const bool kRegistered = RegisterControllerRuntime(ExternalSpec::kKind, MakeExternalController);

}  // namespace
}  // namespace molecube::sim
