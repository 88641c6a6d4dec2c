#include "master/store/run_store.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/message_differencer.h>
#include <nlohmann/json.hpp>

#include "common/body_codec.h"
#include "common/build_info.h"
#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/text_format.h"
#include "common/trials.h"
#include "master/store/migrations.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

// The schema of kSchemaVersion (migrations.h): a change here is a new
// version and a migration step there.
constexpr const char* kSchema = R"sql(
CREATE TABLE run (
  id             INTEGER PRIMARY KEY CHECK (id = 1),
  run_id         TEXT NOT NULL,
  schema_version INTEGER NOT NULL,
  config         TEXT NOT NULL,
  seed           INTEGER NOT NULL,
  build_id       TEXT NOT NULL,
  started_at     TEXT NOT NULL
);
CREATE TABLE generation (
  generation        INTEGER PRIMARY KEY,
  completed_at      TEXT NOT NULL,
  wall_seconds      REAL NOT NULL,
  best              REAL NOT NULL,
  mean              REAL NOT NULL,
  median            REAL NOT NULL,
  worst             REAL NOT NULL,
  best_modules      INTEGER NOT NULL,
  ok                INTEGER NOT NULL,
  unstable          INTEGER NOT NULL,
  invalid           INTEGER NOT NULL,
  new_individuals   INTEGER NOT NULL,
  elites_reused     INTEGER NOT NULL,
  fallback_kept     INTEGER NOT NULL,
  simulations       INTEGER NOT NULL,
  requeued          INTEGER NOT NULL,
  workers           INTEGER NOT NULL,
  module_counts     TEXT NOT NULL,
  population_digest TEXT NOT NULL,
  kept_spread       REAL NOT NULL
);
CREATE TABLE operator_stats (
  generation INTEGER NOT NULL REFERENCES generation (generation),
  operator   TEXT NOT NULL,
  applied    INTEGER NOT NULL,
  fallbacks  INTEGER NOT NULL,
  kept       INTEGER NOT NULL,
  PRIMARY KEY (generation, operator)
);
CREATE TABLE individual (
  generation  INTEGER NOT NULL REFERENCES generation (generation),
  rank        INTEGER NOT NULL,
  id          INTEGER NOT NULL,
  born        INTEGER NOT NULL,
  genome      BLOB NOT NULL,
  body_hex    TEXT NOT NULL,
  hash        TEXT NOT NULL,
  modules     INTEGER NOT NULL,
  fitness     REAL NOT NULL,
  status      TEXT NOT NULL,
  reason      TEXT NOT NULL,
  parent_a    INTEGER,
  parent_b    INTEGER,
  operator    TEXT,
  fallback    INTEGER NOT NULL,
  steps       INTEGER NOT NULL,
  dx_modules  REAL NOT NULL,
  dy_modules  REAL NOT NULL,
  sim_wall_ms REAL NOT NULL,
  worker      TEXT NOT NULL,
  fitness_spread REAL NOT NULL,
  PRIMARY KEY (generation, rank)
);
CREATE INDEX individual_by_id ON individual (id, generation);
CREATE TABLE trial (
  trial        INTEGER PRIMARY KEY,
  perturbation TEXT NOT NULL
);
CREATE TABLE individual_trial (
  generation  INTEGER NOT NULL,
  rank        INTEGER NOT NULL,
  trial       INTEGER NOT NULL,
  fitness     REAL NOT NULL,
  status      TEXT NOT NULL,
  reason      TEXT NOT NULL,
  steps       INTEGER NOT NULL,
  dx_modules  REAL NOT NULL,
  dy_modules  REAL NOT NULL,
  sim_wall_ms REAL NOT NULL,
  worker      TEXT NOT NULL,
  PRIMARY KEY (generation, rank, trial),
  FOREIGN KEY (generation, rank) REFERENCES individual (generation, rank)
);
)sql";

