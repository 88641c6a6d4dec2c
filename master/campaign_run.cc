#include "master/campaign_run.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/mutex.h"
#include "common/run_program.h"
#include "common/text_format.h"
#include "master/dashboard/dashboard_server.h"
#include "master/dashboard/dashboard_urls.h"
#include "master/evolution/search.h"
#include "master/process_host.h"
#include "master/run_dir_lock.h"
#include "master/run_session.h"

namespace molecube {

namespace {

namespace fs = std::filesystem;
using Steady = std::chrono::steady_clock;
using nlohmann::json;

constexpr char kManifest[] = "campaign.json";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("cannot read {}", path.string()));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// What CAMPAIGN_DIR/campaign.json holds: the configurations by name (their
// files copied into CAMPAIGN_DIR/configs/), the seeds and the overrides.
struct Manifest {
  std::vector<std::string> configs;
  int seeds = 0;
  std::optional<int> generations;
  std::optional<int> population;

  json ToJson() const {
    json j{{"configs", configs}, {"seeds", seeds}};
    if (generations)
      j["generations"] = *generations;
    if (population)
      j["population"] = *population;
    return j;
  }
  static Manifest Read(const fs::path& path) {
    Manifest m;
    try {
      const json j = json::parse(ReadFile(path));
      m.configs = j.at("configs").get<std::vector<std::string>>();
      m.seeds = j.at("seeds").get<int>();
      if (j.contains("generations"))
        m.generations = j["generations"].get<int>();
      if (j.contains("population"))
        m.population = j["population"].get<int>();
    } catch (const json::exception& e) {
      throw InputError(fmt::format("{}: not a campaign manifest: {}", path.string(), e.what()));
    }
    if (m.configs.empty() || m.seeds < 1)
      throw InputError(fmt::format("{}: no configs or no seeds", path.string()));
    return m;
  }
};

// One run of the campaign and the thread that evolves it.
struct Slot {
  std::string name;  // its folder
  std::unique_ptr<RunSession> session;
  std::optional<RunDirLock> lock;
  int index = -1;  // in the worker pool
  enum State { kPending, kRunning, kDone, kInterrupted, kFailed };
  std::atomic<State> state{kPending};
  std::string error;
  std::thread thread;
  std::chrono::steady_clock::time_point began{};  // when its thread started
  LiveStatus live;                                // its figures, for the dashboard
};

class Campaign {
 public:
  explicit Campaign(const CampaignOptions& options)
      : options_(options),
        master_(options.master),
        dir_(options.master.run_dir),
        host_(options.master, dir_) {}

  int Run() {
    try {
      CheckFlags();
      Prepare();
      OpenRuns();
    } catch (...) {  // InputError, StoreError, a held lock: all of it input
      return ExitCodeOf(std::current_exception(), kMasterBadInput);
    }
    if (active_.empty()) {
      spdlog::info("{}: every run of the campaign is complete; nothing to do", dir_.string());
      return kMasterOk;
    }
    host_.HandleSignals();
    start_ = Steady::now();
    try {
      StartService();
      StartDashboard();
      host_.pool()->Serve([this] {
        return Turn();
      });
      ClearLine();
      if (Slot* failed = FirstFailed()) {
        host_.pool()->Abandon();
        JoinAll();
        host_.pool()->Shutdown("the campaign failed");
        StopDashboard();
        spdlog::error("{}: {}; the other runs are saved up to their last generation", failed->name,
                      failed->error);
        return kMasterFailed;
      }
      JoinAll();
      host_.pool()->Shutdown("the campaign is complete");
      StopDashboard();
      Finish();
      return kMasterOk;
    } catch (...) {
      return End(std::current_exception());
    }
  }

 private:
  void CheckFlags() {
    if (master_.seed)
      throw InputError("a campaign sets each run's seed (1 to --seeds); --seed does not apply");
    if (options_.parallel_runs < 1)
      throw InputError("--parallel-runs must be at least 1");
    host_.CheckFlags();
  }

