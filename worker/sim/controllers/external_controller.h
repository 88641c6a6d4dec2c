// EXTERNAL (common/controllers/external_genes.h): each joint's target is the
// command given from outside (Episode::SetCommands, worker/sim/episode.h),
// held until the next is given. Reads no sensor: its driver does.
#pragma once

#include <span>
#include <vector>

#include "worker/sim/controller.h"

namespace molecube::sim {

class ExternalController final : public Controller {
 public:
  ExternalController(size_t joints, double max_velocity_rad_s)
      : commands_(joints, 0.0), latches_(joints, 0), max_velocity_(max_velocity_rad_s) {}
  // The next ticks' commands (rad/s, the creature's joints in order),
  // clamped to +-max_velocity_rad_s, and with connectors each joint's
  // molecube's latch (1 on, 0 off; empty: all off). Precondition: one
  // velocity per joint, finite; no latch or one per joint.
  void Set(std::span<const double> velocities, std::span<const uint8_t> latches);
  void Targets(const Sensors& sensors, std::span<double> targets) override;
  void Latches(const Sensors& sensors, std::span<uint8_t> latches) override;

 private:
  std::vector<double> commands_;
  std::vector<uint8_t> latches_;
  double max_velocity_;
};

}  // namespace molecube::sim
