#include "common/directive.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "common/portable_math.h"

namespace molecube {

double TargetVelocity(const Directive& directive, const DirectiveSpec& spec, double t_s) {
  double v = 0.0;
  for (const SineTerm& term : directive.terms) {
    const double alpha = term.amplitude_steps * spec.amplitude_step;
    const double omega = term.frequency_steps * spec.frequency_step;
    const double phi = term.phase_steps * std::numbers::pi / spec.phase_divisions;
    v += alpha * portable::Sin(omega * std::numbers::pi * t_s / spec.tau_s + phi);
  }
  return v;
}

double MaxTargetVelocity(const DirectiveSpec& spec) {
  return spec.terms_per_directive * spec.max_amplitude_steps * spec.amplitude_step;
}

std::string DirectiveRangeError(const Directive& directive, const DirectiveSpec& spec) {
  for (size_t i = 0; i < directive.terms.size(); ++i) {
    const SineTerm& term = directive.terms[i];
    if (std::abs(term.amplitude_steps) > spec.max_amplitude_steps) {
      return fmt::format("term {}: amplitude_steps {} outside [-{}, {}]", i, term.amplitude_steps,
                         spec.max_amplitude_steps, spec.max_amplitude_steps);
    }
    if (std::abs(term.frequency_steps) > spec.max_frequency_steps) {
      return fmt::format("term {}: frequency_steps {} outside [-{}, {}]", i, term.frequency_steps,
                         spec.max_frequency_steps, spec.max_frequency_steps);
    }
    if (term.phase_steps < 0 || term.phase_steps >= spec.phase_divisions) {
      return fmt::format("term {}: phase_steps {} outside [0, {})", i, term.phase_steps,
                         spec.phase_divisions);
    }
  }
  return "";
}

}  // namespace molecube