// Added after the first runs were written: made on open when missing.
constexpr const char* kSuspectTable = R"sql(
CREATE TABLE IF NOT EXISTS suspect_worker (
  generation INTEGER NOT NULL,
  worker     TEXT NOT NULL,
  detail     TEXT NOT NULL,
  noticed_at TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS saved_result (
  genome      BLOB NOT NULL,
  trial       INTEGER NOT NULL,
  fitness     REAL NOT NULL,
  status      TEXT NOT NULL,
  reason      TEXT NOT NULL,
  steps       INTEGER NOT NULL,
  dx_modules  REAL NOT NULL,
  dy_modules  REAL NOT NULL,
  sim_wall_ms REAL NOT NULL,
  worker      TEXT NOT NULL
);
)sql";

// ReadIndividual reads the first 16; the last two say where its trials are.
constexpr const char* kIndividualColumns =
    "id, born, genome, hash, fitness, status, reason, parent_a, parent_b, operator, fallback, "
    "steps, dx_modules, dy_modules, sim_wall_ms, worker, generation, rank";

// One trial's result, in individual_trial and saved_result.
constexpr const char* kTrialResultColumns =
    "fitness, status, reason, steps, dx_modules, dy_modules, sim_wall_ms, worker";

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
    if (name == StatusName(s)) return s;
  }
  return std::nullopt;
}

// Binds the columns of kTrialResultColumns from `first` on.
void BindTrialResult(Statement& s, int first, const EvaluationResult& r) {
  s.Bind(first, r.fitness)
      .Bind(first + 1, std::string_view(StatusName(r.status)))
      .Bind(first + 2, r.reason)
      .Bind(first + 3, static_cast<int64_t>(r.steps))
      .Bind(first + 4, r.dx_modules)
      .Bind(first + 5, r.dy_modules)
      .Bind(first + 6, r.wall_ms)
      .Bind(first + 7, r.worker);
}

// Reads the columns of kTrialResultColumns from `first` on; nullopt when
// the status is not one of ours.
std::optional<EvaluationResult> ReadTrialResult(const Statement& q, int first) {
  const std::optional<EvalStatus> status = StatusFromName(q.Text(first + 1));
  if (!status) return std::nullopt;
  EvaluationResult r;
  r.fitness = q.Real(first);
  r.status = *status;
  r.reason = q.Text(first + 2);
  r.steps = static_cast<uint32_t>(q.Int(first + 3));
  r.dx_modules = q.Real(first + 4);
  r.dy_modules = q.Real(first + 5);
  r.wall_ms = q.Real(first + 6);
  r.worker = q.Text(first + 7);
  return r;
}

// The mean spread of the trials' fitnesses over the kept set.
double KeptSpread(const Population& ranked, int kept) {
  const size_t n = std::min(ranked.individuals.size(), static_cast<size_t>(std::max(kept, 0)));
  if (n == 0) return 0.0;
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += TrialSpread(*ranked.individuals[i].result);
  return sum / static_cast<double>(n);
}