  // The campaign's dir, its lock and its manifest: written for a new
  // campaign, read (and held to the flags) to resume one.
  void Prepare() {
    const fs::path manifest_path = dir_ / kManifest;
    if (!master_.resume) {
      if (options_.config_paths.empty())
        throw InputError("a campaign needs at least one --config");
      if (options_.seeds < 1)
        throw InputError("a campaign needs --seeds N (N >= 1)");
      if (fs::exists(manifest_path)) {
        throw InputError(fmt::format(
            "{} holds a campaign already: continue it with --resume, or choose another --run-dir",
            dir_.string()));
      }
      manifest_.seeds = options_.seeds;
      manifest_.generations = master_.generations;
      manifest_.population = master_.population;
      std::map<std::string, std::string> texts;
      for (const std::string& path : options_.config_paths) {
        const std::string name = fs::path(path).stem().string();
        if (texts.contains(name)) {
          throw InputError(fmt::format(
              "two --config files are named {}: a campaign names its runs by the file's stem",
              name));
        }
        // Every config is checked before anything is made.
        (void)LoadRunConfig({path, "", false, 1, master_.generations, master_.population});
        texts[name] = ReadFile(path);
        manifest_.configs.push_back(name);
      }
      std::error_code ec;
      fs::create_directories(dir_ / "configs", ec);
      if (ec) {
        throw InputError(
            fmt::format("cannot create the campaign dir {}: {}", dir_.string(), ec.message()));
      }
      host_.Lock();
      for (const auto& [name, text] : texts)
        std::ofstream(dir_ / "configs" / (name + ".pbtxt"), std::ios::trunc) << text;
      WriteManifest();
      return;
    }
    if (!fs::exists(manifest_path)) {
      throw InputError(fmt::format("cannot resume {}: no {} there (not a campaign's dir)",
                                   dir_.string(), kManifest));
    }
    host_.Lock();
    manifest_ = Manifest::Read(manifest_path);
    std::vector<std::string> names;
    for (const std::string& path : options_.config_paths)
      names.push_back(fs::path(path).stem().string());
    if (!names.empty() && names != manifest_.configs) {
      throw InputError(fmt::format("cannot resume {}: it runs configs {}, not {}", dir_.string(),
                                   fmt::join(manifest_.configs, ", "), fmt::join(names, ", ")));
    }
    if (options_.seeds != 0 && options_.seeds != manifest_.seeds) {
      throw InputError(fmt::format("cannot resume {}: it runs {} seed(s), not {}", dir_.string(),
                                   manifest_.seeds, options_.seeds));
    }
    if (master_.population && master_.population != manifest_.population)
      throw InputError(
          fmt::format("cannot resume {}: the population may not change", dir_.string()));
    if (master_.generations && master_.generations != manifest_.generations) {
      manifest_.generations = master_.generations;  // a stop criterion: it may change
      WriteManifest();
    }
  }

  void WriteManifest() {
    const fs::path path = dir_ / kManifest;
    const fs::path temporary = dir_ / (std::string(kManifest) + ".tmp");
    std::ofstream(temporary, std::ios::trunc) << manifest_.ToJson().dump(2) << "\n";
    fs::rename(temporary, path);
  }

  // Every run's session: resumed where its run.db is, created elsewhere;
  // the complete ones only say so.
  void OpenRuns() {
    for (const std::string& config : manifest_.configs) {
      for (int seed = 1; seed <= manifest_.seeds; ++seed) {
        auto slot = std::make_unique<Slot>();
        slot->name = CampaignRunName(config, static_cast<uint64_t>(seed));
        const fs::path run_dir = dir_ / slot->name;
        fs::create_directories(run_dir);
        slot->lock.emplace(run_dir.string());
        RunSource source;
        source.config_path = (dir_ / "configs" / (config + ".pbtxt")).string();
        source.run_dir = run_dir.string();
        source.resume = fs::exists(run_dir / "run.db");
        source.seed = static_cast<uint64_t>(seed);
        source.generations = manifest_.generations;
        source.population = manifest_.population;
        slot->session = std::make_unique<RunSession>(source, MasterHooks{});
        if (slot->session->AlreadyComplete()) {
          slot->state = Slot::kDone;
          ++done_before_;
        } else {
          active_.push_back(slot.get());
        }
        slots_.push_back(std::move(slot));
      }
    }
    spdlog::info("campaign {}: {} config(s) x {} seed(s) = {} runs, {} complete already",
                 dir_.string(), manifest_.configs.size(), manifest_.seeds, slots_.size(),
                 done_before_);
  }

