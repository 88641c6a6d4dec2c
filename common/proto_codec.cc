#include "common/proto_codec.h"

#include <fmt/format.h>

#include "common/body_codec.h"

namespace molecube {

void GenomeToProto(const Genome& genome, v1::Genome* proto) {
  proto->Clear();
  const int modules = static_cast<int>(genome.modules.size());
  proto->mutable_body()->Reserve(modules);
  for (const Module& module : genome.modules)
    proto->add_body(EncodeWord(module));  // EncodeBody's words, without its vector
  proto->mutable_directives()->Reserve(modules);
  for (const Module& module : genome.modules) {
    v1::Directive* directive = proto->add_directives();
    directive->mutable_terms()->Reserve(static_cast<int>(module.directive.terms.size()));
    for (const SineTerm& term : module.directive.terms) {
      v1::SineTerm* t = directive->add_terms();
      t->set_amplitude_steps(term.amplitude_steps);
      t->set_frequency_steps(term.frequency_steps);
      t->set_phase_steps(static_cast<uint32_t>(term.phase_steps));
    }
  }
}

v1::Genome GenomeToProto(const Genome& genome) {
  v1::Genome proto;
  GenomeToProto(genome, &proto);
  return proto;
}

Validity GenomeFromProto(const v1::Genome& proto, int gene_length, Genome* genome) {
  const std::span<const uint32_t> words(proto.body().data(), proto.body().size());
  if (Validity body = DecodeBody(words, gene_length, genome); !body.ok())
    return body;
  if (proto.directives_size() != static_cast<int>(genome->modules.size())) {
    const size_t modules = genome->modules.size();
    genome->modules.clear();
    return Validity{InvalidReason::kDirectiveCountMismatch,
                    fmt::format("{} directives for {} modules (one per module, in body order)",
                                proto.directives_size(), modules)};
  }
  for (int i = 0; i < proto.directives_size(); ++i) {
    if (proto.directives(i).terms_size() > kMaxSineTerms) {
      genome->modules.clear();
      return Validity{InvalidReason::kWrongTermCount,
                      fmt::format("module {}: {} terms (a directive has at most {})", i,
                                  proto.directives(i).terms_size(), kMaxSineTerms)};
    }
    SineTerms& terms = genome->modules[i].directive.terms;
    for (const v1::SineTerm& t : proto.directives(i).terms()) {
      // phase_steps is unsigned on the wire; anything past int32 is out of
      // every range and must not wrap to a valid value.
      const int32_t phase =
          t.phase_steps() > 0x7FFFFFFFu ? -1 : static_cast<int32_t>(t.phase_steps());
      terms.push_back({t.amplitude_steps(), t.frequency_steps(), phase});
    }
  }
  return {};
}

v1::SimConfig SimConfigToProto(const SimConfig& c) {
  v1::SimConfig p;
  p.set_module_size_m(c.module_size_m);
  p.set_molecube_mass_kg(c.molecube_mass_kg);
  p.set_passive_mass_kg(c.passive_mass_kg);
  p.set_motor_max_torque_nm(c.motor_max_torque_nm);
  p.set_friction(c.friction);
  p.set_restitution(c.restitution);
  p.set_gravity_m_s2(c.gravity_m_s2);
  p.set_ground_tilt_deg(c.ground_tilt_deg);
  p.set_ground_tilt_azimuth_deg(c.ground_tilt_azimuth_deg);
  p.set_time_step_s(c.time_step_s);
  p.set_rest_s(c.rest_s);
  p.set_motion_s(c.motion_s);
  p.set_solver_iterations(static_cast<uint32_t>(c.solver_iterations));
  p.set_lateral_weight(c.lateral_weight);
  p.set_self_collision(c.self_collision);
  p.set_representation(c.representation == Representation::kMultiBody ? v1::MULTIBODY
                                                                      : v1::RIGID_GROUPS);
  p.set_max_modules(static_cast<uint32_t>(c.max_modules));
  p.set_max_connections(static_cast<uint32_t>(c.max_connections));
  p.set_max_speed_m_s(c.max_speed_m_s);
  p.set_max_height_modules(c.max_height_modules);
  p.set_sink_limit_modules(c.sink_limit_modules);
  v1::DirectiveSpec* d = p.mutable_directives();
  d->set_terms_per_directive(static_cast<uint32_t>(c.directives.terms_per_directive));
  d->set_amplitude_step(c.directives.amplitude_step);
  d->set_max_amplitude_steps(static_cast<uint32_t>(c.directives.max_amplitude_steps));
  d->set_frequency_step(c.directives.frequency_step);
  d->set_max_frequency_steps(static_cast<uint32_t>(c.directives.max_frequency_steps));
  d->set_phase_divisions(static_cast<uint32_t>(c.directives.phase_divisions));
  d->set_tau_s(c.directives.tau_s);
  v1::TrialSpec* t = p.mutable_trials();
  t->set_count(static_cast<uint32_t>(c.trials.count));
  t->set_seed(c.trials.seed);
  t->set_friction_range(c.trials.friction_range);
  t->set_torque_range(c.trials.torque_range);
  t->set_mass_range(c.trials.mass_range);
  t->set_tilt_deg(c.trials.tilt_deg);
  t->set_rest_angle_deg(c.trials.rest_angle_deg);
  t->set_aggregate(static_cast<v1::TrialAggregate>(c.trials.aggregate));
  t->set_quantile(c.trials.quantile);
  return p;
}

namespace {
// Unsigned schema fields land in int members; a huge value saturates so the
// range check reports it instead of wrapping to something plausible.
int ToInt(uint32_t value) {
  return value > 0x7FFFFFFFu ? 0x7FFFFFFF : static_cast<int>(value);
}
}  // namespace

std::string RetiredSimConfigFieldError(const v1::SimConfig& p) {
  if (!p.directives().has_tau_steps())
    return "";
  return "directives.tau_steps is retired: tau is now directives.tau_s, in seconds "
         "(tau_s = tau_steps * time_step_s; the paper's 60 steps at 60 Hz are tau_s: 1)";
}

SimConfig SimConfigFromProto(const v1::SimConfig& p) {
  SimConfig c;
  c.module_size_m = p.module_size_m();
  c.molecube_mass_kg = p.molecube_mass_kg();
  c.passive_mass_kg = p.passive_mass_kg();
  c.motor_max_torque_nm = p.motor_max_torque_nm();
  c.friction = p.friction();
  c.restitution = p.restitution();
  c.gravity_m_s2 = p.gravity_m_s2();
  c.ground_tilt_deg = p.ground_tilt_deg();
  c.ground_tilt_azimuth_deg = p.ground_tilt_azimuth_deg();
  c.time_step_s = p.time_step_s();
  c.rest_s = p.rest_s();
  c.motion_s = p.motion_s();
  c.solver_iterations = ToInt(p.solver_iterations());
  c.lateral_weight = p.lateral_weight();
  c.self_collision = p.self_collision();
  c.representation = p.representation() == v1::MULTIBODY ? Representation::kMultiBody
                                                         : Representation::kRigidGroups;
  c.max_modules = ToInt(p.max_modules());
  c.max_connections = ToInt(p.max_connections());
  c.max_speed_m_s = p.max_speed_m_s();
  c.max_height_modules = p.max_height_modules();
  c.sink_limit_modules = p.sink_limit_modules();
  const v1::DirectiveSpec& d = p.directives();
  c.directives.terms_per_directive = ToInt(d.terms_per_directive());
  c.directives.amplitude_step = d.amplitude_step();
  c.directives.max_amplitude_steps = ToInt(d.max_amplitude_steps());
  c.directives.frequency_step = d.frequency_step();
  c.directives.max_frequency_steps = ToInt(d.max_frequency_steps());
  c.directives.phase_divisions = ToInt(d.phase_divisions());
  c.directives.tau_s = d.tau_s();
  const v1::TrialSpec& t = p.trials();
  c.trials.count = ToInt(t.count());
  c.trials.seed = t.seed();
  c.trials.friction_range = t.friction_range();
  c.trials.torque_range = t.torque_range();
  c.trials.mass_range = t.mass_range();
  c.trials.tilt_deg = t.tilt_deg();
  c.trials.rest_angle_deg = t.rest_angle_deg();
  c.trials.aggregate = static_cast<TrialAggregate>(t.aggregate());
  c.trials.quantile = t.quantile();
  return c;
}

v1::EvaluationResult ResultToProto(const EvaluationResult& r) {
  v1::EvaluationResult p;
  p.set_fitness(r.fitness);
  p.set_status(static_cast<v1::EvaluationStatus>(static_cast<int>(r.status)));
  if (!r.reason.empty())  // an empty string on the wire costs the master an allocation
    p.set_reason(r.reason);
  p.set_steps(r.steps);
  p.set_wall_ms(r.wall_ms);
  p.set_dx_modules(r.dx_modules);
  p.set_dy_modules(r.dy_modules);
  if (!r.worker.empty())
    p.set_worker(r.worker);
  return p;
}

EvaluationResult ResultFromProto(const v1::EvaluationResult& p) {
  EvaluationResult r;
  r.fitness = p.fitness();
  switch (p.status()) {
    case v1::OK:
      r.status = EvalStatus::kOk;
      break;
    case v1::UNSTABLE:
      r.status = EvalStatus::kUnstable;
      break;
    default:
      r.status = EvalStatus::kInvalid;
      break;
  }
  r.reason = p.reason();
  r.steps = p.steps();
  r.wall_ms = p.wall_ms();
  r.dx_modules = p.dx_modules();
  r.dy_modules = p.dy_modules();
  r.worker = p.worker();
  return r;
}

}  // namespace molecube
