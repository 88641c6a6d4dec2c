// The tables of run.db (schema version kSchemaVersion, migrations.h), each
// declared once: its row and its columns. docs/run-store.md says what every
// column means. A status is kept as its text in the row and checked by the
// reader, which knows where the row is.
#pragma once

#include <optional>
#include <string>

#include "common/evaluation.h"
#include "master/evolution/population.h"
#include "master/store/table.h"

namespace molecube {

struct RunRow {
  int64_t id = 1;  // the one row
  std::string run_id;
  int64_t schema_version = 0;
  std::string config;  // ExperimentConfig, text format
  int64_t seed = 0;
  std::string build_id;
  std::string started_at;
  int64_t physics_version = 0;  // common/physics_version.h
};

struct GenerationRow {
  int generation = 0;
  std::string completed_at;
  double wall_seconds = 0;
  double best = 0, mean = 0, median = 0, worst = 0;
  int best_modules = 0;
  int ok = 0, unstable = 0, invalid = 0;
  int new_individuals = 0, elites_reused = 0, fallback_kept = 0;
  int64_t simulations = 0, requeued = 0;
  int workers = 0;
  std::string module_counts;  // JSON object: module count -> individuals
  std::string population_digest;
  double kept_spread = 0;
};

struct OperatorRow {
  int generation = 0;
  std::string op;
  int applied = 0, fallbacks = 0, kept = 0;
};

// One evaluation's columns, shared by the tables that hold one.
struct ResultColumns {
  EvaluationResult result;  // its status is written from here...
  std::string status;       // ...and read into here
};

struct IndividualRow : ResultColumns {
  int generation = 0;
  int rank = 0;
  int64_t id = 0;
  int born = 0;
  std::string genome;  // molecube.v1.Genome bytes
  std::string body_hex;
  std::string hash;
  int modules = 0;
  std::optional<int64_t> parent_a, parent_b;
  std::optional<std::string> op;
  bool fallback = false;
  double fitness_spread = 0;
};

struct IndividualTrialRow : ResultColumns {
  int generation = 0;
  int rank = 0;
  int trial = 0;
};

struct SavedResultRow : ResultColumns {
  std::string genome;  // molecube.v1.Genome bytes
  int trial = 0;
};

struct TrialRow {
  int trial = 0;
  std::string perturbation;  // PerturbationJson
};

// The run's physics reference: the calibration set and the first accepted
// worker's results of it (master/dispatch/physics_check.h).
struct PhysicsReferenceRow : ResultColumns {
  int item = 0;
  std::string genome;  // molecube.v1.Genome bytes
  int trial = 0;
};

// A worker admitted although its physics differ (--accept-any-physics).
struct OtherPhysicsRow {
  std::string worker;
  std::string detail;
  std::string noticed_at;
};

struct SuspectRow {
  int generation = 0;
  std::string worker;
  std::string detail;
  std::string noticed_at;
};

const Table<RunRow>& RunTable();
const Table<GenerationRow>& GenerationTable();
const Table<OperatorRow>& OperatorTable();
const Table<IndividualRow>& IndividualTable();
const Table<IndividualTrialRow>& IndividualTrialTable();
const Table<SavedResultRow>& SavedResultTable();
const Table<TrialRow>& TrialTable();
const Table<SuspectRow>& SuspectTable();
const Table<PhysicsReferenceRow>& PhysicsReferenceTable();  // schema 3
const Table<OtherPhysicsRow>& OtherPhysicsTable();          // schema 3

// Every table and index of a new run.db.
std::string SchemaSql();
// The tables an older file may lack (made when opened for writing).
std::string LateTablesSql();

}  // namespace molecube
