#include "worker/sim/stage_track.h"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "common/check.h"

namespace molecube::sim {

StageTrack::StageTrack(std::vector<StageSpec> stages) : stages_(std::move(stages)) {
  MOLECUBE_CHECK(!stages_.empty(), "a task of stages has at least one");
}

void StageTrack::Observe(double progress, bool ended) {
  if (open()) {
    open_measure_ = progress;
    return;
  }
  share_ = std::max(share_, std::clamp(progress, 0.0, 1.0));
  if (ended) {
    ++current_;
    share_ = 0.0;
  }
}

double StageTrack::Fitness(double open_measure) const {
  const double progress = open() ? open_measure : share_;
  const double current = stage().weight * progress;
  if (current_ == 0)
    return current;  // a one-stage task: its own fitness, to the bit, for weight 1
  double completed = 0.0;
  for (int s = 0; s < current_; ++s)
    completed += stages_[static_cast<size_t>(s)].weight;
  return completed + current;
}

std::string StageTrack::Describe() const {
  const std::string which =
      fmt::format("stage {} of {}, {}", current_ + 1, stages_.size(), stage().kind);
  if (open())
    return fmt::format("{}: {:+.2f}", which, open_measure_);
  return fmt::format("{}: {:.0f}%", which, 100 * share_);
}

std::vector<Metric> StageTrack::Metrics(double open_measure) const {
  return {{"stages_completed", static_cast<double>(current_)},
          {"stage_progress", open() ? open_measure : share_}};
}

}  // namespace molecube::sim