// Reads the columns of kIndividualColumns, in that order.
Individual ReadIndividual(const Statement& row, const ExperimentConfig& config,
                          const std::string& where) {
  Individual individual;
  individual.id = static_cast<IndividualId>(row.Int(0));
  individual.born = static_cast<int>(row.Int(1));
  v1::Genome proto;
  if (!proto.ParseFromString(row.Blob(2))) {
    throw StoreError(fmt::format("{}: individual {}: the genome does not decode", where, individual.id));
  }
  const Validity decoded = GenomeFromProto(proto, config.sim.max_modules, &individual.genome);
  if (!decoded.ok()) {
    throw StoreError(fmt::format("{}: individual {}: {}", where, individual.id, decoded.Message()));
  }
  individual.hash = GenomeHash(individual.genome);
  if (HashToHex(individual.hash) != row.Text(3)) {
    throw StoreError(fmt::format("{}: individual {}: the genome's hash is {}, the row says {}",
                                 where, individual.id, HashToHex(individual.hash), row.Text(3)));
  }
  EvaluationResult result;
  result.fitness = row.Real(4);
  const std::optional<EvalStatus> status = StatusFromName(row.Text(5));
  if (!status) {
    throw StoreError(fmt::format("{}: individual {}: unknown status '{}'", where, individual.id, row.Text(5)));
  }
  result.status = *status;
  result.reason = row.Text(6);
  if (!row.IsNull(7)) individual.origin.parent_a = static_cast<IndividualId>(row.Int(7));
  if (!row.IsNull(8)) individual.origin.parent_b = static_cast<IndividualId>(row.Int(8));
  if (!row.IsNull(9)) {
    individual.origin.op = OperatorFromName(row.Text(9));
    if (!individual.origin.op) {
      throw StoreError(fmt::format("{}: individual {}: unknown operator '{}'", where, individual.id, row.Text(9)));
    }
  }
  individual.origin.fallback = row.Int(10) != 0;
  result.steps = static_cast<uint32_t>(row.Int(11));
  result.dx_modules = row.Real(12);
  result.dy_modules = row.Real(13);
  result.wall_ms = row.Real(14);
  result.worker = row.Text(15);
  individual.result = std::move(result);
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
    throw StoreError(fmt::format("{} already holds a run ({}); resume it with --resume or choose "
                                 "another --run-dir",
                                 run_dir, path));
  }
  auto db = std::make_unique<Database>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  db->Execute("PRAGMA journal_mode=WAL");
  db->Execute("PRAGMA synchronous=FULL");
  std::unique_ptr<RunStore> store(new RunStore(std::move(db), run_dir));
  Transaction t(*store->db_);
  store->db_->Execute(kSchema);
  store->db_->Execute(kSuspectTable);
  std::string config_text;
  google::protobuf::TextFormat::PrintToString(ExperimentConfigToProto(config), &config_text);
  Statement insert(*store->db_,
                   "INSERT INTO run (id, run_id, schema_version, config, seed, build_id, "
                   "started_at) VALUES (1, ?, ?, ?, ?, ?, ?)");
  insert.Bind(1, run_id)
      .Bind(2, int64_t{kSchemaVersion})
      .Bind(3, config_text)
      .Bind(4, static_cast<int64_t>(config.seed))
      .Bind(5, std::string_view(kBuildId))
      .Bind(6, NowUtc())
      .Run();
  Statement trial(*store->db_, "INSERT INTO trial (trial, perturbation) VALUES (?, ?)");
  for (int k = 0; k < config.sim.trials.count; ++k) {
    trial.Bind(1, int64_t{k})
        .Bind(2, PerturbationJson(DrawTrial(config.sim, k), config.sim.max_modules).dump())
        .Run();
  }
  t.Commit();
  store->config_ = config;
  store->run_id_ = run_id;
  return store;
}

std::unique_ptr<RunStore> RunStore::Open(const std::string& run_dir, bool read_only) {
  const std::string path = PathIn(run_dir);
  if (!fs::exists(run_dir)) throw StoreError(fmt::format("{}: no such run dir", run_dir));
  if (!fs::exists(path)) {
    throw StoreError(fmt::format("{}: no run.db here: not a run dir, or its run never started", run_dir));
  }
  auto db = std::make_unique<Database>(path, read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE);
  int version = 0;
  try {
    Statement check(*db, "PRAGMA quick_check");
    if (!check.Step() || check.Text(0) != "ok") {
      throw StoreError(fmt::format("{}: the database is damaged: {}", path, check.Text(0)));
    }
    version = SchemaVersion(*db);
  } catch (const StoreError& e) {
    throw StoreError(fmt::format("{} (is it truncated or overwritten? a run dir's run.db must be "
                                 "the one its master wrote)",
                                 e.what()));
  }
  // An older schema: migrated in place for a resume, in a copy for readers.
  if (version != kSchemaVersion) {
    if (read_only) db = Database::InMemoryCopyOf(*db);
    Migrate(*db);
  }
  std::unique_ptr<RunStore> store(new RunStore(std::move(db), run_dir));
  try {
    store->LoadRun();
  } catch (const StoreError& e) {
    throw StoreError(fmt::format("{} (is it truncated or overwritten? a run dir's run.db must be "
                                 "the one its master wrote)",
                                 e.what()));
  }
  if (!read_only) {
    store->db_->Execute("PRAGMA synchronous=FULL");
    store->db_->Execute(kSuspectTable);
  }
  return store;
}

