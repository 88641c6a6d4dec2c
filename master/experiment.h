// The master process's run: load and check the experiment (or the stored
// one, to resume), bind, start the local workers, run the search through
// the run's queue to the worker pool, checkpoint every generation into
// RUN_DIR/run.db, show progress, and write RUN_DIR/summary.json and
// best.json at the end.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace molecube {

// Points where a test-only build of the master (molecube-test-master,
// tests/integration/test_master_main.cc) stops itself, so that the crash
// tests kill it exactly there; molecube-master sets none. Each gets the
// generation.
struct MasterHooks {
  std::function<void(int)> results_saved;      // trial results of the generation in progress saved
  std::function<void(int)> inside_checkpoint;  // its checkpoint's transaction open, not committed
  std::function<void(int)> checkpoint_done;    // its checkpoint committed
  std::optional<int> zap_fail_after;           // the CURVE handler fails after this many requests
};

struct MasterOptions {
  std::string config_path;
  std::string run_dir;
  int workers = 1;   // local worker processes; 0: remote workers only
  std::string bind;  // "": ipc in the run dir
  std::optional<uint64_t> seed;
  std::optional<int> generations;
  std::optional<int> population;
  bool resume = false;  // continue the run in run_dir from its last completed generation
  int heartbeat_ms = 1000;
  int liveness_ms = 5000;
  std::string log_level = "info";  // also the local workers'
  // CURVE: on when either file is given, and required beyond loopback.
  std::string curve_secret_path;    // the master's key pair; default RUN_DIR/master.secret
  std::string allow_keys_path;      // the workers' public keys: a file or a folder of *.public
  bool insecure = false;            // serve plain TCP beyond loopback anyway
  bool verify_elites = false;       // re-evaluate every result entering the kept set elsewhere
  bool accept_any_physics = false;  // admit workers whose calibration differs (not reproducible)
  std::string http;                 // --http ADDR:PORT: the dashboard (""): none
  bool http_remote = false;         // --http-remote: beyond loopback, with a token
  MasterHooks hooks;
};

// Exit codes of molecube-master.
inline constexpr int kMasterOk = 0;
inline constexpr int kMasterFailed = 1;    // could not run (bind, spawn, disk)
inline constexpr int kMasterBadInput = 2;  // a bad config file, flag or run dir
inline constexpr int kMasterInterrupted = 130;

int RunMaster(const MasterOptions& options);

struct ExperimentConfig;
// The experiment's figures, one log line (two for MAP-Elites).
void LogExperiment(const ExperimentConfig& config);

// `molecube-master keygen PREFIX`: writes PREFIX.secret (0600) and PREFIX.public.
int RunKeygen(const std::string& prefix);

// `molecube-master serve`: the dashboard over run dirs (a campaign's dir
// stands for every run dir in it), read-only, until SIGINT or SIGTERM.
struct ServeOptions {
  std::vector<std::string> run_dirs;
  std::string http = "127.0.0.1:8080";
  bool http_remote = false;
  std::string replay_cache;  // --replay-cache: "" for the default (ReplayCache::CacheDirFor)
};
int RunServe(const ServeOptions& options);

}  // namespace molecube
