#include "common/controllers/neural_genes.h"

#include <cmath>

#include <fmt/format.h>

#include "common/controller.h"
#include "common/range_check.h"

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
    for (std::string error : {
             Positive("neural.weight_step", n.weight_step, 100),
             OutOfRange("neural.max_weight_steps", n.max_weight_steps, 0, 10000),
             Positive("neural.max_velocity_rad_s", n.max_velocity_rad_s, 1000),
             OutOfRange("neural.clock_period_s", n.clock_period_s, 0, 1e4),
         }) {
      if (!error.empty())
        return error;
    }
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
