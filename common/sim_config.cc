#include "common/sim_config.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/range_check.h"

namespace molecube {

int SimConfig::RestSteps() const {
  return static_cast<int>(std::lround(rest_s / time_step_s));
}
int SimConfig::MotionSteps() const {
  return static_cast<int>(std::lround(motion_s / time_step_s));
}
int SimConfig::StepsPerTick() const {
  return std::max(1, static_cast<int>(std::lround(control.PeriodS() / time_step_s)));
}

std::string SimConfigError(const SimConfig& c) {
  for (std::string error : {
           Positive("module_size_m", c.module_size_m, 10.0),
           Positive("molecube_mass_kg", c.molecube_mass_kg, 1000.0),
           Positive("passive_mass_kg", c.passive_mass_kg, 1000.0),
           Positive("motor_max_torque_nm", c.motor_max_torque_nm, 1e6),
           OutOfRange("friction", c.friction, 0.0, 2.0),
           OutOfRange("restitution", c.restitution, 0.0, 1.0),
           OutOfRange("gravity_m_s2", c.gravity_m_s2, 0.0, 1000.0),
           OutOfRange("ground_tilt_deg", c.ground_tilt_deg, 0.0, 45.0),
           OutOfRange("ground_tilt_azimuth_deg", c.ground_tilt_azimuth_deg, -360.0, 360.0),
           Positive("time_step_s", c.time_step_s, 0.1),
           OutOfRange("rest_s", c.rest_s, 0.0, 3600.0),
           OutOfRange("motion_s", c.motion_s, 0.0, 3600.0),
           OutOfRange("solver_iterations", c.solver_iterations, 1, 200),
           OutOfRange("lateral_weight", c.lateral_weight, -100.0, 100.0),
           OutOfRange("max_modules", c.max_modules, 1, 64),
           OutOfRange("max_connections", c.max_connections, 1, 6),
           Positive("max_speed_m_s", c.max_speed_m_s, 1e6),
           Positive("max_height_modules", c.max_height_modules, 1e6),
           Positive("sink_limit_modules", c.sink_limit_modules, 1e6),
           OutOfRange("control.rate_hz", c.control.rate_hz, 1.0, 1000.0),
           Positive("motor.no_load_speed_rad_s", c.motor.no_load_speed_rad_s, 1000.0),
           OutOfRange("motor.position_gain_per_s", c.motor.position_gain_per_s, 0.0, 1000.0),
           Positive("motor.max_lag_rad", c.motor.max_lag_rad, 3.14159),
           OutOfRange("solver.substeps", c.solver.substeps, 1, 64),
           Positive("connectors.capture_distance_modules", c.connectors.capture_distance_modules,
                    1.0),
           Positive("connectors.capture_angle_deg", c.connectors.capture_angle_deg, 45.0),
           Positive("connectors.capture_offset_modules", c.connectors.capture_offset_modules, 0.5),
           Positive("connectors.break_force_n", c.connectors.break_force_n, 1e6),
           Positive("connectors.break_torque_nm", c.connectors.break_torque_nm, 1e6),
       }) {
    if (!error.empty())
      return error;
  }
  // The ticks fall on physics steps, so a finer step moves none of them.
  const double steps_per_tick = c.control.PeriodS() / c.time_step_s;
  if (std::abs(steps_per_tick - std::round(steps_per_tick)) > 1e-6 * steps_per_tick ||
      std::round(steps_per_tick) < 1) {
    return fmt::format(
        "time_step_s = {} does not divide the control period 1 / control.rate_hz = {} s: "
        "the control ticks must fall on physics steps",
        c.time_step_s, c.control.PeriodS());
  }
  if (std::string error = ControllerSpecError(c.controller); !error.empty())
    return error;
  if (std::string error = TrialSpecError(c.trials); !error.empty())
    return error;
  if (std::string error = TaskSpecError(c.task); !error.empty())
    return error;
  // Trials that differ in nothing would only cost time; TARGET's differ in
  // their bearings.
  const bool trials_differ = c.trials.Perturbs() || TaskTrialsDiffer(c.task);
  if (c.trials.count > 1 && !trials_differ) {
    return fmt::format(
        "trials.count = {} but no perturbation range is set (friction_range, "
        "torque_range, mass_range, tilt_deg, rest_angle_deg) and the task's trials do not "
        "differ: every trial would repeat the nominal one",
        c.trials.count);
  }
  if (c.motor.model != MotorModel::kVelocityRow && c.motor.model != MotorModel::kDcServo)
    return fmt::format("motor.model = {} is not a known motor model",
                       static_cast<int>(c.motor.model));
  if (std::string error = RepresentationError(c.representation); !error.empty())
    return error;
  if (const RepresentationKind* kind = FindRepresentationKind(c.representation.kind());
      kind != nullptr && kind->config_error != nullptr) {
    if (std::string error = kind->config_error(c); !error.empty())
      return error;
  }
  if (c.connectors.enabled && !GenesOf(c.controller).DrivesLatches(c.controller)) {
    return fmt::format(
        "connectors.enabled needs a controller that drives latches, and {} has no latch genes "
        "(SINE, NEURAL and CPG do: docs/reconfiguration.md)",
        c.controller.kind());
  }
  if (!c.connectors.enabled && TaskNeedsConnectors(c.task)) {
    return fmt::format(
        "task.type = \"{}\" needs connectors: its creatures weld to each other, so set "
        "connectors {{ enabled: true }} (docs/reconfiguration.md)",
        c.task.kind());
  }
  if (c.connectors.enabled && c.representation.kind() != DefaultRepresentation().kind()) {
    return fmt::format(
        "connectors.enabled needs representation {}: the welds are rows of its solver, and {} "
        "has none",
        DefaultRepresentation().kind(), c.representation.kind());
  }
  if (std::string error = TaskSceneError(c.task, static_cast<int>(c.partners.size()));
      !error.empty()) {
    return error;
  }
  // Each partner as a genome under test would be: it is one of the scene's
  // creatures, driven by the config's controller.
  for (size_t i = 0; i < c.partners.size(); ++i) {
    if (const Validity v = CheckGenome(c.partners[i], c.Limits(), c.controller); !v.ok())
      return fmt::format("partners[{}]: {}", i, v.Message());
  }
  return "";
}

}  // namespace molecube
