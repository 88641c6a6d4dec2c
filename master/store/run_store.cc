#include "master/store/run_store.h"

#include <ctime>
#include <filesystem>

#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/message_differencer.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/body_codec.h"
#include "common/build_info.h"
#include "common/hash.h"
#include "common/physics_version.h"
#include "common/proto_codec.h"
#include "common/text_format.h"
#include "common/trials.h"
#include "master/evolution/experiment_config_codec.h"
#include "master/store/migrations.h"
#include "master/store/run_tables.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::optional<EvalStatus> StatusFromName(const std::string& name) {
  for (EvalStatus s : {EvalStatus::kOk, EvalStatus::kUnstable, EvalStatus::kInvalid}) {
    if (name == StatusName(s))
      return s;
  }
  return std::nullopt;
}

// The row's result with its status checked; nullopt for a status that is not ours.
std::optional<EvaluationResult> CheckedResult(const ResultColumns& row) {
  const std::optional<EvalStatus> status = StatusFromName(row.status);
  if (!status)
    return std::nullopt;
  EvaluationResult r = row.result;
  r.status = *status;
  return r;
}

// The mean spread of the trials' fitnesses over the kept set.
double KeptSpread(const Population& ranked, int kept) {
  const size_t n = std::min(ranked.individuals.size(), static_cast<size_t>(std::max(kept, 0)));
  if (n == 0)
    return 0.0;
  double sum = 0;
  for (size_t i = 0; i < n; ++i)
    sum += TrialSpread(*ranked.individuals[i].result);
  return sum / static_cast<double>(n);
}

// The bytes of a genome's message; `scratch` is reused across rows so a
// checkpoint does not allocate each genome's sub-messages anew.
std::string GenomeBytes(const Genome& genome, v1::Genome* scratch) {
  GenomeToProto(genome, scratch);
  return scratch->SerializeAsString();
}

IndividualRow ToRow(const Individual& i, int generation, int rank, v1::Genome* scratch) {
  IndividualRow row;
  row.generation = generation;
  row.rank = rank;
  row.id = static_cast<int64_t>(i.id);
  row.born = i.born;
  row.genome = GenomeBytes(i.genome, scratch);
  row.body_hex = BodyToHex(EncodeBody(i.genome));
  row.hash = HashToHex(i.hash);
  row.modules = static_cast<int>(i.genome.modules.size());
  row.result = *i.result;
  if (i.origin.parent_a)
    row.parent_a = static_cast<int64_t>(*i.origin.parent_a);
  if (i.origin.parent_b)
    row.parent_b = static_cast<int64_t>(*i.origin.parent_b);
  if (i.origin.op)
    row.op = std::string(OperatorName(*i.origin.op));
  row.fallback = i.origin.fallback;
  row.fitness_spread = TrialSpread(*i.result);
  return row;
}

// The individual of a row, its genome decoded and checked against its hash.
Individual FromRow(const IndividualRow& row, const ExperimentConfig& config,
                   const std::string& where) {
  Individual individual;
  individual.id = static_cast<IndividualId>(row.id);
  individual.born = row.born;
  v1::Genome proto;
  if (!proto.ParseFromString(row.genome)) {
    throw StoreError(
        fmt::format("{}: individual {}: the genome does not decode", where, individual.id));
  }
  const Validity decoded = GenomeFromProto(proto, config.sim.max_modules, &individual.genome);
  if (!decoded.ok()) {
    throw StoreError(fmt::format("{}: individual {}: {}", where, individual.id, decoded.Message()));
  }
  individual.hash = GenomeHash(individual.genome);
  if (HashToHex(individual.hash) != row.hash) {
    throw StoreError(fmt::format("{}: individual {}: the genome's hash is {}, the row says {}",
                                 where, individual.id, HashToHex(individual.hash), row.hash));
  }
  individual.result = CheckedResult(row);
  if (!individual.result) {
    throw StoreError(
        fmt::format("{}: individual {}: unknown status '{}'", where, individual.id, row.status));
  }
  if (row.parent_a)
    individual.origin.parent_a = static_cast<IndividualId>(*row.parent_a);
  if (row.parent_b)
    individual.origin.parent_b = static_cast<IndividualId>(*row.parent_b);
  if (row.op) {
    individual.origin.op = OperatorFromName(*row.op);
    if (!individual.origin.op) {
      throw StoreError(
          fmt::format("{}: individual {}: unknown operator '{}'", where, individual.id, *row.op));
    }
  }
  individual.origin.fallback = row.fallback;
  return individual;
}

}  // namespace

