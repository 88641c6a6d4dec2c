#include "common/controllers/cpg_genes.h"

#include <cmath>

#include <fmt/format.h>

#include "common/controller.h"

namespace molecube {

namespace {

const char* const kValueNames[kCpgGeneSize] = {"amplitude_steps", "frequency_steps",
                                               "coupling_steps", "lag_steps", "feedback_steps"};

std::string StepError(const char* name, double step) {
  if (std::isfinite(step) && step > 0 && step <= 1000)
    return "";
  return fmt::format("cpg.{} = {} is outside (0, 1000]", name, step);
}

std::string CountError(const char* name, int count, int low) {
  if (count >= low && count <= 10000)
    return "";
  return fmt::format("cpg.{} = {} is outside [{}, 10000]", name, count, low);
}

class Cpg final : public ControllerGenes {
 public:
  const char* Name() const override { return "CPG"; }

  int GeneSize(const ControllerSpec&) const override { return kCpgGeneSize; }

  ValueRange Range(int i, const ControllerSpec& spec) const override {
    const CpgSpec& c = spec.cpg;
    switch (i) {
      case kCpgAmplitude:
        return {-c.max_amplitude_steps, c.max_amplitude_steps};
      case kCpgFrequency:
        return {-c.max_frequency_steps, c.max_frequency_steps};
      case kCpgCoupling:
        return {0, c.max_coupling_steps};
      case kCpgLag:
        return {0, c.lag_divisions - 1};
      default:
        return {-c.max_feedback_steps, c.max_feedback_steps};
    }
  }

  std::string ValueName(int i, const ControllerSpec&) const override { return kValueNames[i]; }

  std::string SpecError(const ControllerSpec& spec) const override {
    const CpgSpec& c = spec.cpg;
    for (std::string error : {
             StepError("amplitude_step", c.amplitude_step),
             CountError("max_amplitude_steps", c.max_amplitude_steps, 0),
             StepError("frequency_step", c.frequency_step),
             CountError("max_frequency_steps", c.max_frequency_steps, 0),
             StepError("coupling_step", c.coupling_step),
             CountError("max_coupling_steps", c.max_coupling_steps, 0),
             CountError("lag_divisions", c.lag_divisions, 1),
             StepError("feedback_step", c.feedback_step),
             CountError("max_feedback_steps", c.max_feedback_steps, 0),
         }) {
      if (!error.empty())
        return error;
    }
    return "";
  }

  double MaxTargetVelocity(const ControllerSpec& spec) const override {
    return spec.cpg.max_amplitude_steps * spec.cpg.amplitude_step;
  }
};

}  // namespace

const ControllerGenes& CpgGenes() {
  static const Cpg cpg;
  return cpg;
}

}  // namespace molecube
