#include "master/evolution/experiment_config.h"

#include <cmath>

#include <fmt/format.h>

#include "common/check.h"
#include "common/controllers/external_genes.h"
#include "common/kind_codec.h"
#include "common/proto_codec.h"
#include "common/text_format.h"
#include "master/evolution/experiment_config_codec.h"
#include "master/evolution/search.h"

namespace molecube {

namespace {

// The rates message has one double field per operator, named as the
// operator: reflection keeps the schema and OperatorKind one list.
const google::protobuf::FieldDescriptor* RateField(OperatorKind op) {
  const auto* field =
      v1::OperatorRates::descriptor()->FindFieldByName(std::string(OperatorName(op)));
  MOLECUBE_CHECK(field != nullptr, "OperatorRates has no field for operator {}", OperatorName(op));
  return field;
}

std::string OutOfRange(const std::string& name, double value, double low, double high) {
  if (std::isfinite(value) && value >= low && value <= high)
    return "";
  return fmt::format("{} = {} is outside [{}, {}]", name, value, low, high);
}

}  // namespace

std::array<double, kOperatorCount> ExperimentConfig::PaperRates() {
  std::array<double, kOperatorCount> rates{};
  const v1::OperatorRates defaults;
  for (int i = 0; i < kOperatorCount; ++i) {
    rates[static_cast<size_t>(i)] =
        defaults.GetReflection()->GetDouble(defaults, RateField(OperatorAt(i)));
  }
  return rates;
}

int ExperimentConfig::KeptCount() const {
  return static_cast<int>(std::lround(population_size * kept_fraction));
}

v1::ExperimentConfig ExperimentConfigToProto(const ExperimentConfig& c) {
  v1::ExperimentConfig p;
  p.set_name(c.name);
  p.set_seed(c.seed);
  p.set_population_size(static_cast<uint32_t>(c.population_size));
  p.set_kept_fraction(c.kept_fraction);
  v1::OperatorRates* rates = p.mutable_rates();
  for (int i = 0; i < kOperatorCount; ++i) {
    rates->GetReflection()->SetDouble(rates, RateField(OperatorAt(i)),
                                      c.rates[static_cast<size_t>(i)]);
  }
  p.set_min_modules(static_cast<uint32_t>(c.min_modules));
  p.set_max_modules(static_cast<uint32_t>(c.max_modules));
  p.set_passive_fraction(c.passive_fraction);
  p.set_parent_selection(static_cast<v1::ParentSelection>(c.parent_selection));
  p.set_tournament_size(static_cast<uint32_t>(c.tournament_size));
  p.set_operator_attempts(static_cast<uint32_t>(c.operator_attempts));
  v1::StopCriteria* stop = p.mutable_stop();
  stop->set_generations(static_cast<uint32_t>(c.stop.generations));
  if (c.stop.target_fitness)
    stop->set_target_fitness(*c.stop.target_fitness);
  stop->set_time_limit_s(c.stop.time_limit_s);
  *p.mutable_sim() = SimConfigToProto(c.sim);
  p.set_algorithm(c.algorithm.kind());
  SettingsToProto(FindAlgorithmKind(c.algorithm.kind()), c.algorithm, &p);
  return p;
}

ExperimentConfig ExperimentConfigFromProto(const v1::ExperimentConfig& p) {
  ExperimentConfig c;
  c.name = p.name();
  c.seed = p.seed();
  // uint32 fields can exceed int: clamp so the range check reports them.
  auto to_int = [](uint32_t v) {
    return static_cast<int>(std::min<uint32_t>(v, INT32_MAX));
  };
  c.population_size = to_int(p.population_size());
  c.kept_fraction = p.kept_fraction();
  for (int i = 0; i < kOperatorCount; ++i) {
    c.rates[static_cast<size_t>(i)] =
        p.rates().GetReflection()->GetDouble(p.rates(), RateField(OperatorAt(i)));
  }
  c.min_modules = to_int(p.min_modules());
  c.max_modules = to_int(p.max_modules());
  c.passive_fraction = p.passive_fraction();
  c.parent_selection = static_cast<ParentSelection>(p.parent_selection());
  c.tournament_size = to_int(p.tournament_size());
  c.operator_attempts = to_int(p.operator_attempts());
  c.stop.generations = to_int(p.stop().generations());
  if (p.stop().has_target_fitness())
    c.stop.target_fitness = p.stop().target_fitness();
  c.stop.time_limit_s = p.stop().time_limit_s();
  c.sim = SimConfigFromProto(p.sim());
  c.algorithm = SettingsFromProto<AlgorithmKind, AlgorithmChoice>(FindAlgorithmKind(p.algorithm()),
                                                                  p.algorithm(), p);
  return c;
}

namespace {}  // namespace

std::string ExperimentConfigError(const ExperimentConfig& c) {
  if (std::string e = SimConfigError(c.sim); !e.empty())
    return "sim." + e;
  if (c.sim.controller.kind() == ExternalSpec::kKind) {
    return "sim.controller = \"EXTERNAL\" is driven from outside (the Python package's "
           "CreatureEnv, docs/python.md): it has no genes to evolve; choose SINE, NEURAL, CPG "
           "or SPIN";
  }
  for (std::string e : {
           OutOfRange("population_size", c.population_size, 2, 100000),
           OutOfRange("passive_fraction", c.passive_fraction, 0.0, 1.0),
           OutOfRange("operator_attempts", c.operator_attempts, 1, 1000),
           OutOfRange("stop.generations", c.stop.generations, 1, 1000000),
           OutOfRange("stop.time_limit_s", c.stop.time_limit_s, 0.0, 1e9),
       }) {
    if (!e.empty())
      return e;
  }
  if (!(c.kept_fraction > 0.0 && c.kept_fraction < 1.0)) {
    return fmt::format(
        "kept_fraction = {} is outside (0, 1): some creatures must be kept and "
        "some must be new",
        c.kept_fraction);
  }
  const int kept = c.KeptCount();
  if (kept < 1 || kept >= c.population_size) {
    return fmt::format(
        "kept_fraction = {} of population_size = {} keeps {} creatures; it must "
        "keep at least 1 and fewer than all",
        c.kept_fraction, c.population_size, kept);
  }
  double sum = c.kept_fraction;
  for (int i = 0; i < kOperatorCount; ++i) {
    const double r = c.rates[static_cast<size_t>(i)];
    if (std::string e = OutOfRange(fmt::format("rates.{}", OperatorName(OperatorAt(i))), r, 0, 1);
        !e.empty()) {
      return e;
    }
    sum += r;
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    return fmt::format(
        "kept_fraction ({:.6g}) plus the operator rates ({:.6g}) add up to {:.6g}, not 1",
        c.kept_fraction, sum - c.kept_fraction, sum);
  }
  if (c.min_modules < 1)
    return fmt::format("min_modules = {} is below 1", c.min_modules);
  if (c.min_modules > c.max_modules) {
    return fmt::format("min_modules = {} is greater than max_modules = {}", c.min_modules,
                       c.max_modules);
  }
  if (c.max_modules > c.sim.max_modules) {
    return fmt::format("max_modules = {} is greater than sim.max_modules = {} (the gene length)",
                       c.max_modules, c.sim.max_modules);
  }
  if (c.sim.max_connections < 2 && c.max_modules > 2) {
    return fmt::format(
        "max_modules = {} needs sim.max_connections >= 2 (it is {}): with one "
        "connection per module a body has at most 2 modules",
        c.max_modules, c.sim.max_connections);
  }
  if (c.tournament_size < 1 || c.tournament_size > kept) {
    return fmt::format("tournament_size = {} is outside [1, {}] (the kept count)",
                       c.tournament_size, kept);
  }
  if (std::string e = AlgorithmError(c); !e.empty())
    return e;
  if (c.stop.target_fitness && !std::isfinite(*c.stop.target_fitness)) {
    return fmt::format("stop.target_fitness = {} is not a finite number", *c.stop.target_fitness);
  }
  return "";
}

ExperimentConfig ParseExperimentConfig(const std::string& text, const std::string& source) {
  v1::ExperimentConfig proto;
  ParseTextFormat(text, source, &proto);
  // Another kind's settings would be ignored: refused, naming both.
  for (const std::string& name : AlgorithmKindNames()) {
    const AlgorithmKind* other = FindAlgorithmKind(name);
    const google::protobuf::FieldDescriptor* field = SettingsField(proto.GetDescriptor(), *other);
    if (name != proto.algorithm() && field != nullptr &&
        proto.GetReflection()->HasField(proto, field)) {
      throw InputError(fmt::format("{}: {} is set but algorithm is {}: set algorithm: \"{}\"",
                                   source, field->name(), proto.algorithm(), name));
    }
  }
  if (std::string error = RetiredSimConfigFieldError(proto.sim()); !error.empty()) {
    throw InputError(fmt::format("{}: sim.{}", source, error));
  }
  if (std::string error = PartnerDecodeError(proto.sim()); !error.empty()) {
    throw InputError(fmt::format("{}: sim.{}", source, error));
  }
  ExperimentConfig config;
  try {
    config = ExperimentConfigFromProto(proto);  // a kind's codec may refuse its settings
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", source, e.what()));
  }
  if (std::string error = ExperimentConfigError(config); !error.empty()) {
    throw InputError(fmt::format("{}: {}", source, error));
  }
  return config;
}

ExperimentConfig LoadExperimentConfigFile(const std::string& path) {
  return ParseExperimentConfig(ReadFile(path), path);
}

}  // namespace molecube
