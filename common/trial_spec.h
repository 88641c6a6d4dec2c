// The trials of a robust evaluation, as configured: the C++ mirror of
// molecube.v1.TrialSpec, whose comments give every field's meaning and
// range. Part of SimConfig. A plain value.
#pragma once

#include <cstdint>
#include <string>

namespace molecube {

enum class TrialAggregate { kMean = 0, kMin = 1, kQuantile = 2 };

// "MEAN", "MIN", "QUANTILE" (the schema's enum names).
const char* AggregateName(TrialAggregate aggregate);

struct TrialSpec {
  int count = 1;  // K; trial 0 is the nominal physics
  uint64_t seed = 0;
  double friction_range = 0.0;  // relative half-ranges
  double torque_range = 0.0;
  double mass_range = 0.0;
  double tilt_deg = 0.0;
  double rest_angle_deg = 0.0;
  TrialAggregate aggregate = TrialAggregate::kMean;
  double quantile = 0.25;

  // Whether any perturbation range is non-zero.
  bool Perturbs() const;
  friend bool operator==(const TrialSpec&, const TrialSpec&) = default;
};

// "" when every field is in range, else the first that is not, named as in
// a config file ("trials.friction_range = 0.7 is outside [0, 0.5]").
std::string TrialSpecError(const TrialSpec& spec);

}  // namespace molecube