  // The session stopped early (the pool released every run's thread):
  // interrupted, with what is saved kept, or failed.
  int End(const std::exception_ptr& failure) {
    ClearLine();
    if (host_.pool())
      host_.pool()->Abandon();
    JoinAll();
    const int code = ExitCodeOf(failure);
    if (code == kMasterInterrupted) {
      spdlog::warn(
          "interrupted; every completed generation of every run is saved: continue with "
          "molecube-master campaign --run-dir {} --resume",
          dir_.string());
    }
    if (host_.pool())
      host_.pool()->Shutdown(code == kMasterInterrupted ? "the master was interrupted"
                                                        : "the master failed");
    StopDashboard();
    return code;
  }

  // One worker pool for every run left, then the workers: each is
  // calibrated for every run as it joins.
  void StartService() {
    host_.Secure();
    Slot& first = *active_.front();
    WorkerPool& pool = host_.StartPool(first.session->run_id(), first.session->config().sim);
    for (Slot* slot : active_) {
      slot->index =
          slot == &first ? 0 : pool.AddRun(slot->session->run_id(), slot->session->config().sim);
      slot->session->Attach(pool, slot->index);
    }
    host_.StartLocalWorkers();
    live_line_ = isatty(STDERR_FILENO) != 0;
  }

  void StartDashboard() {
    DashboardOptions dashboard;
    for (const std::unique_ptr<Slot>& slot : slots_) {
      dashboard.run_dirs.push_back(slot->session->run_dir().string());
      // The runs complete before this session are served from run.db alone.
      const bool active = std::find(active_.begin(), active_.end(), slot.get()) != active_.end();
      dashboard.live.push_back(active ? &slot->live : nullptr);
    }
    dashboard.campaign = &campaign_live_;
    host_.StartDashboard(std::move(dashboard), dir_ / "dashboard.url");
  }

  // The end, to the page: each run's state and the campaign's, once more.
  void StopDashboard() {
    if (!host_.has_dashboard())
      return;
    PublishLive(/*force=*/true);
    host_.StopDashboard();
  }

  static const char* StateName(Slot::State state) {
    switch (state) {
      case Slot::kPending:
        return "pending";
      case Slot::kRunning:
        return "running";
      case Slot::kDone:
        return "finished";
      case Slot::kInterrupted:
        return "interrupted";
      case Slot::kFailed:
        return "failed";
    }
    return "unknown";
  }