std::string RunStore::PathIn(const std::string& run_dir) {
  return (fs::path(run_dir) / "run.db").string();
}

RunStore::RunStore(std::unique_ptr<Database> db, const std::string& run_dir)
    : db_(std::move(db)), run_dir_(run_dir) {}

std::unique_ptr<RunStore> RunStore::Create(const std::string& run_dir,
                                           const ExperimentConfig& config,
                                           const std::string& run_id) {
  const std::string path = PathIn(run_dir);
  if (fs::exists(path)) {
    throw StoreError(
        fmt::format("{} already holds a run ({}); resume it with --resume or choose "
                    "another --run-dir",
                    run_dir, path));
  }
  auto db = std::make_unique<Database>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  db->Execute("PRAGMA journal_mode=WAL");
  db->Execute("PRAGMA synchronous=FULL");
  std::unique_ptr<RunStore> store(new RunStore(std::move(db), run_dir));
  store->writer_ = true;
  Transaction t(*store->db_);
  store->db_->Execute(SchemaSql());
  RunRow run;
  run.run_id = run_id;
  run.schema_version = kSchemaVersion;
  google::protobuf::TextFormat::PrintToString(ExperimentConfigToProto(config), &run.config);
  run.seed = static_cast<int64_t>(config.seed);
  run.build_id = kBuildId;
  run.started_at = NowUtc();
  run.physics_version = kPhysicsVersion;
  Statement insert_run(*store->db_, RunTable().InsertSql());
  RunTable().Insert(insert_run, run);
  Statement insert_trial(*store->db_, TrialTable().InsertSql());
  for (int k = 0; k < config.sim.trials.count; ++k) {
    TrialTable().Insert(
        insert_trial,
        {k, PerturbationJson(DrawTrial(config.sim, k), config.sim.max_modules).dump()});
  }
  t.Commit();
  store->config_ = config;
  store->run_id_ = run_id;
  store->started_at_ = run.started_at;
  store->physics_version_ = kPhysicsVersion;
  return store;
}

std::unique_ptr<RunStore> RunStore::Open(const std::string& run_dir, bool read_only,
                                         Check check_file) {
  const std::string path = PathIn(run_dir);
  if (!fs::exists(run_dir))
    throw StoreError(fmt::format("{}: no such run dir", run_dir));
  if (!fs::exists(path)) {
    throw StoreError(
        fmt::format("{}: no run.db here: not a run dir, or its run never started", run_dir));
  }
  auto db = read_only ? Database::OpenForReading(path)
                      : std::make_unique<Database>(path, SQLITE_OPEN_READWRITE);
  int version = 0;
  try {
    if (check_file == Check::kWholeFile) {
      Statement check(*db, "PRAGMA quick_check");
      if (!check.Step() || check.Text(0) != "ok") {
        throw StoreError(fmt::format("{}: the database is damaged: {}", path, check.Text(0)));
      }
    }
    version = SchemaVersion(*db);
  } catch (const StoreError& e) {
    throw StoreError(
        fmt::format("{} (is it truncated or overwritten? a run dir's run.db must be "
                    "the one its master wrote)",
                    e.what()));
  }
  // An older schema: migrated in place for a resume, in a copy for readers.
  if (version != kSchemaVersion) {
    if (read_only)
      db = Database::InMemoryCopyOf(*db);
    Migrate(*db);
  }
  std::unique_ptr<RunStore> store(new RunStore(std::move(db), run_dir));
  try {
    store->LoadRun();
  } catch (const StoreError& e) {
    throw StoreError(
        fmt::format("{} (is it truncated or overwritten? a run dir's run.db must be "
                    "the one its master wrote)",
                    e.what()));
  }
  if (!read_only) {
    store->writer_ = true;
    store->db_->Execute("PRAGMA journal_mode=WAL");  // a closed run was left in DELETE mode
    store->db_->Execute("PRAGMA synchronous=FULL");
    store->db_->Execute(LateTablesSql());
  }
  return store;
}

