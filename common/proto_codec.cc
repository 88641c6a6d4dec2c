#include "common/proto_codec.h"

#include <cctype>

#include <fmt/format.h>

#include "common/body_codec.h"
#include "common/check.h"
#include "common/controller.h"
#include "common/directive.h"
#include "common/range_check.h"
#include "common/representation.h"
#include "common/task_spec.h"
#include "common/tasks/locomotion_spec.h"

namespace molecube {

void GenomeToProto(const Genome& genome, v1::Genome* proto) {
  proto->Clear();
  const int modules = static_cast<int>(genome.modules.size());
  proto->mutable_body()->Reserve(modules);
  for (const Module& module : genome.modules)
    proto->add_body(EncodeWord(module));  // EncodeBody's words, without its vector
  if (genome.controller != ControllerType::kSine) {
    // The generic form: one packed list of steps per module.
    const int type = static_cast<int>(genome.controller);
    MOLECUBE_CHECK(v1::ControllerType_IsValid(type), "controller {} has no schema value", type);
    proto->set_controller(static_cast<v1::ControllerType>(type));
    proto->mutable_genes()->Reserve(modules);
    for (const Module& module : genome.modules) {
      v1::Gene* gene = proto->add_genes();
      gene->mutable_values()->Reserve(module.gene.size());
      for (int v : module.gene)
        gene->add_values(v);
    }
    return;
  }
  // SINE keeps its directives: the schema's first form, which every run
  // store and genome file before the other controllers holds.
  proto->mutable_directives()->Reserve(modules);
  for (const Module& module : genome.modules) {
    v1::Directive* directive = proto->add_directives();
    const int terms = SineTermCount(module.gene);
    directive->mutable_terms()->Reserve(terms);
    for (int i = 0; i < terms; ++i) {
      const SineTerm term = SineTermAt(module.gene, i);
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
  const size_t modules = genome->modules.size();
  genome->controller = ControllerType::kSine;
  auto refuse = [&](InvalidReason reason, std::string detail) {
    genome->modules.clear();
    return Validity{reason, std::move(detail)};
  };
  const auto outside_16_bits = [](int64_t v) {
    return v < INT16_MIN || v > INT16_MAX;
  };
  if (proto.has_controller() && proto.controller() != v1::SINE) {
    genome->controller = static_cast<ControllerType>(proto.controller());
    if (FindController(genome->controller) == nullptr) {
      return refuse(InvalidReason::kControllerMismatch,
                    fmt::format("controller {} is not one this build knows",
                                static_cast<int>(proto.controller())));
    }
    if (proto.directives_size() != 0 || proto.genes_size() != static_cast<int>(modules)) {
      return refuse(InvalidReason::kDirectiveCountMismatch,
                    fmt::format("{} genes and {} directives for {} modules of a {} genome (one "
                                "gene per module, in body order, and no directives)",
                                proto.genes_size(), proto.directives_size(), modules,
                                ControllerName(genome->controller)));
    }
    for (int i = 0; i < proto.genes_size(); ++i) {
      const auto& values = proto.genes(i).values();
      if (values.size() > kMaxGeneValues) {
        return refuse(InvalidReason::kWrongTermCount,
                      fmt::format("module {}: {} gene values (a gene holds at most {})", i,
                                  values.size(), kMaxGeneValues));
      }
      Gene& gene = genome->modules[i].gene;
      for (int v : values) {
        if (outside_16_bits(v)) {
          return refuse(
              InvalidReason::kDirectiveOutOfRange,
              fmt::format("module {}: gene value {} outside [{}, {}]", i, v, INT16_MIN, INT16_MAX));
        }
        gene.push_back(v);
      }
    }
    return {};
  }
  if (proto.genes_size() != 0 || proto.directives_size() != static_cast<int>(modules)) {
    return refuse(InvalidReason::kDirectiveCountMismatch,
                  fmt::format("{} directives and {} genes for {} modules of a SINE genome (one "
                              "directive per module, in body order, and no genes)",
                              proto.directives_size(), proto.genes_size(), modules));
  }
  for (int i = 0; i < proto.directives_size(); ++i) {
    if (proto.directives(i).terms_size() > kMaxSineTerms) {
      return refuse(InvalidReason::kWrongTermCount,
                    fmt::format("module {}: {} terms (a directive has at most {})", i,
                                proto.directives(i).terms_size(), kMaxSineTerms));
    }
    Gene& gene = genome->modules[i].gene;
    for (const v1::SineTerm& t : proto.directives(i).terms()) {
      // phase_steps is unsigned on the wire; anything past int32 is out of
      // every range and must not wrap to a valid value.
      const int64_t phase = t.phase_steps();
      if (outside_16_bits(t.amplitude_steps()) || outside_16_bits(t.frequency_steps()) ||
          outside_16_bits(phase)) {
        return refuse(InvalidReason::kDirectiveOutOfRange,
                      fmt::format("module {}: a sine term ({}, {}, {}) outside the gene's 16 bits",
                                  i, t.amplitude_steps(), t.frequency_steps(), phase));
      }
      AppendSineTerm({t.amplitude_steps(), t.frequency_steps(), static_cast<int32_t>(phase)},
                     &gene);
    }
  }
  return {};
}

namespace {

// The field of `message` that holds the settings of the kind of this name
// (its name in lower case: TaskSpec.push for PUSH), or nullptr.
const google::protobuf::FieldDescriptor* SettingsField(const google::protobuf::Descriptor* message,
                                                       const std::string& name) {
  std::string field = name;
  for (char& ch : field)
    ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return message->FindFieldByName(field);
}

// Writes a kind's settings into their field of `message`, when it has any.
template <class Kind, class Choice>
void SettingsToProto(const Kind* kind, const Choice& choice, google::protobuf::Message* message) {
  if (kind == nullptr || kind->to_proto == nullptr)
    return;  // unregistered (SimConfigError refuses it) or without settings
  const google::protobuf::FieldDescriptor* field =
      SettingsField(message->GetDescriptor(), kind->name);
  MOLECUBE_CHECK(field != nullptr, "{} has no field for the settings of {}",
                 message->GetDescriptor()->full_name(), kind->name);
  kind->to_proto(choice, message->GetReflection()->MutableMessage(message, field));
}

// The choice a message names: the kind's settings from their field (the
// schema's defaults where a field is not set), or for an unregistered name
// a choice of that name for SimConfigError to refuse by name. Other kinds'
// settings are not read: files before these codecs wrote every task's.
template <class Kind, class Choice>
Choice SettingsFromProto(const Kind* kind, const std::string& name,
                         const google::protobuf::Message& message) {
  if (kind == nullptr)
    return Choice::Unregistered(name);
  if (kind->from_proto == nullptr)
    return kind->defaults();
  const google::protobuf::FieldDescriptor* field =
      SettingsField(message.GetDescriptor(), kind->name);
  MOLECUBE_CHECK(field != nullptr, "{} has no field for the settings of {}",
                 message.GetDescriptor()->full_name(), kind->name);
  return kind->from_proto(message.GetReflection()->GetMessage(message, field));
}

v1::TaskSpec TaskSpecToProto(const TaskChoice& task) {
  v1::TaskSpec p;
  p.set_type(task.kind());
  SettingsToProto(FindTaskKind(task.kind()), task, &p);
  return p;
}

}  // namespace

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
  p.set_representation(c.representation.kind());
  SettingsToProto(FindRepresentationKind(c.representation.kind()), c.representation, &p);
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
  // The controller's fields only when not SINE: a SINE config's bytes (and
  // the files and digests made of them) stay what they were.
  if (c.controller != ControllerType::kSine) {
    const int type = static_cast<int>(c.controller);
    MOLECUBE_CHECK(v1::ControllerType_IsValid(type), "controller {} has no schema value", type);
    p.set_controller(static_cast<v1::ControllerType>(type));
    v1::NeuralSpec* n = p.mutable_neural();
    n->set_weight_step(c.neural.weight_step);
    n->set_max_weight_steps(static_cast<uint32_t>(c.neural.max_weight_steps));
    n->set_max_velocity_rad_s(c.neural.max_velocity_rad_s);
    n->set_clock_period_s(c.neural.clock_period_s);
    v1::CpgSpec* g = p.mutable_cpg();
    g->set_amplitude_step(c.cpg.amplitude_step);
    g->set_max_amplitude_steps(static_cast<uint32_t>(c.cpg.max_amplitude_steps));
    g->set_frequency_step(c.cpg.frequency_step);
    g->set_max_frequency_steps(static_cast<uint32_t>(c.cpg.max_frequency_steps));
    g->set_coupling_step(c.cpg.coupling_step);
    g->set_max_coupling_steps(static_cast<uint32_t>(c.cpg.max_coupling_steps));
    g->set_lag_divisions(static_cast<uint32_t>(c.cpg.lag_divisions));
    g->set_feedback_step(c.cpg.feedback_step);
    g->set_max_feedback_steps(static_cast<uint32_t>(c.cpg.max_feedback_steps));
  }
  // The task only when not LOCOMOTION, for the same reason.
  if (c.task.kind() != LocomotionSpec::kKind)
    *p.mutable_task() = TaskSpecToProto(c.task);
  if (c.control != ControlSpec{})
    p.mutable_control()->set_rate_hz(c.control.rate_hz);
  if (c.solver != SolverSpec{})
    p.mutable_solver()->set_substeps(static_cast<uint32_t>(c.solver.substeps));
  if (c.motor != MotorSpec{}) {
    p.mutable_motor()->set_model(static_cast<v1::MotorModel>(c.motor.model));
    p.mutable_motor()->set_no_load_speed_rad_s(c.motor.no_load_speed_rad_s);
    // The position loop's fields only when set: a config from before them
    // keeps its bytes (and its hash).
    if (c.motor.position_gain_per_s != MotorSpec{}.position_gain_per_s)
      p.mutable_motor()->set_position_gain_per_s(c.motor.position_gain_per_s);
    if (c.motor.max_lag_rad != MotorSpec{}.max_lag_rad)
      p.mutable_motor()->set_max_lag_rad(c.motor.max_lag_rad);
  }
  return p;
}

namespace {

TaskChoice TaskSpecFromProto(const v1::TaskSpec& p) {
  return SettingsFromProto<TaskKind, TaskChoice>(FindTaskKind(p.type()), p.type(), p);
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
  c.representation = SettingsFromProto<RepresentationKind, RepresentationChoice>(
      FindRepresentationKind(p.representation()), p.representation(), p);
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
  c.controller = static_cast<ControllerType>(p.controller());
  const v1::NeuralSpec& n = p.neural();
  c.neural.weight_step = n.weight_step();
  c.neural.max_weight_steps = ToInt(n.max_weight_steps());
  c.neural.max_velocity_rad_s = n.max_velocity_rad_s();
  c.neural.clock_period_s = n.clock_period_s();
  const v1::CpgSpec& g = p.cpg();
  c.cpg.amplitude_step = g.amplitude_step();
  c.cpg.max_amplitude_steps = ToInt(g.max_amplitude_steps());
  c.cpg.frequency_step = g.frequency_step();
  c.cpg.max_frequency_steps = ToInt(g.max_frequency_steps());
  c.cpg.coupling_step = g.coupling_step();
  c.cpg.max_coupling_steps = ToInt(g.max_coupling_steps());
  c.cpg.lag_divisions = ToInt(g.lag_divisions());
  c.cpg.feedback_step = g.feedback_step();
  c.cpg.max_feedback_steps = ToInt(g.max_feedback_steps());
  c.task = TaskSpecFromProto(p.task());
  c.control.rate_hz = p.control().rate_hz();
  c.motor.model = static_cast<MotorModel>(p.motor().model());
  c.solver.substeps = ToInt(p.solver().substeps());
  c.motor.no_load_speed_rad_s = p.motor().no_load_speed_rad_s();
  c.motor.position_gain_per_s = p.motor().position_gain_per_s();
  c.motor.max_lag_rad = p.motor().max_lag_rad();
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
  for (const Metric& m : r.metrics) {
    v1::Metric* metric = p.add_metrics();
    metric->set_name(m.name);
    metric->set_value(m.value);
  }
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
  for (const v1::Metric& m : p.metrics())
    r.metrics.push_back({m.name(), m.value()});
  r.worker = p.worker();
  return r;
}

}  // namespace molecube
