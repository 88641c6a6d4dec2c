// `molecube-master campaign`: every (config, seed) pair as an ordinary run
// in CAMPAIGN_DIR/<config>-seed-<S>/ (the run a solo `molecube-master
// --config F --seed S` would make: the same genomes, fitness, parents and
// digest), all sharing one worker pool. Up to
// --parallel-runs runs evolve at once, each on its own thread, so one run's
// tasks keep the workers busy while another waits at its generation
// barrier, breeds or checkpoints. The campaign's definition (the config
// files, copied into CAMPAIGN_DIR/configs/, the seeds and the overrides) is
// in CAMPAIGN_DIR/campaign.json, so `--resume` continues a killed campaign:
// finished runs are left alone, the others resume from their last
// checkpoint, the rest start. docs/campaigns.md.
#pragma once

#include <string>
#include <vector>

#include "master/experiment.h"

namespace molecube {

struct CampaignOptions {
  std::vector<std::string> config_paths;  // with resume: optional, and then as stored
  int seeds = 0;                          // seeds 1..seeds of each config
  int parallel_runs = 4;                  // runs evolving at once
  // The campaign's dir in run_dir; workers, bind, the overrides
  // (generations, population), CURVE, heartbeats, http and resume as for
  // one run, applied to every run.
  MasterOptions master;
};

int RunCampaign(const CampaignOptions& options);

// A run's folder name in a campaign: "<config file stem>-seed-<seed>".
std::string CampaignRunName(const std::string& config_name, uint64_t seed);

}  // namespace molecube
