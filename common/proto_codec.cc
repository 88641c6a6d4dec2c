#include "common/proto_codec.h"

#include <fmt/format.h>

#include "common/body_codec.h"
#include "common/check.h"
#include "common/controller.h"
#include "common/kind_codec.h"
#include "common/range_check.h"
#include "common/representation.h"
#include "common/task_spec.h"

namespace molecube {

void GenomeToProto(const Genome& genome, v1::Genome* proto) {
  proto->Clear();
  const int modules = static_cast<int>(genome.modules.size());
  proto->mutable_body()->Reserve(modules);
  for (const Module& module : genome.modules)
    proto->add_body(EncodeWord(module));  // EncodeBody's words, without its vector
  const ControllerKind* kind = FindControllerKind(genome.controller);
  MOLECUBE_CHECK(kind != nullptr, "controller {} is not registered", genome.controller);
  if (kind->genes_to_proto != nullptr) {
    kind->genes_to_proto(genome, proto);
    return;
  }
  // The generic form: the kind's name and one packed list of steps per module.
  proto->set_controller(genome.controller);
  proto->mutable_genes()->Reserve(modules);
  for (const Module& module : genome.modules) {
    v1::Gene* gene = proto->add_genes();
    gene->mutable_values()->Reserve(module.gene.size());
    for (int v : module.gene)
      gene->add_values(v);
  }
}

v1::Genome GenomeToProto(const Genome& genome) {
  v1::Genome proto;
  GenomeToProto(genome, &proto);
  return proto;
}

namespace {

// The generic form of the genes (GenomeToProto): one list per module.
Validity GenesFromProto(const v1::Genome& proto, Genome* genome) {
  const size_t modules = genome->modules.size();
  if (proto.directives_size() != 0 || proto.genes_size() != static_cast<int>(modules)) {
    return {InvalidReason::kDirectiveCountMismatch,
            fmt::format("{} genes and {} directives for {} modules of a {} genome (one "
                        "gene per module, in body order, and no directives)",
                        proto.genes_size(), proto.directives_size(), modules, genome->controller)};
  }
  for (int i = 0; i < proto.genes_size(); ++i) {
    const auto& values = proto.genes(i).values();
    if (values.size() > kMaxGeneValues) {
      return {InvalidReason::kWrongTermCount,
              fmt::format("module {}: {} gene values (a gene holds at most {})", i, values.size(),
                          kMaxGeneValues)};
    }
    Gene& gene = genome->modules[i].gene;
    for (int v : values) {
      if (v < INT16_MIN || v > INT16_MAX) {
        return {
            InvalidReason::kDirectiveOutOfRange,
            fmt::format("module {}: gene value {} outside [{}, {}]", i, v, INT16_MIN, INT16_MAX)};
      }
      gene.push_back(v);
    }
  }
  return {};
}

// The kind a message names: its name, or in a store from before the names
// the closed enum's value, which is the kind's hash id; SINE when neither.
const ControllerKind* GenomeControllerKind(const v1::Genome& proto, std::string* named) {
  if (!proto.has_controller() && proto.has_legacy_controller()) {
    *named = fmt::format("{} (by its number)", proto.legacy_controller());
    return proto.legacy_controller() > UINT8_MAX
               ? nullptr
               : FindControllerKindById(static_cast<uint8_t>(proto.legacy_controller()));
  }
  *named = proto.controller();
  return FindControllerKind(proto.controller());
}

}  // namespace

Validity GenomeFromProto(const v1::Genome& proto, int gene_length, Genome* genome) {
  const std::span<const uint32_t> words(proto.body().data(), proto.body().size());
  if (Validity body = DecodeBody(words, gene_length, genome); !body.ok())
    return body;
  std::string named;
  const ControllerKind* kind = GenomeControllerKind(proto, &named);
  Validity genes;
  if (kind == nullptr) {
    genes = {InvalidReason::kControllerMismatch,
             fmt::format("controller {} is not one this build knows ({})", named,
                         fmt::join(ControllerKindNames(), ", "))};
  } else {
    genome->controller = kind->name;
    genes = kind->genes_from_proto != nullptr ? kind->genes_from_proto(proto, genome)
                                              : GenesFromProto(proto, genome);
  }
  if (!genes.ok())
    genome->modules.clear();
  return genes;
}

namespace {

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
  // The controller's name only when not SINE: a SINE config's bytes (and
  // the files and digests made of them) stay what they were.
  if (c.controller.kind() != DefaultController().kind())
    p.set_controller(c.controller.kind());
  SettingsToProto(FindControllerKind(c.controller.kind()), c.controller, &p);
  // The task only when not LOCOMOTION, for the same reason.
  if (c.task.kind() != DefaultTask().kind())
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
  // Only when not the default, so a config without connectors keeps its
  // bytes (and its hash).
  if (c.connectors != ConnectorSpec{}) {
    v1::ConnectorSpec* k = p.mutable_connectors();
    k->set_enabled(c.connectors.enabled);
    k->set_capture_distance_modules(c.connectors.capture_distance_modules);
    k->set_capture_angle_deg(c.connectors.capture_angle_deg);
    k->set_capture_offset_modules(c.connectors.capture_offset_modules);
    k->set_break_force_n(c.connectors.break_force_n);
    k->set_break_torque_nm(c.connectors.break_torque_nm);
  }
  for (const Genome& partner : c.partners)
    GenomeToProto(partner, p.add_partners());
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

std::string PartnerDecodeError(const v1::SimConfig& p) {
  for (int i = 0; i < p.partners_size(); ++i) {
    Genome genome;
    if (const Validity v =
            GenomeFromProto(p.partners(i), static_cast<int>(p.max_modules()), &genome);
        !v.ok()) {
      return fmt::format("partners[{}]: {}", i, v.Message());
    }
  }
  return "";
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
  c.controller = SettingsFromProto<ControllerKind, ControllerChoice>(
      FindControllerKind(p.controller()), p.controller(), p);
  c.task = TaskSpecFromProto(p.task());
  c.control.rate_hz = p.control().rate_hz();
  c.motor.model = static_cast<MotorModel>(p.motor().model());
  c.solver.substeps = ToInt(p.solver().substeps());
  c.motor.no_load_speed_rad_s = p.motor().no_load_speed_rad_s();
  c.motor.position_gain_per_s = p.motor().position_gain_per_s();
  c.motor.max_lag_rad = p.motor().max_lag_rad();
  const v1::ConnectorSpec& k = p.connectors();
  c.connectors.enabled = k.enabled();
  c.connectors.capture_distance_modules = k.capture_distance_modules();
  c.connectors.capture_angle_deg = k.capture_angle_deg();
  c.connectors.capture_offset_modules = k.capture_offset_modules();
  c.connectors.break_force_n = k.break_force_n();
  c.connectors.break_torque_nm = k.break_torque_nm();
  // A partner that does not decode stays in its place with no modules, so
  // SimConfigError names it (PartnerDecodeError says why, where a message
  // is at hand).
  for (const v1::Genome& partner : p.partners()) {
    Genome& genome = c.partners.emplace_back();
    if (!GenomeFromProto(partner, c.max_modules, &genome).ok())
      genome.modules.clear();
  }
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
  for (const WeldRecord& w : r.welds) {
    v1::WeldEvent* event = p.add_welds();
    event->set_trial(static_cast<uint32_t>(w.trial));
    event->set_time_s(w.time_s);
    event->set_cause(static_cast<v1::WeldCause>(static_cast<int>(w.cause)));
    for (auto [face, out] : {std::pair{&w.latching, event->mutable_latching()},
                             std::pair{&w.other, event->mutable_other()}}) {
      out->set_module(face->module);
      out->set_block(face->block);
      out->set_face(static_cast<uint32_t>(face->face));
    }
    if (w.force_n != 0 || w.torque_nm != 0) {
      event->set_force_n(w.force_n);
      event->set_torque_nm(w.torque_nm);
    }
  }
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
  for (const v1::WeldEvent& e : p.welds()) {
    WeldRecord& w = r.welds.emplace_back();
    w.trial = static_cast<int>(e.trial());
    w.time_s = e.time_s();
    switch (e.cause()) {
      case v1::RELEASE:
        w.cause = WeldRecord::Cause::kRelease;
        break;
      case v1::BREAK:
        w.cause = WeldRecord::Cause::kBreak;
        break;
      default:
        w.cause = WeldRecord::Cause::kCapture;
        break;
    }
    for (auto [in, face] :
         {std::pair{&e.latching(), &w.latching}, std::pair{&e.other(), &w.other}}) {
      face->module = in->module();
      face->block = in->block();
      face->face = static_cast<int>(in->face());
    }
    w.force_n = e.force_n();
    w.torque_nm = e.torque_nm();
  }
  return r;
}

}  // namespace molecube
