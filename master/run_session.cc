#include "master/run_session.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/physics_version.h"
#include "common/text_format.h"
#include "master/evolution/search.h"
#include "master/summary.h"

namespace molecube {

namespace {

using Steady = std::chrono::steady_clock;

void ApplyOverrides(const RunSource& source, ExperimentConfig* config) {
  if (source.seed)
    config->seed = *source.seed;
  if (source.generations)
    config->stop.generations = *source.generations;
  if (source.population)
    config->population_size = *source.population;
}

}  // namespace

ExperimentConfig LoadRunConfig(const RunSource& source) {
  ExperimentConfig config = LoadExperimentConfigFile(source.config_path);
  ApplyOverrides(source, &config);
  // The trials draw from the run's seed unless the config names their own;
  // stored resolved, so a creature file made from the run carries it.
  if (config.sim.trials.seed == 0)
    config.sim.trials.seed = config.seed;
  if (std::string error = ExperimentConfigError(config); !error.empty()) {
    throw InputError(
        fmt::format("{} with the command-line overrides: {}", source.config_path, error));
  }
  return config;
}

double TotalWall(const std::vector<GenerationRecord>& history) {
  double total = 0;
  for (const GenerationRecord& r : history)
    total += r.wall_seconds;
  return total;
}

RunSession::RunSession(const RunSource& source, MasterHooks hooks)
    : run_dir_(source.run_dir), hooks_(std::move(hooks)) {
  if (!source.resume) {
    config_ = LoadRunConfig(source);
    store_ =
        RunStore::Create(source.run_dir, config_, fmt::format("{}-{}", config_.name, config_.seed));
  } else {
    // Checked before Open migrates an older schema in place: a run refused
    // here stays as the build that made it can resume it.
    if (const int version = RunStore::PhysicsVersionOf(source.run_dir);
        version != kPhysicsVersion) {
      // Its workers would all fail the physics check at hello: say why first.
      throw InputError(fmt::format(
          "cannot resume {}: it was made under physics version {}, and this build simulates "
          "version {} (docs/simulation.md, \"Physics versions\"); report, serve and "
          "molecube-view still read it, and a new run continues under this physics",
          source.run_dir, version, kPhysicsVersion));
    }
    store_ = RunStore::Open(source.run_dir, /*read_only=*/false);
    const ExperimentConfig& stored = store_->config();
    config_ = stored;
    if (!source.config_path.empty()) {
      config_ = LoadRunConfig(source);
      if (std::string conflict = ResumeConflict(stored, config_); !conflict.empty()) {
        throw InputError(
            fmt::format("cannot resume {}: the config differs from the stored one (only "
                        "the stop criteria may change): {}",
                        source.run_dir, conflict));
      }
    } else {
      ApplyOverrides(source, &config_);
      if (std::string conflict = ResumeConflict(stored, config_); !conflict.empty()) {
        throw InputError(
            fmt::format("cannot resume {} with these flags: {}", source.run_dir, conflict));
      }
    }
    store_->UpdateStopCriteria(config_);
    history_ = store_->Generations();
    if (const std::optional<int> last = store_->LastGeneration())
      resume_from_ = store_->LoadGeneration(*last);
  }
  store_->set_checkpoint_hook(hooks_.inside_checkpoint);
  generation_ = resume_from_ ? resume_from_->generation + 1 : 0;
  generations_done_ = static_cast<int>(history_.size());
}

bool RunSession::AlreadyComplete() {
  if (!resume_from_)
    return false;
  const GenerationRecord& last = history_.back();
  const StopReason done = CheckStop(config_, last.stats, TotalWall(history_));
  if (done == StopReason::kNotYet) {
    spdlog::info("resuming {} after generation {}", run_dir_.string(), last.stats.generation);
    return false;
  }
  spdlog::info("{}: the run is already complete (generation {}, stop: {}); nothing to do",
               run_dir_.string(), last.stats.generation, StopReasonName(done));
  const EvolutionOutcome outcome =
      AlgorithmOf(config_).Ended(config_, *resume_from_, last.stats, done, LoadBatch());
  MutexLock lock(store_mutex_);
  WriteSummary(run_dir_.string(), config_, outcome, history_, DispatchTotals{}, 0.0,
               store_->OtherPhysicsWorkers());
  return true;
}

void RunSession::Attach(WorkerPool& pool, int slot) {
  pool_ = &pool;
  slot_ = slot;
  queue_ = std::make_unique<RunQueue>(pool, slot, config_.sim.trials);
  KeepResults();
  CheckPhysics();
}

// Trial results go to the run store as they arrive, and those the previous
// master saved before it stopped mid-generation are reused.
void RunSession::KeepResults() {
  queue_->set_generation(generation_);
  queue_->set_result_sink([this](std::vector<RunQueue::TrialResult> fresh) {
    // The genomes' messages, shared with the batch: its genomes may be
    // gone by the time these are written.
    auto saved = std::make_shared<std::vector<RunQueue::TrialResult>>(std::move(fresh));
    for (RunQueue::TrialResult& r : *saved)
      r.genome = nullptr;
    const int generation = generation_;
    writer_.Post([this, saved, generation] {
      std::vector<TrialRecord> records;
      records.reserve(saved->size());
      for (const RunQueue::TrialResult& r : *saved)
        records.push_back({nullptr, r.trial, &r.result, r.message.get()});
      {
        MutexLock lock(store_mutex_);
        store_->SaveResults(records);
      }
      spdlog::debug("saved {} trial result(s) of generation {}", saved->size(), generation);
      if (hooks_.results_saved)
        hooks_.results_saved(generation);
    });
  });
  if (resume_from_) {
    std::vector<SavedTrialResult> saved;
    {
      MutexLock lock(store_mutex_);
      saved = store_->SavedResults();
    }
    for (SavedTrialResult& r : saved)
      saved_.Add(r.genome, r.trial, std::move(r.result));
    if (saved_.size() > 0) {
      spdlog::info("{}: {} trial result(s) saved before the interruption will be reused",
                   run_dir_.string(), saved_.size());
    }
  }
  queue_->set_saved_trials(&saved_);
}

// Workers must simulate the run's physics bit for bit: the stored
// reference, or the first worker's, kept for later sessions.
void RunSession::CheckPhysics() {
  std::vector<SavedTrialResult> stored;
  {
    MutexLock lock(store_mutex_);
    stored = store_->PhysicsReference();
  }
  if (!stored.empty()) {
    PhysicsReference reference;
    for (SavedTrialResult& s : stored) {
      reference.items.push_back({std::move(s.genome), s.trial});
      reference.results.push_back(std::move(s.result));
    }
    pool_->set_physics_reference(std::move(reference), slot_);
  }
  pool_->set_physics_reference_sink(
      [this](const PhysicsReference& reference) {
        std::vector<TrialRecord> records;
        for (size_t i = 0; i < reference.items.size(); ++i) {
          records.push_back(
              {&reference.items[i].genome, reference.items[i].trial, &reference.results[i]});
        }
        MutexLock lock(store_mutex_);
        store_->SavePhysicsReference(records);
      },
      slot_);
  pool_->set_other_physics_sink(
      [this](const std::string& worker, const std::string& detail) {
        MutexLock lock(store_mutex_);
        store_->RecordOtherPhysics(worker, detail);
      },
      slot_);
}

std::function<Population(int)> RunSession::LoadBatch() const {
  return [this](int generation) {
    MutexLock lock(store_mutex_);
    return store_->LoadGeneration(generation);
  };
}

EvolutionOptions RunSession::Settings(bool verify_kept, Checkpointed checkpointed) {
  checkpointed_ = std::move(checkpointed);
  generation_start_ = Steady::now();
  before_ = queue_->totals();
  EvolutionOptions evolution;
  evolution.resume_from = resume_from_;
  evolution.elapsed_before_s = TotalWall(history_);
  evolution.verify_kept = verify_kept;
  evolution.load_generation = LoadBatch();
  evolution.on_generation = [this](const Population& ranked, const GenerationStats& stats) {
    Checkpoint(ranked, stats);
    return true;
  };
  return evolution;
}

// After every generation: its record and the ranked population into
// run.db, in one transaction, written on the store's thread while the next
// generation is bred and evaluated. At most one checkpoint is in flight:
// this one waits for the previous.
void RunSession::Checkpoint(const Population& ranked, const GenerationStats& stats) {
  const DispatchTotals totals = queue_->totals();
  GenerationRecord record;
  record.stats = stats;
  record.wall_seconds = std::chrono::duration<double>(Steady::now() - generation_start_).count();
  record.simulations = totals.simulations - before_.simulations;
  record.requeued = totals.scheduler.requeued - before_.scheduler.requeued;
  record.workers = queue_->workers();
  writer_.Drain();
  auto population = std::make_shared<const Population>(ranked);
  writer_.Post([this, population, record, suspects = queue_->TakeSuspectEvents()] {
    {
      MutexLock lock(store_mutex_);
      for (const SuspectEvent& e : suspects)
        store_->RecordSuspect(population->generation, e.worker_id, e.detail);
      spdlog::debug("checkpoint: writing generation {}", population->generation);
      store_->SaveGeneration(*population, record);
    }
    if (hooks_.checkpoint_done)
      hooks_.checkpoint_done(population->generation);
  });
  history_.push_back(record);
  generations_done_ = static_cast<int>(history_.size());
  before_ = totals;
  generation_start_ = Steady::now();
  generation_ = ranked.generation + 1;
  queue_->set_generation(generation_);
  if (checkpointed_)
    checkpointed_(stats, record, totals);
}

void RunSession::Finish(const EvolutionOutcome& outcome, double wall) {
  writer_.Drain();
  const DispatchTotals totals = queue_->totals();
  std::vector<std::string> other_physics;
  {
    MutexLock lock(store_mutex_);
    other_physics = store_->OtherPhysicsWorkers();
  }
  const nlohmann::json summary =
      WriteSummary(run_dir_.string(), config_, outcome, history_, totals, wall, other_physics);
  spdlog::info(
      "{}: done after {} generation(s) ({}): best fitness {} ({} modules), population "
      "digest {}",
      run_dir_.string(), summary["generations"].get<int>(), StopReasonName(outcome.reason),
      summary["best_fitness"].get<double>(), summary["best_modules"].get<int>(),
      summary["population_digest"].get<std::string>());
  if (!other_physics.empty()) {
    spdlog::warn(
        "{} is NOT REPRODUCIBLE: {} worker(s) with other physics were admitted "
        "(--accept-any-physics)",
        run_dir_.string(), other_physics.size());
  }
}

}  // namespace molecube
