#include "common/trial_spec.h"

#include <cmath>

#include <fmt/format.h>

namespace molecube {

const char* AggregateName(TrialAggregate aggregate) {
  switch (aggregate) {
    case TrialAggregate::kMean:
      return "MEAN";
    case TrialAggregate::kMin:
      return "MIN";
    case TrialAggregate::kQuantile:
      return "QUANTILE";
  }
  return "UNSPECIFIED";
}

bool TrialSpec::Perturbs() const {
  return friction_range > 0 || torque_range > 0 || mass_range > 0 || tilt_deg > 0 ||
         rest_angle_deg > 0;
}

namespace {

std::string OutOfRange(const char* name, double value, double low, double high) {
  if (std::isfinite(value) && value >= low && value <= high)
    return "";
  return fmt::format("trials.{} = {} is outside [{}, {}]", name, value, low, high);
}

}  // namespace

std::string TrialSpecError(const TrialSpec& s) {
  for (std::string error : {
           OutOfRange("count", s.count, 1, 64),
           OutOfRange("friction_range", s.friction_range, 0.0, 0.5),
           OutOfRange("torque_range", s.torque_range, 0.0, 0.5),
           OutOfRange("mass_range", s.mass_range, 0.0, 0.5),
           OutOfRange("tilt_deg", s.tilt_deg, 0.0, 10.0),
           OutOfRange("rest_angle_deg", s.rest_angle_deg, 0.0, 20.0),
           OutOfRange("quantile", s.quantile, 0.0, 1.0),
       }) {
    if (!error.empty())
      return error;
  }
  return "";
}

}  // namespace molecube
