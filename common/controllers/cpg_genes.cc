#include "common/controllers/cpg_genes.h"

#include <cmath>

#include <fmt/format.h>

#include "common/controller.h"
#include "common/range_check.h"

namespace molecube {

namespace {

const char* const kValueNames[kCpgGeneSize] = {"amplitude_steps", "frequency_steps",
                                               "coupling_steps", "lag_steps", "feedback_steps"};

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
             Positive("cpg.amplitude_step", c.amplitude_step, 1000),
             OutOfRange("cpg.max_amplitude_steps", c.max_amplitude_steps, 0, 10000),
             Positive("cpg.frequency_step", c.frequency_step, 1000),
             OutOfRange("cpg.max_frequency_steps", c.max_frequency_steps, 0, 10000),
             Positive("cpg.coupling_step", c.coupling_step, 1000),
             OutOfRange("cpg.max_coupling_steps", c.max_coupling_steps, 0, 10000),
             OutOfRange("cpg.lag_divisions", c.lag_divisions, 1, 10000),
             Positive("cpg.feedback_step", c.feedback_step, 1000),
             OutOfRange("cpg.max_feedback_steps", c.max_feedback_steps, 0, 10000),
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
