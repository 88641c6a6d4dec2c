#include "common/controllers/neural_genes.h"

#include <cmath>

#include <fmt/format.h>

#include "common/controller.h"

namespace molecube {

namespace {

const char* const kInputNames[kNeuralInputs] = {
    "bias",      "sin(angle)", "cos(angle)", "joint velocity", "gravity x", "gravity y",
    "gravity z", "clock sin",  "clock cos",  "parent message", "face 0",    "face 1",
    "face 2",    "face 3",     "face 4",     "face 5",         "task 0",    "task 1"};

class Neural final : public ControllerGenes {
 public:
  const char* Name() const override { return "NEURAL"; }

  int GeneSize(const ControllerSpec&) const override { return kNeuralGeneSize; }

  ValueRange Range(int, const ControllerSpec& spec) const override {
    return {-spec.neural.max_weight_steps, spec.neural.max_weight_steps};
  }

  std::string ValueName(int i, const ControllerSpec&) const override {
    return fmt::format("weight {} ({} <- {})", i,
                       i / kNeuralInputs == kNeuralMotorOutput ? "motor" : "message",
                       kInputNames[i % kNeuralInputs]);
  }

  std::string SpecError(const ControllerSpec& spec) const override {
    const NeuralSpec& n = spec.neural;
    if (!(std::isfinite(n.weight_step) && n.weight_step > 0 && n.weight_step <= 100))
      return fmt::format("neural.weight_step = {} is outside (0, 100]", n.weight_step);
    if (n.max_weight_steps < 0 || n.max_weight_steps > 10000)
      return fmt::format("neural.max_weight_steps = {} is outside [0, 10000]", n.max_weight_steps);
    if (!(std::isfinite(n.max_velocity_rad_s) && n.max_velocity_rad_s > 0 &&
          n.max_velocity_rad_s <= 1000)) {
      return fmt::format("neural.max_velocity_rad_s = {} is outside (0, 1000]",
                         n.max_velocity_rad_s);
    }
    if (!(std::isfinite(n.clock_period_s) && n.clock_period_s >= 0 && n.clock_period_s <= 1e4))
      return fmt::format("neural.clock_period_s = {} is outside [0, 1e4]", n.clock_period_s);
    return "";
  }

  double MaxTargetVelocity(const ControllerSpec& spec) const override {
    return spec.neural.max_velocity_rad_s;
  }

  // Small weights more often than large ones: each the mean of two uniform
  // draws (a triangular distribution over the range), so a random network
  // starts near its linear regime instead of saturated.
  Gene Random(const ControllerSpec& spec, Rng& rng) const override {
    const int m = spec.neural.max_weight_steps;
    Gene gene;
    for (int i = 0; i < kNeuralGeneSize; ++i) {
      const int64_t a = rng.UniformInt(-m, m);
      const int64_t b = rng.UniformInt(-m, m);
      gene.push_back(static_cast<int>((a + b) / 2));
    }
    return gene;
  }
};

}  // namespace

const ControllerGenes& NeuralGenes() {
  static const Neural neural;
  return neural;
}

}  // namespace molecube
