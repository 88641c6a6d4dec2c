#include "common/controllers/spin_genes.h"

#include "common/controller.h"
#include "common/range_check.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

class Spin final : public ControllerGenes {
 public:
  int GeneSize(const ControllerChoice&) const override { return 1; }
  ValueRange Range(int, const ControllerChoice& spec) const override {
    const int m = spec.Get<SpinSpec>().max_velocity_steps;
    return {-m, m};
  }
  std::string ValueName(int, const ControllerChoice&) const override { return "velocity_steps"; }
  std::string SpecError(const ControllerChoice& spec) const override {
    const SpinSpec& s = spec.Get<SpinSpec>();
    return FirstError({
        Positive("spin.velocity_step", s.velocity_step, 100),
        OutOfRange("spin.max_velocity_steps", s.max_velocity_steps, 0, 10000),
    });
  }
  double MaxTargetVelocity(const ControllerChoice& spec) const override {
    const SpinSpec& s = spec.Get<SpinSpec>();
    return s.max_velocity_steps * s.velocity_step;
  }
};
const Spin kSpin;

ControllerChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::SpinSpec&>(message);
  return ControllerChoice::Of(SpinSpec{m.velocity_step(), ToInt(m.max_velocity_steps())});
}

void ToProto(const ControllerChoice& spec, google::protobuf::Message* message) {
  const SpinSpec& s = spec.Get<SpinSpec>();
  auto* m = static_cast<v1::SpinSpec*>(message);
  m->set_velocity_step(s.velocity_step);
  m->set_max_velocity_steps(static_cast<uint32_t>(s.max_velocity_steps));
}

const bool kRegistered = RegisterControllerKind({
    .name = SpinSpec::kKind,
    .hash_id = 3,
    .genes = &kSpin,
    .defaults =
        [] {
          return ControllerChoice::Of(SpinSpec{});
        },
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
