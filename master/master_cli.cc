#include "master/master_cli.h"

#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "common/command_line.h"
#include "common/logging.h"
#include "master/campaign/campaign_report.h"
#include "master/campaign_run.h"
#include "master/store/report.h"

namespace molecube {

namespace {

// Every command's options, filled by the parser.
struct Commands {
  MasterOptions options;
  std::string log_level = "info";
  ReportOptions report;
  std::string campaign_dir;  // report --campaign
  ServeOptions serve;
  CampaignOptions campaign;
  std::string key_prefix;
  CLI::App* report_command = nullptr;
  CLI::App* serve_command = nullptr;
  CLI::App* campaign_command = nullptr;
  CLI::App* keygen_command = nullptr;
};

// A run's flags (the master's own; a campaign passes them to every run).
void AddRunOptions(CLI::App& app, Commands* c) {
  app.add_option("--config", c->options.config_path,
                 "the experiment file (protobuf text format); with --resume optional, and it must "
                 "match the stored one but for the stop criteria");
  app.add_option("--run-dir", c->options.run_dir,
                 "where the run's results go (created if missing)");
  app.add_option("--workers", c->options.workers,
                 "local worker processes to start (default: one per core; 0: remote only)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--bind", c->options.bind,
                 "endpoint for workers, e.g. tcp://*:5555 (default: ipc in the run dir)");
  app.add_option("--seed", c->options.seed, "override the config's seed");
  app.add_option("--generations", c->options.generations, "override the config's generation limit")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--population", c->options.population, "override the config's population size")
      ->check(CLI::Range(2, 100000));
  app.add_option(
      "--allow-keys", c->options.allow_keys_path,
      "CURVE: the workers' public keys, a file of public-key = \"...\" lines or a folder "
      "of *.public files; required when --bind is beyond loopback");
  app.add_option("--curve-secret", c->options.curve_secret_path,
                 "CURVE: the master's key pair file (default: RUN_DIR/master.secret, made if "
                 "missing); workers need the matching RUN_DIR/master.public");
  app.add_flag("--insecure", c->options.insecure,
               "serve plain, unauthenticated TCP beyond loopback (trusted networks only)");
  app.add_flag("--verify-elites", c->options.verify_elites,
               "untrusted workers: every result that would enter the kept set (MAP-Elites: the "
               "archive; a campaign: each run's) is simulated again on another worker; a worker "
               "whose results two others contradict is marked suspect "
               "(log, run.db) and dropped at the second time");
  app.add_flag("--accept-any-physics", c->options.accept_any_physics,
               "admit a worker whose simulator gives other bits than the run's on the calibration "
               "at hello (another Bullet, compiler or CPU path) instead of refusing it; the run is "
               "then not reproducible, and summary.json says so");
  app.add_flag("--resume", c->options.resume,
               "continue the run in --run-dir from its last completed generation");
  app.add_option("--heartbeat-ms", c->options.heartbeat_ms, "heartbeat interval")
      ->check(CLI::Range(10, 60000));
  app.add_option("--liveness-ms", c->options.liveness_ms,
                 "a worker silent this long is dropped and its tasks re-dispatched")
      ->check(CLI::Range(50, 600000));
  app.add_option("--http", c->options.http,
                 "serve the live dashboard at ADDR:PORT (or :PORT, loopback; port 0: any free "
                 "one); its URL goes to the log and RUN_DIR/dashboard.url (docs/dashboard.md)");
  app.add_flag("--http-remote", c->options.http_remote,
               "let --http listen beyond loopback; every request must then carry the token in "
               "the URL the master prints");
  app.add_option("--log-level", c->log_level, "trace, debug, info, warn, error or off");
}

void AddReportCommand(CLI::App& app, Commands* c) {
  c->report_command = app.add_subcommand(
      "report",
      "tables and a figure of a run (finished or still going): prints the per-generation and\n"
      "per-operator tables; writes RUN_DIR/fitness.csv, fitness.png, fitness.svg, best.pbtxt.\n"
      "Exit codes: 0 written; 1 a runtime failure (the plot); 2 bad input (a flag, a run dir)");
  c->report_command->add_option("--run-dir", c->report.run_dir, "the run");
  c->report_command->add_option("-o,--out", c->report.out_dir,
                                "where the files go (default: the run dir; needed for a run dir "
                                "you cannot write, and for --export --format pbtxt)");
  c->report_command
      ->add_option("--campaign", c->campaign_dir,
                   "instead of a run: a campaign's dir (run dirs CONFIG-seed-S): "
                   "campaign.csv, campaign.png and .svg, and a comparison of the "
                   "configurations over the seeds (Mann-Whitney U, A12, Holm)")
      ->excludes("--run-dir");
  c->report_command->add_option("--export", c->report.export_what,
                                "print genomes instead: a generation number, 'best' or 'all'");
  c->report_command
      ->add_option("--format", c->report.format,
                   "of --export: json (lines on standard output) or pbtxt (a creature "
                   "file per individual in -o DIR, which molecube-sim and molecube-view "
                   "take as they are)")
      ->check(CLI::IsMember({"json", "pbtxt"}));
  c->report_command->add_option("--lineage", c->report.lineage,
                                "print an individual's ancestry back to generation 0");
  c->report_command->add_flag("!--no-plot", c->report.plot, "skip the PNG and SVG (no gnuplot)");
  c->report_command->add_option(
      "--archive-axes", c->report.archive_axes,
      "bin every creature the run evaluated by the map_elites axes of this "
      "experiment file (also for a GA run): archive.csv, qd.csv, "
      "archive.png");
  c->report_command->add_flag("--images", c->report.images,
                              "also draw the best creature of every Nth generation (molecube-view, "
                              "headless) into RUN_DIR/images/, with a contact sheet");
  c->report_command
      ->add_option("--image-every", c->report.image_every,
                   "with --images: every this many generations (default: about 12 "
                   "pictures in all)")
      ->check(CLI::Range(1, 1000000));
}

void AddServeCommand(CLI::App& app, Commands* c) {
  c->serve_command = app.add_subcommand(
      "serve",
      "the dashboard over finished or running runs, read-only from their run.db, until Ctrl-C;\n"
      "several --run-dir side by side (a campaign's dir stands for every run in it).\n"
      "Exit codes: 0 stopped by Ctrl-C or SIGTERM (its normal end); 1 the address cannot be\n"
      "bound; 2 bad input (a flag, a run dir without run.db)");
  c->serve_command->add_option("--run-dir", c->serve.run_dirs, "a run dir (repeat for more)")
      ->required();
  c->serve_command->add_option("--http", c->serve.http,
                               "ADDR:PORT, :PORT or PORT (default 127.0.0.1:8080)");
  c->serve_command->add_flag("--http-remote", c->serve.http_remote,
                             "listen beyond loopback, with a token in the printed URL");
  c->serve_command->add_option(
      "--replay-cache", c->serve.replay_cache,
      "where the 3D replays are cached (default: RUN_DIR/dashboard/ when the run dir is "
      "writable, else $XDG_CACHE_HOME or ~/.cache/molecube-evo/replays/)");
}

void AddCampaignCommand(CLI::App& app, Commands* c) {
  c->campaign_command = app.add_subcommand(
      "campaign",
      "every (config, seed) pair as an ordinary run in RUN_DIR/<config>-seed-<S>/, seeds 1..N,\n"
      "all on one set of workers; the master's flags (--workers, --bind, --population,\n"
      "--generations, CURVE, --http, ...) apply to every run. --resume continues a killed\n"
      "campaign. Example: molecube-master campaign --config experiments/quick.pbtxt --seeds 3\n"
      "--run-dir runs/quick-campaign (docs/campaigns.md).\n"
      "Exit codes: 0 every run complete; 1 a run or the master failed (the other runs are saved);\n"
      "2 bad input (a config, a flag, a campaign dir); 130 stopped by Ctrl-C or SIGTERM");
  c->campaign_command->fallthrough();  // the master's own flags, after the subcommand too
  c->campaign_command->add_option("--config", c->campaign.config_paths,
                                  "an experiment file (repeat for several configurations)");
  c->campaign_command->add_option("--seeds", c->campaign.seeds, "seeds 1..N of each config")
      ->check(CLI::Range(1, 100000));
  c->campaign_command->add_option("--run-dir", c->options.run_dir, "the campaign's dir")
      ->required();
  c->campaign_command
      ->add_option("--parallel-runs", c->campaign.parallel_runs,
                   "runs evolving at once, filling each other's generation barriers (default 4)")
      ->check(CLI::Range(1, 10000));
}

void AddKeygenCommand(CLI::App& app, Commands* c) {
  c->keygen_command = app.add_subcommand(
      "keygen",
      "make a CURVE key pair: PREFIX.secret (mode 0600) and PREFIX.public.\n"
      "Exit codes: 0 written; 2 bad input (a flag, a file that cannot be written)");
  c->keygen_command->add_option("PREFIX", c->key_prefix, "e.g. keys/worker-node17")->required();
}

// Runs the command the flags chose.
int RunCommand(Commands& c, const MasterHooks& hooks) {
  // One logging set-up for every command (a bad level is an input error).
  try {
    SetUpLogging(c.log_level);
  } catch (const std::exception& e) {
    std::cerr << "molecube-master: " << e.what() << "\n";
    return kMasterBadInput;
  }
  if (c.keygen_command->parsed())
    return RunKeygen(c.key_prefix);
  if (c.report_command->parsed()) {
    if (!c.campaign_dir.empty())
      return RunCampaignReport(c.campaign_dir, c.report.out_dir, c.report.plot);
    if (c.report.run_dir.empty()) {
      std::cerr << "molecube-master report: --run-dir (or --campaign) is required; see --help\n";
      return kMasterBadInput;
    }
    return RunReport(c.report);
  }
  if (c.serve_command->parsed())
    return RunServe(c.serve);
  c.options.log_level = c.log_level;
  if (c.campaign_command->parsed()) {
    c.campaign.master = c.options;
    return RunCampaign(c.campaign);
  }
  if (c.options.run_dir.empty()) {
    std::cerr << "molecube-master: --run-dir is required; see --help\n";
    return kMasterBadInput;
  }
  if (c.options.config_path.empty() && !c.options.resume) {
    std::cerr << "molecube-master: --config is required (unless --resume); see --help\n";
    return kMasterBadInput;
  }
  c.options.log_level = c.log_level;
  c.options.hooks = hooks;
  return RunMaster(c.options);
}

}  // namespace

int MasterMain(int argc, char** argv, const MasterHooks& hooks) {
  CLI::App app{
      "molecube-master: evolves molecube creatures and their motion with a genetic algorithm.\n"
      "Reads an experiment (protobuf text, see experiments/), binds an endpoint, starts\n"
      "--workers local molecube-worker processes, and accepts remote ones that connect to\n"
      "--bind. Writes RUN_DIR/summary.json at the end; RUN_DIR/master.endpoint names the\n"
      "endpoint workers connect to. Ctrl-C stops the run and every local worker (exit 130).\n"
      "Example: molecube-master --config experiments/quick.pbtxt --run-dir runs/quick\n"
      "Exit codes: 0 done; 1 could not run (bind, spawn, disk) or a report's plot failed;\n"
      "2 bad input (a config file, a flag, a run dir); 130 stopped by Ctrl-C or SIGTERM."};
  Commands commands;
  commands.options.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  AddRunOptions(app, &commands);
  AddReportCommand(app, &commands);
  AddServeCommand(app, &commands);
  AddCampaignCommand(app, &commands);
  AddKeygenCommand(app, &commands);
  if (const std::optional<int> exit = ParseFlags(app, argc, argv))
    return *exit;
  return RunCommand(commands, hooks);
}

}  // namespace molecube
