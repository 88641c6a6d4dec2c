// Robust fitness: the perturbation each trial of an evaluation runs under,
// and how the trials' results make the evaluation's one result. Trial k's
// perturbation is a function of (SimConfig.trials.seed, k) alone, drawn with
// the project's own distributions, so every genome of a run, on any worker,
// meets the same ones (common random numbers); trial 0 is the nominal
// physics. docs/simulation.md, "Robust fitness", has the measurements
// behind the defaults.
#pragma once

#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/evaluation.h"
#include "common/sim_config.h"

namespace molecube {

struct TrialPerturbation {
  int trial = 0;
  double friction_scale = 1.0;  // multiplies SimConfig::friction
  double torque_scale = 1.0;    // multiplies motor_max_torque_nm
  double tilt_deg = 0.0;        // the extra slope, towards tilt_azimuth_deg
  double tilt_azimuth_deg = 0.0;
  // Per module of the body, in body order (max_modules entries): the factor
  // on its mass and inertia, and the joint angle held while resting (rad).
  std::vector<double> mass_scales;
  std::vector<double> rest_angles_rad;
};

// Trial `trial` (in [0, trials.count)) of `config`. Trial 0 changes nothing.
TrialPerturbation DrawTrial(const SimConfig& config, int trial);

// `config` with the perturbation's friction, torque and slope (the masses
// and rest angles are the simulator's to apply). Trial 0: `config` itself.
SimConfig TrialConfig(const SimConfig& config, const TrialPerturbation& perturbation);

// {"trial", "friction_scale", "torque_scale", "tilt_deg", "tilt_azimuth_deg",
//  "mass_scales", "rest_angles_deg"}: what the run store and molecube-sim
// show; the module lists cut to `modules` entries.
nlohmann::json PerturbationJson(const TrialPerturbation& perturbation, int modules);

// The evaluation's result from its trials' (in trial order, one per trial):
// INVALID if any is, else UNSTABLE if any is (the reason names the trial),
// else OK with the configured aggregate of the fitnesses. Steps and wall
// time add up; the metrics are the nominal trial's. `trials` keeps
// the per-trial results. With one trial, that trial's result.
EvaluationResult AggregateTrials(std::vector<EvaluationResult> trials, const TrialSpec& spec);

// The standard deviation of the trials' fitnesses (over all trials, not a
// sample estimate); 0 with fewer than two trials or when not OK.
double TrialSpread(const EvaluationResult& result);

}  // namespace molecube
