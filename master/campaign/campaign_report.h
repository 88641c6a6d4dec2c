// `molecube-master report --campaign D`: statistics across the seeds of
// every configuration of a campaign's dir (run dirs named
// CONFIG-seed-S, each an ordinary run). Writes D/campaign.csv (per
// configuration and generation, over the seeds: mean, median and 95%
// confidence interval of the best and of the median fitness),
// D/campaign.png and .svg (the best's mean with its band, one colour per
// configuration, drawn by gnuplot), and prints at the last generation
// every run reached a comparison of the configurations: Mann-Whitney U,
// its p-value (Holm-adjusted when more than two are compared) and the
// Vargha-Delaney A12 (seed_statistics.h).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace molecube {

struct CampaignRun {
  std::string config;  // the dir name's part before "-seed-", else the experiment's name
  std::string run_dir;
  uint64_t seed = 0;
  std::vector<double> best, median;  // per completed generation
};

// The run dirs directly in `dir`, grouped by configuration (in name order),
// each group by seed. Throws InputError when there is none.
std::map<std::string, std::vector<CampaignRun>> LoadCampaign(const std::string& dir);

// Writes campaign.csv and the figure into out_dir ("" for the campaign's dir).
// Exit code: 0, 1 (the figure could not be drawn), 2 (not a campaign's dir,
// or out_dir cannot be written).
int RunCampaignReport(const std::string& dir, const std::string& out_dir, bool plot);

}  // namespace molecube