void RunStore::LoadRun() {
  Statement run(*db_, "SELECT run_id, schema_version, config FROM run WHERE id = 1");
  if (!run.Step()) throw StoreError(fmt::format("{}: the run table is empty", db_->path()));
  if (run.Int(1) != kSchemaVersion) {
    throw StoreError(fmt::format("{}: schema version {}, this build reads {}", db_->path(), run.Int(1),
                                 kSchemaVersion));
  }
  run_id_ = run.Text(0);
  config_ = ParseExperimentConfig(run.Text(2), db_->path() + " (run.config)");
}

void RunStore::UpdateStopCriteria(const ExperimentConfig& config) {
  if (config.stop == config_.stop) return;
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
  for (const auto& [modules, n] : s.module_counts) counts[std::to_string(modules)] = n;
  Statement generation(*db_,
                       "INSERT INTO generation VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                       "?, ?, ?, ?, ?)");
  generation.Bind(1, int64_t{s.generation})
      .Bind(2, record.completed_at.empty() ? NowUtc() : record.completed_at)
      .Bind(3, record.wall_seconds)
      .Bind(4, s.best)
      .Bind(5, s.mean)
      .Bind(6, s.median)
      .Bind(7, s.worst)
      .Bind(8, int64_t{s.best_modules})
      .Bind(9, int64_t{s.ok})
      .Bind(10, int64_t{s.unstable})
      .Bind(11, int64_t{s.invalid})
      .Bind(12, int64_t{s.new_individuals})
      .Bind(13, int64_t{s.elites_reused})
      .Bind(14, int64_t{s.fallback_kept})
      .Bind(15, record.simulations)
      .Bind(16, record.requeued)
      .Bind(17, int64_t{record.workers})
      .Bind(18, counts.dump())
      .Bind(19, PopulationDigest(ranked))
      .Bind(20, KeptSpread(ranked, config_.KeptCount()))
      .Run();
  Statement op(*db_, "INSERT INTO operator_stats VALUES (?, ?, ?, ?, ?)");
  for (int i = 0; i < kOperatorCount; ++i) {
    const OperatorStats& o = s.operators[static_cast<size_t>(i)];
    op.Bind(1, int64_t{s.generation})
        .Bind(2, OperatorName(OperatorAt(i)))
        .Bind(3, int64_t{o.applied})
        .Bind(4, int64_t{o.fallbacks})
        .Bind(5, int64_t{o.kept})
        .Run();
  }
  Statement row(*db_,
                "INSERT INTO individual VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
                "?, ?, ?, ?)");
  Statement trial_row(*db_, fmt::format("INSERT INTO individual_trial (generation, rank, trial, {}) "
                                        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                                        kTrialResultColumns));
  for (size_t rank = 0; rank < ranked.individuals.size(); ++rank) {
    const Individual& i = ranked.individuals[rank];
    const EvaluationResult& r = *i.result;
    row.Bind(1, int64_t{ranked.generation})
        .Bind(2, static_cast<int64_t>(rank))
        .Bind(3, static_cast<int64_t>(i.id))
        .Bind(4, int64_t{i.born})
        .BindBlob(5, GenomeToProto(i.genome).SerializeAsString())
        .Bind(6, BodyToHex(EncodeBody(i.genome)))
        .Bind(7, HashToHex(i.hash))
        .Bind(8, static_cast<int64_t>(i.genome.modules.size()))
        .Bind(9, r.fitness)
        .Bind(10, std::string_view(StatusName(r.status)))
        .Bind(11, r.reason);
    if (i.origin.parent_a) row.Bind(12, static_cast<int64_t>(*i.origin.parent_a)); else row.BindNull(12);
    if (i.origin.parent_b) row.Bind(13, static_cast<int64_t>(*i.origin.parent_b)); else row.BindNull(13);
    if (i.origin.op) row.Bind(14, OperatorName(*i.origin.op)); else row.BindNull(14);
    row.Bind(15, int64_t{i.origin.fallback ? 1 : 0})
        .Bind(16, static_cast<int64_t>(r.steps))
        .Bind(17, r.dx_modules)
        .Bind(18, r.dy_modules)
        .Bind(19, r.wall_ms)
        .Bind(20, r.worker)
        .Bind(21, TrialSpread(r))
        .Run();
    for (size_t k = 0; k < r.trials.size(); ++k) {
      trial_row.Bind(1, int64_t{ranked.generation})
          .Bind(2, static_cast<int64_t>(rank))
          .Bind(3, static_cast<int64_t>(k));
      BindTrialResult(trial_row, 4, r.trials[k]);
      trial_row.Run();
    }
  }
  // The generation is safe now: the results kept for a crash are not needed.
  db_->Execute("DELETE FROM saved_result");
  if (checkpoint_hook_) checkpoint_hook_(ranked.generation);
  t.Commit();
}

