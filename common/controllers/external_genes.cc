#include "common/controllers/external_genes.h"

#include "common/controller.h"
#include "common/range_check.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {
namespace {

class External final : public ControllerGenes {
 public:
  int GeneSize(const ControllerChoice&) const override { return 0; }
  ValueRange Range(int, const ControllerChoice&) const override { return {0, 0}; }
  std::string ValueName(int, const ControllerChoice&) const override { return "none"; }
  std::string SpecError(const ControllerChoice& spec) const override {
    return Positive("external.max_velocity_rad_s", spec.Get<ExternalSpec>().max_velocity_rad_s,
                    1000);
  }
  double MaxTargetVelocity(const ControllerChoice& spec) const override {
    return spec.Get<ExternalSpec>().max_velocity_rad_s;
  }
  // Its latch commands come from outside too, with the motors'.
  bool DrivesLatches(const ControllerChoice&) const override { return true; }
};
const External kExternal;

ControllerChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::ExternalSpec&>(message);
  return ControllerChoice::Of(ExternalSpec{m.max_velocity_rad_s()});
}

void ToProto(const ControllerChoice& spec, google::protobuf::Message* message) {
  static_cast<v1::ExternalSpec*>(message)->set_max_velocity_rad_s(
      spec.Get<ExternalSpec>().max_velocity_rad_s);
}

const bool kRegistered = RegisterControllerKind({
    .name = ExternalSpec::kKind,
    .hash_id = 4,
    .genes = &kExternal,
    .defaults =
        [] {
          return ControllerChoice::Of(ExternalSpec{});
        },
    .from_proto = FromProto,
    .to_proto = ToProto,
});

}  // namespace
}  // namespace molecube