RunStore::~RunStore() {
  if (!writer_)
    return;
  // The run is closed (finished, interrupted or refused): its run.db becomes
  // one self-contained file again, with no -wal or -shm beside it, which a
  // reader can open read-only in a folder it cannot write, and a copy of
  // the file alone is the whole run. A reader with the file open keeps it
  // in WAL mode (SQLite refuses the switch while others read): harmless.
  try {
    Statement switched(*db_, "PRAGMA journal_mode=DELETE");  // answers the mode it is in
    if (switched.Step() && switched.Text(0) != "delete") {
      spdlog::warn(
          "{}: left in WAL mode (a reader had it open): its latest writes are in run.db-wal "
          "until a master or sqlite3 opens it again; copy it with sqlite3 run.db \".backup "
          "FILE\"",
          db_->path());
    }
  } catch (const StoreError& e) {
    spdlog::warn("{}", e.what());
  }
}

int RunStore::PhysicsVersionOf(const std::string& run_dir) {
  const std::string path = PathIn(run_dir);
  if (!fs::exists(path))
    return Open(run_dir, /*read_only=*/true)->physics_version();  // its error, by name
  const std::unique_ptr<Database> reader = Database::OpenForReading(path);
  const Database& db = *reader;
  if (SchemaVersion(db) < 5)
    return 1;
  Statement q(db, "SELECT physics_version FROM run WHERE id = 1");
  if (!q.Step())
    throw StoreError(fmt::format("{}: the run table is empty", path));
  return static_cast<int>(q.Int(0));
}

void RunStore::LoadRun() {
  Statement q(*db_, RunTable().SelectSql("WHERE id = 1"));
  if (!q.Step())
    throw StoreError(fmt::format("{}: the run table is empty", db_->path()));
  const RunRow run = RunTable().Read(q);
  if (run.schema_version != kSchemaVersion) {
    throw StoreError(fmt::format("{}: schema version {}, this build reads {}", db_->path(),
                                 run.schema_version, kSchemaVersion));
  }
  run_id_ = run.run_id;
  started_at_ = run.started_at;
  physics_version_ = static_cast<int>(run.physics_version);
  config_ = ParseExperimentConfig(run.config, db_->path() + " (run.config)");
}

void RunStore::UpdateStopCriteria(const ExperimentConfig& config) {
  if (config.stop == config_.stop)
    return;
  std::string config_text;
  google::protobuf::TextFormat::PrintToString(ExperimentConfigToProto(config), &config_text);
  Statement update(*db_, "UPDATE run SET config = ? WHERE id = 1");
  update.Bind(1, config_text).Run();
  config_ = config;
}