void RunStore::SaveResults(const std::vector<TrialRecord>& results) {
  Transaction t(*db_);
  Statement insert(*db_, fmt::format("INSERT INTO saved_result (genome, trial, {}) VALUES (?, ?, ?, "
                                     "?, ?, ?, ?, ?, ?, ?)",
                                     kTrialResultColumns));
  for (const TrialRecord& r : results) {
    insert.BindBlob(1, GenomeToProto(*r.genome).SerializeAsString()).Bind(2, int64_t{r.trial});
    BindTrialResult(insert, 3, *r.result);
    insert.Run();
  }
  t.Commit();
}

std::vector<SavedTrialResult> RunStore::SavedResults() const {
  std::vector<SavedTrialResult> saved;
  Statement q(*db_, fmt::format("SELECT genome, trial, {} FROM saved_result", kTrialResultColumns));
  while (q.Step()) {
    v1::Genome proto;
    SavedTrialResult r;
    std::optional<EvaluationResult> result = ReadTrialResult(q, 2);
    // A row that does not decode is not worth a failed resume: it is simulated again.
    if (!proto.ParseFromString(q.Blob(0)) || !result ||
        !GenomeFromProto(proto, config_.sim.max_modules, &r.genome).ok()) {
      continue;
    }
    r.trial = static_cast<int>(q.Int(1));
    r.result = std::move(*result);
    saved.push_back(std::move(r));
  }
  return saved;
}

void RunStore::RecordSuspect(int generation, const std::string& worker, const std::string& detail) {
  Statement insert(*db_, "INSERT INTO suspect_worker VALUES (?, ?, ?, ?)");
  insert.Bind(1, int64_t{generation}).Bind(2, worker).Bind(3, detail).Bind(4, NowUtc()).Run();
}

std::optional<int> RunStore::LastGeneration() const {
  Statement q(*db_, "SELECT MAX(generation) FROM generation");
  if (!q.Step() || q.IsNull(0)) return std::nullopt;
  return static_cast<int>(q.Int(0));
}

Population RunStore::LoadGeneration(int generation) const {
  Population population;
  population.generation = generation;
  Statement q(*db_, fmt::format("SELECT {} FROM individual WHERE generation = ? ORDER BY rank",
                                kIndividualColumns));
  q.Bind(1, int64_t{generation});
  const std::string where = fmt::format("{} generation {}", db_->path(), generation);
  while (q.Step()) population.individuals.push_back(ReadIndividual(q, config_, where));
  if (static_cast<int>(population.individuals.size()) != config_.population_size) {
    throw StoreError(fmt::format("{}: {} individuals stored, the run has {}", where,
                                 population.individuals.size(), config_.population_size));
  }
  for (size_t rank = 0; rank < population.individuals.size(); ++rank) {
    population.individuals[rank].result->trials = LoadTrials(generation, static_cast<int>(rank));
  }
  return population;
}