  // Each run's figures and the campaign's, for the dashboard, about four
  // times a second (each is a copy under its own mutex: the page never
  // holds up the loop).
  void PublishLive(bool force = false) {
    const Steady::time_point now = Steady::now();
    if (!host_.has_dashboard() || (!force && now - last_publish_ < std::chrono::milliseconds(250)))
      return;
    last_publish_ = now;
    const std::vector<WorkerRow> rows = host_.pool()->worker_rows();
    const int workers = host_.pool()->workers();
    for (Slot* slot : active_) {
      LiveSnapshot snapshot;
      snapshot.state = StateName(slot->state);
      snapshot.generation = slot->session->generation();
      snapshot.workers = workers;
      snapshot.worker_rows = rows;
      if (slot->state == Slot::kRunning) {
        const double elapsed = std::chrono::duration<double>(now - slot->began).count();
        const auto simulations = static_cast<double>(host_.pool()->totals(slot->index).simulations);
        snapshot.per_second = elapsed > 0 ? simulations / elapsed : 0;
        if (snapshot.per_second > 0)
          snapshot.eta_seconds = SimulationsLeft(*slot) / snapshot.per_second;
      } else if (slot->state == Slot::kDone) {
        snapshot.eta_seconds = 0;
      }
      slot->live.Publish(std::move(snapshot));
    }
    LiveSnapshot campaign;
    int done = done_before_;
    bool interrupted = false;
    for (Slot* slot : active_) {
      done += slot->state == Slot::kDone ? 1 : 0;
      campaign.running += slot->state == Slot::kRunning ? 1 : 0;
      interrupted = interrupted || slot->state == Slot::kInterrupted;
    }
    campaign.done = done;
    campaign.total = static_cast<int>(slots_.size());
    campaign.state = done == campaign.total ? "finished"
                     : FirstFailed()        ? "failed"
                     : interrupted          ? "interrupted"
                                            : "running";
    campaign.per_second = Rate();
    campaign.eta_seconds = done == campaign.total    ? 0
                           : campaign.per_second > 0 ? SimulationsLeft() / campaign.per_second
                                                     : -1;
    campaign.workers = workers;
    campaign.worker_rows = rows;
    campaign_live_.Publish(std::move(campaign));
  }

  // Between the loop's steps: finished runs joined, the next ones started,
  // progress drawn. True when the campaign is over (or a run failed).
  bool Turn() {
    int running = 0;
    for (Slot* slot : active_) {
      const Slot::State state = slot->state;
      if (state != Slot::kRunning && slot->thread.joinable())
        slot->thread.join();
      if (state == Slot::kFailed)
        return true;
      running += state == Slot::kRunning ? 1 : 0;
    }
    for (Slot* slot : active_) {
      if (running >= options_.parallel_runs)
        break;
      if (slot->state == Slot::kPending) {
        slot->state = Slot::kRunning;
        slot->began = Steady::now();
        slot->thread = std::thread([this, slot] {
          Evolve(*slot);
        });
        ++running;
      }
    }
    DrawProgress();
    PublishLive();
    return running == 0;
  }

  // A run's thread: the evolution loop through its queue to the worker pool.
  void Evolve(Slot& slot) {
    RunSession& session = *slot.session;
    const Steady::time_point begun = Steady::now();
    try {
      const EvolutionOutcome outcome = RunSearch(
          session.config(), session.queue(),
          session.Settings(master_.verify_elites,
                           [this, &slot](const GenerationStats& stats,
                                         const GenerationRecord& record, const DispatchTotals&) {
                             LogGeneration(slot, stats, record);
                           }));
      session.Finish(outcome, std::chrono::duration<double>(Steady::now() - begun).count());
      slot.state = Slot::kDone;
    } catch (const Interrupted&) {
      slot.state = Slot::kInterrupted;
    } catch (const std::exception& e) {
      slot.error = e.what();
      slot.state = Slot::kFailed;
    } catch (...) {
      slot.error = "an unknown failure (not a std::exception)";
      slot.state = Slot::kFailed;
    }
    host_.pool()->Wake();
  }

  Slot* FirstFailed() {
    for (Slot* slot : active_) {
      if (slot->state == Slot::kFailed)
        return slot;
    }
    return nullptr;
  }

  void JoinAll() {
    for (Slot* slot : active_) {
      if (slot->thread.joinable())
        slot->thread.join();
    }
  }

  // Simulations a run still needs, by its stop criteria (0 once done).
  static double SimulationsLeft(const Slot& slot) {
    if (slot.state == Slot::kDone)
      return 0;
    const ExperimentConfig& config = slot.session->config();
    const int done = slot.session->generations_done();
    const int remaining = std::max(0, config.stop.generations - done);
    const int fresh = AlgorithmOf(config).FreshPerGeneration(config);
    const double first = done == 0 ? config.population_size - fresh : 0;
    return (static_cast<double>(remaining) * fresh + first) * config.sim.trials.count;
  }