void RunStore::SaveGeneration(const Population& ranked, const GenerationRecord& record) {
  const GenerationStats& s = record.stats;
  Transaction t(*db_);
  nlohmann::json counts = nlohmann::json::object();
  for (const auto& [modules, n] : s.module_counts)
    counts[std::to_string(modules)] = n;
  GenerationRow g;
  g.generation = s.generation;
  g.completed_at = record.completed_at.empty() ? NowUtc() : record.completed_at;
  g.wall_seconds = record.wall_seconds;
  g.best = s.best;
  g.mean = s.mean;
  g.median = s.median;
  g.worst = s.worst;
  g.best_modules = s.best_modules;
  g.ok = s.ok;
  g.unstable = s.unstable;
  g.invalid = s.invalid;
  g.new_individuals = s.new_individuals;
  g.elites_reused = s.elites_reused;
  g.fallback_kept = s.fallback_kept;
  g.simulations = record.simulations;
  g.requeued = record.requeued;
  g.workers = record.workers;
  g.module_counts = counts.dump();
  g.population_digest = PopulationDigest(ranked);
  g.kept_spread = KeptSpread(ranked, config_.KeptCount());
  Statement insert_generation(*db_, GenerationTable().InsertSql());
  GenerationTable().Insert(insert_generation, g);

  Statement insert_operator(*db_, OperatorTable().InsertSql());
  for (int i = 0; i < kOperatorCount; ++i) {
    const OperatorStats& o = s.operators[static_cast<size_t>(i)];
    OperatorTable().Insert(insert_operator, {s.generation, std::string(OperatorName(OperatorAt(i))),
                                             o.applied, o.fallbacks, o.kept});
  }
  Statement insert_individual(*db_, IndividualTable().InsertSql());
  Statement insert_trial(*db_, IndividualTrialTable().InsertSql());
  v1::Genome scratch;
  for (size_t rank = 0; rank < ranked.individuals.size(); ++rank) {
    const Individual& i = ranked.individuals[rank];
    IndividualTable().Insert(insert_individual,
                             ToRow(i, ranked.generation, static_cast<int>(rank), &scratch));
    for (size_t k = 0; k < i.result->trials.size(); ++k) {
      IndividualTrialRow trial;
      trial.generation = ranked.generation;
      trial.rank = static_cast<int>(rank);
      trial.trial = static_cast<int>(k);
      trial.result = i.result->trials[k];
      IndividualTrialTable().Insert(insert_trial, trial);
    }
  }
  // The generation is safe now: the results kept for a crash are not needed.
  db_->Execute("DELETE FROM saved_result");
  if (checkpoint_hook_)
    checkpoint_hook_(ranked.generation);
  t.Commit();
}

void RunStore::SaveResults(const std::vector<TrialRecord>& results) {
  Transaction t(*db_);
  Statement insert(*db_, SavedResultTable().InsertSql());
  v1::Genome scratch;
  for (const TrialRecord& r : results) {
    SavedResultRow row;
    row.genome = r.message ? r.message->SerializeAsString() : GenomeBytes(*r.genome, &scratch);
    row.trial = r.trial;
    row.result = *r.result;
    SavedResultTable().Insert(insert, row);
  }
  t.Commit();
}

std::vector<SavedTrialResult> RunStore::SavedResults() const {
  std::vector<SavedTrialResult> saved;
  Statement q(*db_, SavedResultTable().SelectSql());
  while (q.Step()) {
    const SavedResultRow row = SavedResultTable().Read(q);
    v1::Genome proto;
    SavedTrialResult r;
    std::optional<EvaluationResult> result = CheckedResult(row);
    // A row that does not decode is not worth a failed resume: it is simulated again.
    if (!proto.ParseFromString(row.genome) || !result ||
        !GenomeFromProto(proto, config_.sim.max_modules, &r.genome).ok()) {
      continue;
    }
    r.trial = row.trial;
    r.result = std::move(*result);
    saved.push_back(std::move(r));
  }
  return saved;
}

void RunStore::SavePhysicsReference(const std::vector<TrialRecord>& items) {
  Transaction t(*db_);
  Statement insert(*db_, PhysicsReferenceTable().InsertSql());
  for (size_t i = 0; i < items.size(); ++i) {
    PhysicsReferenceRow row;
    row.item = static_cast<int>(i);
    row.genome = GenomeToProto(*items[i].genome).SerializeAsString();
    row.trial = items[i].trial;
    row.result = *items[i].result;
    PhysicsReferenceTable().Insert(insert, row);
  }
  t.Commit();
}

std::vector<SavedTrialResult> RunStore::PhysicsReference() const {
  std::vector<SavedTrialResult> reference;
  Statement q(*db_, PhysicsReferenceTable().SelectSql("ORDER BY item"));
  while (q.Step()) {
    const PhysicsReferenceRow row = PhysicsReferenceTable().Read(q);
    v1::Genome proto;
    SavedTrialResult r;
    std::optional<EvaluationResult> result = CheckedResult(row);
    if (!proto.ParseFromString(row.genome) || !result ||
        !GenomeFromProto(proto, config_.sim.max_modules, &r.genome).ok()) {
      throw StoreError(
          fmt::format("{}: physics_reference item {} does not decode", db_->path(), row.item));
    }
    r.trial = row.trial;
    r.result = std::move(*result);
    reference.push_back(std::move(r));
  }
  return reference;
}