std::vector<GenerationRecord> RunStore::Generations() const {
  std::vector<GenerationRecord> records;
  Statement q(*db_,
              "SELECT generation, completed_at, wall_seconds, best, mean, median, worst, "
              "best_modules, ok, unstable, invalid, new_individuals, elites_reused, fallback_kept, "
              "simulations, requeued, workers, module_counts, population_digest, kept_spread "
              "FROM generation ORDER BY generation");
  while (q.Step()) {
    GenerationRecord r;
    GenerationStats& s = r.stats;
    s.generation = static_cast<int>(q.Int(0));
    r.completed_at = q.Text(1);
    r.wall_seconds = q.Real(2);
    s.best = q.Real(3);
    s.mean = q.Real(4);
    s.median = q.Real(5);
    s.worst = q.Real(6);
    s.best_modules = static_cast<int>(q.Int(7));
    s.ok = static_cast<int>(q.Int(8));
    s.unstable = static_cast<int>(q.Int(9));
    s.invalid = static_cast<int>(q.Int(10));
    s.new_individuals = static_cast<int>(q.Int(11));
    s.elites_reused = static_cast<int>(q.Int(12));
    s.fallback_kept = static_cast<int>(q.Int(13));
    s.population = s.ok + s.unstable + s.invalid;
    r.simulations = q.Int(14);
    r.requeued = q.Int(15);
    r.workers = static_cast<int>(q.Int(16));
    try {
      const nlohmann::json counts = nlohmann::json::parse(q.Text(17));
      for (const auto& [modules, n] : counts.items()) {
        s.module_counts[std::stoi(modules)] = n.get<int>();
      }
    } catch (const std::exception& e) {
      throw StoreError(fmt::format("{}: generation {}: module_counts is not a JSON object of counts: {}",
                                   db_->path(), s.generation, e.what()));
    }
    r.digest = q.Text(18);
    r.kept_spread = q.Real(19);
    records.push_back(std::move(r));
  }
  Statement ops(*db_, "SELECT generation, operator, applied, fallbacks, kept FROM operator_stats");
  while (ops.Step()) {
    const int g = static_cast<int>(ops.Int(0));
    const std::optional<OperatorKind> op = OperatorFromName(ops.Text(1));
    if (!op || g < 0 || g >= static_cast<int>(records.size())) continue;
    OperatorStats& o = records[static_cast<size_t>(g)].stats.operators[static_cast<size_t>(*op)];
    o.applied = static_cast<int>(ops.Int(2));
    o.fallbacks = static_cast<int>(ops.Int(3));
    o.kept = static_cast<int>(ops.Int(4));
  }
  return records;
}

std::optional<Individual> RunStore::FindIndividual(IndividualId id) const {
  Statement q(*db_, fmt::format("SELECT {} FROM individual WHERE id = ? ORDER BY generation DESC "
                                "LIMIT 1",
                                kIndividualColumns));
  q.Bind(1, static_cast<int64_t>(id));
  if (!q.Step()) return std::nullopt;
  Individual individual = ReadIndividual(q, config_, db_->path());
  individual.result->trials = LoadTrials(static_cast<int>(q.Int(16)), static_cast<int>(q.Int(17)));
  return individual;
}

std::vector<EvaluationResult> RunStore::LoadTrials(int generation, int rank) const {
  Statement q(*db_, fmt::format("SELECT {} FROM individual_trial WHERE generation = ? AND rank = ? "
                                "ORDER BY trial",
                                kTrialResultColumns));
  q.Bind(1, int64_t{generation}).Bind(2, int64_t{rank});
  std::vector<EvaluationResult> trials;
  while (q.Step()) {
    std::optional<EvaluationResult> r = ReadTrialResult(q, 0);
    if (!r) {
      throw StoreError(fmt::format("{}: generation {} rank {} trial {}: unknown status '{}'",
                                   db_->path(), generation, rank, trials.size(), q.Text(1)));
    }
    trials.push_back(std::move(*r));
  }
  if (static_cast<int>(trials.size()) != config_.sim.trials.count) {
    throw StoreError(fmt::format("{}: generation {} rank {}: {} trial result(s) stored, the run has "
                                 "{} trial(s)",
                                 db_->path(), generation, rank, trials.size(),
                                 config_.sim.trials.count));
  }
  return trials;
}

std::vector<std::string> RunStore::TrialPerturbations() const {
  Statement q(*db_, "SELECT perturbation FROM trial ORDER BY trial");
  std::vector<std::string> out;
  while (q.Step()) out.push_back(q.Text(0));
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
  if (differ.Compare(a, b)) return "";
  // One line per field: "modified: population_size: 64 -> 96".
  std::string joined;
  size_t start = 0;
  while (start < report.size()) {
    size_t end = report.find('\n', start);
    if (end == std::string::npos) end = report.size();
    if (end > start) joined += (joined.empty() ? "" : "; ") + report.substr(start, end - start);
    start = end + 1;
  }
  return joined;
}

}  // namespace molecube
