#include "master/dashboard/run_json.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <google/protobuf/text_format.h>
#include <signal.h>
#include <unistd.h>

#include "master/evolution/experiment_config_codec.h"
#include "master/evolution/operator_kind.h"
#include "master/store/run_store.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;

// A run dir another master may be running: its lock file names a live pid
// on this host ("pid P on host H, since ..."). Never takes the lock: a
// reader must not make a starting master fail.
bool HeldByLiveMaster(const fs::path& dir) {
  std::ifstream in(dir / "master.lock");
  std::string word, host, on_word, host_word;
  long pid = 0;
  if (!(in >> word >> pid >> on_word >> host_word >> host) || word != "pid")
    return false;
  if (!host.empty() && host.back() == ',')
    host.pop_back();
  char own[256] = {};
  gethostname(own, sizeof own - 1);
  return host == own && pid > 0 && kill(static_cast<pid_t>(pid), 0) == 0;
}

// The dashboard opens a run dir on every request: the whole file was
// checked once, when serve (or the master) started.
std::unique_ptr<RunStore> OpenForRequest(const std::string& run_dir) {
  return RunStore::Open(run_dir, /*read_only=*/true, RunStore::Check::kSchemaOnly);
}

std::string StoredState(const fs::path& dir) {
  if (HeldByLiveMaster(dir))
    return "running";
  return fs::exists(dir / "summary.json") ? "finished" : "stopped";
}

}  // namespace

nlohmann::json RunStatusJson(const std::string& run_dir, const LiveSnapshot* live) {
  const std::unique_ptr<RunStore> store = OpenForRequest(run_dir);
  const ExperimentConfig& config = store->config();
  const RunStore::GenerationsSummary done = store->Summary();
  nlohmann::json status = {
      {"experiment", config.name},
      {"run_id", store->run_id()},
      {"run_dir", run_dir},
      {"algorithm", config.algorithm.kind()},
      {"seed", config.seed},
      {"physics_version", store->physics_version()},
      {"population", config.population_size},
      {"generations_planned", config.stop.generations},
      {"generation", done.count},
      {"evaluations", static_cast<int64_t>(done.count) * config.population_size},
      {"best_fitness", done.best ? nlohmann::json(*done.best) : nlohmann::json(nullptr)},
      {"workers", done.last_workers},
      {"state", live ? live->state : StoredState(run_dir)},
  };
  if (live) {
    status["workers"] = live->workers;
    status["in_progress"] = {
        {"generation", live->generation}, {"done", live->done}, {"total", live->total}};
    status["evaluations_per_second"] = live->per_second;
    status["eta_seconds"] =
        live->eta_seconds < 0 ? nlohmann::json(nullptr) : nlohmann::json(live->eta_seconds);
  }
  return status;
}

nlohmann::json GenerationsJson(const std::string& run_dir) {
  const std::unique_ptr<RunStore> store = OpenForRequest(run_dir);
  nlohmann::json rows = nlohmann::json::array();
  for (const GenerationRecord& r : store->Generations()) {
    const GenerationStats& s = r.stats;
    rows.push_back({{"generation", s.generation},
                    {"best", s.best},
                    {"mean", s.mean},
                    {"median", s.median},
                    {"worst", s.worst},
                    {"best_modules", s.best_modules},
                    {"ok", s.ok},
                    {"unstable", s.unstable},
                    {"invalid", s.invalid},
                    {"simulations", r.simulations},
                    {"requeued", r.requeued},
                    {"workers", r.workers},
                    {"wall_seconds", r.wall_seconds},
                    {"kept_spread", r.kept_spread},
                    {"digest", r.digest},
                    {"completed_at", r.completed_at}});
  }
  return rows;
}

nlohmann::json OperatorsJson(const std::string& run_dir) {
  const std::unique_ptr<RunStore> store = OpenForRequest(run_dir);
  const std::array<OperatorStats, kOperatorCount> total = OperatorTotals(store->Generations());
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < kOperatorCount; ++i) {
    const OperatorStats& o = total[static_cast<size_t>(i)];
    rows.push_back({{"operator", std::string(OperatorName(OperatorAt(i)))},
                    {"applied", o.applied},
                    {"fallbacks", o.fallbacks},
                    {"kept", o.kept}});
  }
  return rows;
}

nlohmann::json ConfigJson(const std::string& run_dir) {
  const std::unique_ptr<RunStore> store = OpenForRequest(run_dir);
  std::string text;
  google::protobuf::TextFormat::PrintToString(ExperimentConfigToProto(store->config()), &text);
  return {{"text", text}};
}

nlohmann::json CampaignJson(const LiveSnapshot& campaign) {
  return {{"state", campaign.state},
          {"runs_done", campaign.done},
          {"runs_running", campaign.running},
          {"runs_total", campaign.total},
          {"simulations_per_second", campaign.per_second},
          {"eta_seconds", campaign.eta_seconds < 0 ? nlohmann::json(nullptr)
                                                   : nlohmann::json(campaign.eta_seconds)},
          {"workers", campaign.workers}};
}

nlohmann::json WorkersJson(const std::vector<WorkerRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const WorkerRow& r : rows) {
    out.push_back({{"worker_id", r.worker_id},
                   {"host", r.host},
                   {"threads", r.threads},
                   {"tasks_done", r.tasks_done},
                   {"lost", r.lost},
                   {"strikes", r.strikes},
                   {"connected", r.connected},
                   {"state", r.state}});
  }
  return out;
}

}  // namespace molecube