void RunStore::RecordOtherPhysics(const std::string& worker, const std::string& detail) {
  Statement insert(*db_, OtherPhysicsTable().InsertSql());
  OtherPhysicsTable().Insert(insert, {worker, detail, NowUtc()});
}

std::vector<std::string> RunStore::OtherPhysicsWorkers() const {
  std::vector<std::string> workers;
  Statement q(*db_, OtherPhysicsTable().SelectSql());
  while (q.Step())
    workers.push_back(OtherPhysicsTable().Read(q).worker);
  return workers;
}

void RunStore::RecordSuspect(int generation, const std::string& worker, const std::string& detail) {
  Statement insert(*db_, SuspectTable().InsertSql());
  SuspectTable().Insert(insert, {generation, worker, detail, NowUtc()});
}

std::optional<int> RunStore::LastGeneration() const {
  Statement q(*db_, "SELECT MAX(generation) FROM generation");
  if (!q.Step() || q.IsNull(0))
    return std::nullopt;
  return static_cast<int>(q.Int(0));
}

Population RunStore::LoadGeneration(int generation) const {
  Population population;
  population.generation = generation;
  Statement q(*db_, IndividualTable().SelectSql("WHERE generation = ? ORDER BY rank"));
  q.Bind(1, int64_t{generation});
  const std::string where = fmt::format("{} generation {}", db_->path(), generation);
  while (q.Step())
    population.individuals.push_back(FromRow(IndividualTable().Read(q), config_, where));
  if (static_cast<int>(population.individuals.size()) != config_.population_size) {
    throw StoreError(fmt::format("{}: {} individuals stored, the run has {}", where,
                                 population.individuals.size(), config_.population_size));
  }
  for (size_t rank = 0; rank < population.individuals.size(); ++rank) {
    population.individuals[rank].result->trials = LoadTrials(generation, static_cast<int>(rank));
  }
  return population;
}

RunStore::GenerationsSummary RunStore::Summary() const {
  Statement q(*db_,
              "SELECT COUNT(*), MAX(CASE WHEN ok > 0 THEN best END), "
              "(SELECT workers FROM generation ORDER BY generation DESC LIMIT 1) FROM generation");
  GenerationsSummary summary;
  if (q.Step()) {
    summary.count = static_cast<int>(q.Int(0));
    if (!q.IsNull(1))
      summary.best = q.Real(1);
    summary.last_workers = static_cast<int>(q.Int(2));
  }
  return summary;
}

std::vector<GenerationRecord> RunStore::Generations() const {
  std::vector<GenerationRecord> records;
  Statement q(*db_, GenerationTable().SelectSql("ORDER BY generation"));
  while (q.Step()) {
    const GenerationRow g = GenerationTable().Read(q);
    GenerationRecord r;
    GenerationStats& s = r.stats;
    s.generation = g.generation;
    r.completed_at = g.completed_at;
    r.wall_seconds = g.wall_seconds;
    s.best = g.best;
    s.mean = g.mean;
    s.median = g.median;
    s.worst = g.worst;
    s.best_modules = g.best_modules;
    s.ok = g.ok;
    s.unstable = g.unstable;
    s.invalid = g.invalid;
    s.new_individuals = g.new_individuals;
    s.elites_reused = g.elites_reused;
    s.fallback_kept = g.fallback_kept;
    s.population = s.ok + s.unstable + s.invalid;
    r.simulations = g.simulations;
    r.requeued = g.requeued;
    r.workers = g.workers;
    try {
      const nlohmann::json counts = nlohmann::json::parse(g.module_counts);
      for (const auto& [modules, n] : counts.items()) {
        s.module_counts[std::stoi(modules)] = n.get<int>();
      }
    } catch (const std::exception& e) {
      throw StoreError(
          fmt::format("{}: generation {}: module_counts is not a JSON object of counts: {}",
                      db_->path(), s.generation, e.what()));
    }
    r.digest = g.population_digest;
    r.kept_spread = g.kept_spread;
    records.push_back(std::move(r));
  }
  Statement ops(*db_, OperatorTable().SelectSql());
  while (ops.Step()) {
    const OperatorRow o = OperatorTable().Read(ops);
    const std::optional<OperatorKind> op = OperatorFromName(o.op);
    if (!op || o.generation < 0 || o.generation >= static_cast<int>(records.size()))
      continue;
    OperatorStats& stats =
        records[static_cast<size_t>(o.generation)].stats.operators[static_cast<size_t>(*op)];
    stats.applied = o.applied;
    stats.fallbacks = o.fallbacks;
    stats.kept = o.kept;
  }
  return records;
}

