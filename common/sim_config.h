// How a creature is simulated and scored: the C++ mirror of
// molecube.v1.SimConfig, whose comments give every field's unit and range.
// The defaults here equal the schema's (a test guards it). A plain value.
#pragma once

#include <vector>

#include "common/controller.h"
#include "common/directive.h"
#include "common/genome.h"
#include "common/representation.h"
#include "common/task_spec.h"
#include "common/trial_spec.h"
#include "common/validity.h"

namespace molecube {

// The motors (molecube.v1.MotorSpec, whose comments say what each model is).
enum class MotorModel { kVelocityRow = 0, kDcServo = 1 };
struct MotorSpec {
  MotorModel model = MotorModel::kDcServo;
  double no_load_speed_rad_s = 6.2;
  // The servo's position loop (worker/sim/servo_loop.h): 0, a velocity
  // servo; else (1/s) it also turns its angle's lag behind the integral of
  // its commands back at this rate, the lag held within ±max_lag_rad.
  double position_gain_per_s = 10.0;
  double max_lag_rad = 0.5;
  friend bool operator==(const MotorSpec&, const MotorSpec&) = default;
};

// The solver's steps (molecube.v1.SolverSpec).
struct SolverSpec {
  int substeps = 2;
  friend bool operator==(const SolverSpec&, const SolverSpec&) = default;
};

// The controller's clock (molecube.v1.ControlSpec).
struct ControlSpec {
  double rate_hz = 60.0;
  double PeriodS() const { return 1.0 / rate_hz; }
  friend bool operator==(const ControlSpec&, const ControlSpec&) = default;
};

// Connectors (molecube.v1.ConnectorSpec; docs/reconfiguration.md): every
// free face of a module can weld to a free face of another body while a
// molecube on either side latches.
struct ConnectorSpec {
  bool enabled = false;
  double capture_distance_modules = 0.1;
  double capture_angle_deg = 10.0;
  double capture_offset_modules = 0.25;
  double break_force_n = 30.0;
  double break_torque_nm = 3.0;
  friend bool operator==(const ConnectorSpec&, const ConnectorSpec&) = default;
};

struct SimConfig {
  double module_size_m = 0.1;
  double molecube_mass_kg = 0.625;
  double passive_mass_kg = 0.4;
  double motor_max_torque_nm = 1.5;
  double friction = 0.8;
  double restitution = 0.0;
  double gravity_m_s2 = 9.81;
  double ground_tilt_deg = 0.0;
  double ground_tilt_azimuth_deg = 0.0;
  double time_step_s = 1.0 / 60.0;
  double rest_s = 5.0;
  double motion_s = 15.0;
  int solver_iterations = 10;
  double lateral_weight = 0.5;
  bool self_collision = true;
  RepresentationChoice representation = DefaultRepresentation();  // common/representation.h
  int max_modules = 30;
  int max_connections = 4;
  double max_speed_m_s = 50.0;
  double max_height_modules = 100.0;
  double sink_limit_modules = 0.5;
  // What drives the motors, with its settings (common/controller.h).
  ControllerChoice controller = DefaultController();
  TrialSpec trials;                 // robust fitness: one nominal trial by default
  TaskChoice task = DefaultTask();  // what the creature is asked to do (common/task_spec.h)
  ControlSpec control;
  MotorSpec motor;
  SolverSpec solver;
  ConnectorSpec connectors;
  // Genomes given in the config, which a scene of several creatures stands
  // beside the copies of the genome under test (Task::SceneGenomes).
  std::vector<Genome> partners;

  int RestSteps() const;
  int MotionSteps() const;
  // Physics steps per control tick: the period over time_step_s, rounded
  // (SimConfigError refuses a step that does not divide the period).
  int StepsPerTick() const;
  // The step the integrator takes: time_step_s / solver.substeps.
  double PhysicsStepS() const { return time_step_s / solver.substeps; }
  // What the simulator accepts: 1..max_modules modules, max_connections.
  BodyLimits Limits() const { return {1, max_modules, max_connections, connectors.enabled}; }
  friend bool operator==(const SimConfig&, const SimConfig&) = default;
};

// "" when every field is within its documented range, else the first
// field that is not, by name, with its value and the range.
std::string SimConfigError(const SimConfig& config);

}  // namespace molecube
