#include "common/representations/mujoco_spec.h"

#include <fmt/format.h>

#include "common/range_check.h"
#include "common/representation.h"
#include "common/sim_config.h"
#include "molecube/v1/sim_config.pb.h"

namespace molecube {

bool MujocoBuilt() {
#ifdef MOLECUBE_MUJOCO
  return true;
#else
  return false;
#endif
}

namespace {

std::string Error(const RepresentationChoice& representation) {
  const auto& s = representation.Get<MujocoSpec>();
  if (s.iterations < 1 || s.iterations > 1000)
    return fmt::format("mujoco.iterations = {} is outside [1, 1000]", s.iterations);
  if (!(s.tolerance >= 0 && s.tolerance <= 1e-2))
    return fmt::format("mujoco.tolerance = {} is outside [0, 1e-2]", s.tolerance);
  if (std::string e = Positive("mujoco.contact_time_constant_s", s.contact_time_constant_s, 1);
      !e.empty())
    return e;
  if (std::string e = Positive("mujoco.contact_damping_ratio", s.contact_damping_ratio, 10);
      !e.empty())
    return e;
  if (!(s.impratio >= 1 && s.impratio <= 1000))
    return fmt::format("mujoco.impratio = {} is outside [1, 1000]", s.impratio);
  if (s.noslip_iterations < 0 || s.noslip_iterations > 1000)
    return fmt::format("mujoco.noslip_iterations = {} is outside [0, 1000]", s.noslip_iterations);
  return "";
}

// What MuJoCo's world cannot simulate yet, by name.
std::string ConfigError(const SimConfig& c) {
  if (!MujocoBuilt()) {
    return "representation = MUJOCO needs a build with MuJoCo: install libmujoco-dev (the "
           "bootstrap does) and build again";
  }
  const std::string& task = c.task.kind();
  if (task != "LOCOMOTION" && task != "DISTANCE" && task != "TARGET") {
    return fmt::format(
        "representation = MUJOCO cannot do task {} yet: it does LOCOMOTION, DISTANCE and TARGET "
        "(a flat ground and no scene objects; docs/cross-engine.md)",
        task);
  }
  if (c.motor.model != MotorModel::kDcServo) {
    return "representation = MUJOCO has the DC_SERVO motor only: VELOCITY_ROW is a row of "
           "Bullet's solver";
  }
  if (c.restitution != 0) {
    return fmt::format(
        "representation = MUJOCO needs restitution 0 (it is {}): MuJoCo's contacts have a "
        "damping ratio, not a coefficient of restitution",
        c.restitution);
  }
  const double h = c.PhysicsStepS();
  const auto& s = c.representation.Get<MujocoSpec>();
  if (s.contact_time_constant_s < 2 * h) {
    return fmt::format(
        "mujoco.contact_time_constant_s = {} is below twice the physics step ({} s), where "
        "MuJoCo would stiffen the contacts on its own",
        s.contact_time_constant_s, h);
  }
  return "";
}

RepresentationChoice FromProto(const google::protobuf::Message& message) {
  const auto& m = static_cast<const v1::MujocoSpec&>(message);
  MujocoSpec s;
  s.solver = static_cast<MujocoSpec::Solver>(m.solver());
  s.iterations = static_cast<int>(std::min<uint32_t>(m.iterations(), 1u << 30));
  s.tolerance = m.tolerance();
  s.cone = static_cast<MujocoSpec::Cone>(m.cone());
  s.contact_time_constant_s = m.contact_time_constant_s();
  s.contact_damping_ratio = m.contact_damping_ratio();
  s.impratio = m.impratio();
  s.noslip_iterations = static_cast<int>(std::min<uint32_t>(m.noslip_iterations(), 1u << 30));
  return RepresentationChoice::Of(s);
}

void ToProto(const RepresentationChoice& representation, google::protobuf::Message* message) {
  const auto& s = representation.Get<MujocoSpec>();
  auto* m = static_cast<v1::MujocoSpec*>(message);
  m->set_solver(static_cast<v1::MujocoSpec::Solver>(s.solver));
  m->set_iterations(static_cast<uint32_t>(s.iterations));
  m->set_tolerance(s.tolerance);
  m->set_cone(static_cast<v1::MujocoSpec::Cone>(s.cone));
  m->set_contact_time_constant_s(s.contact_time_constant_s);
  m->set_contact_damping_ratio(s.contact_damping_ratio);
  m->set_impratio(s.impratio);
  m->set_noslip_iterations(static_cast<uint32_t>(s.noslip_iterations));
}

const bool kRegistered = RegisterRepresentationKind({
    .name = MujocoSpec::kKind,
    .defaults =
        [] {
          return RepresentationChoice::Of(MujocoSpec{});
        },
    .error = Error,
    .from_proto = FromProto,
    .to_proto = ToProto,
    .config_error = ConfigError,
});

}  // namespace
}  // namespace molecube