std::optional<Individual> RunStore::FindIndividual(IndividualId id) const {
  Statement q(*db_, IndividualTable().SelectSql("WHERE id = ? ORDER BY generation DESC LIMIT 1"));
  q.Bind(1, static_cast<int64_t>(id));
  if (!q.Step())
    return std::nullopt;
  const IndividualRow row = IndividualTable().Read(q);
  Individual individual = FromRow(row, config_, db_->path());
  individual.result->trials = LoadTrials(row.generation, row.rank);
  return individual;
}

std::vector<EvaluationResult> RunStore::LoadTrials(int generation, int rank) const {
  Statement q(*db_,
              IndividualTrialTable().SelectSql("WHERE generation = ? AND rank = ? ORDER BY trial"));
  q.Bind(1, int64_t{generation}).Bind(2, int64_t{rank});
  std::vector<EvaluationResult> trials;
  while (q.Step()) {
    const IndividualTrialRow row = IndividualTrialTable().Read(q);
    std::optional<EvaluationResult> r = CheckedResult(row);
    if (!r) {
      throw StoreError(fmt::format("{}: generation {} rank {} trial {}: unknown status '{}'",
                                   db_->path(), generation, rank, row.trial, row.status));
    }
    trials.push_back(std::move(*r));
  }
  if (static_cast<int>(trials.size()) != config_.sim.trials.count) {
    throw StoreError(
        fmt::format("{}: generation {} rank {}: {} trial result(s) stored, the run has "
                    "{} trial(s)",
                    db_->path(), generation, rank, trials.size(), config_.sim.trials.count));
  }
  return trials;
}

std::vector<std::string> RunStore::TrialPerturbations() const {
  Statement q(*db_, TrialTable().SelectSql("ORDER BY trial"));
  std::vector<std::string> out;
  while (q.Step())
    out.push_back(TrialTable().Read(q).perturbation);
  return out;
}

std::string ResumeConflict(const ExperimentConfig& stored, const ExperimentConfig& requested) {
  v1::ExperimentConfig a = ExperimentConfigToProto(stored);
  v1::ExperimentConfig b = ExperimentConfigToProto(requested);
  a.clear_stop();
  b.clear_stop();
  std::string report;
  google::protobuf::util::MessageDifferencer differ;
  differ.ReportDifferencesToString(&report);
  if (differ.Compare(a, b))
    return "";
  // One line per field: "modified: population_size: 64 -> 96".
  std::string joined;
  size_t start = 0;
  while (start < report.size()) {
    size_t end = report.find('\n', start);
    if (end == std::string::npos)
      end = report.size();
    if (end > start)
      joined += (joined.empty() ? "" : "; ") + report.substr(start, end - start);
    start = end + 1;
  }
  return joined;
}

std::array<OperatorStats, kOperatorCount> OperatorTotals(
    const std::vector<GenerationRecord>& history) {
  std::array<OperatorStats, kOperatorCount> total{};
  for (const GenerationRecord& r : history) {
    for (size_t i = 0; i < total.size(); ++i) {
      total[i].applied += r.stats.operators[i].applied;
      total[i].fallbacks += r.stats.operators[i].fallbacks;
      total[i].kept += r.stats.operators[i].kept;
    }
  }
  return total;
}

}  // namespace molecube
