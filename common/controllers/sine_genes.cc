#include "common/controllers/sine_genes.h"

#include <cmath>

#include <fmt/format.h>

#include "common/range_check.h"

namespace molecube {

namespace {

const char* const kFieldNames[kSineTermValues] = {"amplitude_steps", "frequency_steps",
                                                  "phase_steps"};

class Sine final : public ControllerGenes {
 public:
  const char* Name() const override { return "SINE"; }

  int GeneSize(const ControllerSpec& spec) const override {
    return kSineTermValues * spec.directives.terms_per_directive;
  }

  ValueRange Range(int i, const ControllerSpec& spec) const override {
    const DirectiveSpec& d = spec.directives;
    switch (i % kSineTermValues) {
      case 0:
        return {-d.max_amplitude_steps, d.max_amplitude_steps};
      case 1:
        return {-d.max_frequency_steps, d.max_frequency_steps};
      default:
        return {0, d.phase_divisions - 1};
    }
  }

  std::string ValueName(int i, const ControllerSpec&) const override {
    return fmt::format("term {}: {}", i / kSineTermValues, kFieldNames[i % kSineTermValues]);
  }

  std::string SpecError(const ControllerSpec& spec) const override {
    const DirectiveSpec& d = spec.directives;
    for (std::string error : {
             OutOfRange("directives.terms_per_directive", d.terms_per_directive, 1, kMaxSineTerms),
             Positive("directives.amplitude_step", d.amplitude_step, 1e3),
             OutOfRange("directives.max_amplitude_steps", d.max_amplitude_steps, 0, 1000),
             Positive("directives.frequency_step", d.frequency_step, 1e3),
             OutOfRange("directives.max_frequency_steps", d.max_frequency_steps, 0, 1000),
             // Phase steps are gene values: 16 bits.
             OutOfRange("directives.phase_divisions", d.phase_divisions, 1, 1 << 15),
             Positive("directives.tau_s", d.tau_s, 1e6),
         }) {
      if (!error.empty())
        return error;
    }
    return "";
  }

  double MaxTargetVelocity(const ControllerSpec& spec) const override {
    return molecube::MaxTargetVelocity(spec.directives);
  }
};

}  // namespace

const ControllerGenes& SineGenes() {
  static const Sine sine;
  return sine;
}

}  // namespace molecube