  // ... and all the unfinished runs.
  double SimulationsLeft() const {
    double left = 0;
    for (const Slot* slot : active_)
      left += SimulationsLeft(*slot);
    return left;
  }

  // The campaign's simulations per second, this session.
  double Rate() const {
    int64_t simulations = 0;
    for (Slot* slot : active_)
      simulations += host_.pool()->totals(slot->index).simulations;
    const double elapsed = std::chrono::duration<double>(Steady::now() - start_).count();
    return elapsed > 0 ? static_cast<double>(simulations) / elapsed : 0;
  }

  std::string Status() const {
    int done = done_before_;
    int running = 0;
    for (Slot* slot : active_) {
      done += slot->state == Slot::kDone ? 1 : 0;
      running += slot->state == Slot::kRunning ? 1 : 0;
    }
    const double rate = Rate();
    std::string eta = "-";
    if (rate > 0) {
      const int seconds = static_cast<int>(SimulationsLeft() / rate);
      eta = seconds >= 3600 ? fmt::format("{}h{:02}m", seconds / 3600, seconds / 60 % 60)
                            : fmt::format("{}m{:02}s", seconds / 60, seconds % 60);
    }
    return fmt::format("{}/{} runs done, {} running | {:.1f} sims/s | ETA {} | {} worker(s)", done,
                       slots_.size(), running, rate, eta, host_.pool()->workers());
  }

  void DrawProgress() {
    const Steady::time_point now = Steady::now();
    if (!live_line_ || now - last_draw_ < std::chrono::milliseconds(250))
      return;
    last_draw_ = now;
    MutexLock lock(output_mutex_);
    std::fprintf(stderr, "\r\x1b[Kcampaign: %s", Status().c_str());
    std::fflush(stderr);
    drawn_ = true;
  }

  void ClearLine() {
    MutexLock lock(output_mutex_);
    if (drawn_)
      std::fprintf(stderr, "\r\x1b[K");
    drawn_ = false;
  }

  // A run's generation, one log line with the campaign's progress.
  void LogGeneration(const Slot& slot, const GenerationStats& stats,
                     const GenerationRecord& record) {
    MutexLock lock(output_mutex_);
    if (drawn_)
      std::fprintf(stderr, "\r\x1b[K");
    drawn_ = false;
    spdlog::info("{} generation {:3}: best {:8.3f}  median {:8.3f}  {} simulated  {:.1f} s  | {}",
                 slot.name, stats.generation, stats.best, stats.median, record.simulations,
                 record.wall_seconds, Status());
  }

  void Finish() {
    const double wall = std::chrono::duration<double>(Steady::now() - start_).count();
    const DispatchTotals pool = host_.pool()->totals(0);
    spdlog::info(
        "campaign complete: {}/{} runs done, {:.1f} s this session; {} requeued task(s), {} "
        "worker(s) lost",
        slots_.size(), slots_.size(), wall, pool.scheduler.requeued, pool.scheduler.workers_lost);
    spdlog::info("statistics across seeds: molecube-master report --campaign {}", dir_.string());
  }

  const CampaignOptions& options_;
  const MasterOptions& master_;
  const fs::path dir_;
  Manifest manifest_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<Slot*> active_;  // the runs not complete at the start
  int done_before_ = 0;
  LiveStatus campaign_live_;  // before the host: its dashboard reads it, and the slots'
  ProcessHost host_;          // after the slots: its pool is gone before their queues
  Steady::time_point last_publish_{};
  Steady::time_point start_;
  bool live_line_ = false;
  Mutex output_mutex_;  // the progress line and the log lines share stderr
  bool drawn_ MOLECUBE_GUARDED_BY(output_mutex_) = false;
  Steady::time_point last_draw_{};
};

}  // namespace

std::string CampaignRunName(const std::string& config_name, uint64_t seed) {
  return fmt::format("{}-seed-{}", config_name, seed);
}

int RunCampaign(const CampaignOptions& options) {
  return Campaign(options).Run();
}

}  // namespace molecube
