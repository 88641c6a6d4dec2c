// The score of a task made of stages (common/stage_spec.h, docs/tasks.md,
// "Stages"), stage by stage through the motion phase. The task measures
// the stage it is in after each motion step and says whether its condition
// holds; the track keeps the best progress of that stage and moves on to
// the next when it ends, at most one stage per step, so no stage is ever
// skipped. Each task measures a stage from where things stood when it
// began, so that its progress starts at 0 and the fitness is continuous
// there. Pure logic: the task owns the world.
#pragma once

#include <string>
#include <vector>

#include "common/evaluation.h"
#include "common/stage_spec.h"

namespace molecube::sim {

class StageTrack {
 public:
  // Precondition: at least one stage (StagesError passed).
  explicit StageTrack(std::vector<StageSpec> stages);

  // The stage the creature is in (0-based), and whether it is the last,
  // the open one.
  int current() const { return current_; }
  bool open() const { return current_ + 1 == static_cast<int>(stages_.size()); }
  const StageSpec& stage() const { return stages_[static_cast<size_t>(current_)]; }

  // After a motion step, the current stage's progress: for a closed stage
  // its share in [0, 1] (clamped), and whether its condition ends it; for
  // the open stage its measure (module units, any sign), `ended` unused.
  void Observe(double progress, bool ended);

  // The completed stages' weights plus the current one's weight times its
  // progress: its best share for a closed stage, or for the open stage
  // `open_measure`, its measure at the end (what its task's fitness is).
  double Fitness(double open_measure) const;
  // For the viewer's overlay: "stage 2 of 3, PUSH_BOX: +0.42" (the open
  // stage's last measure), or "stage 1 of 3, REACH_BOX: 35%".
  std::string Describe() const;

  // stages_completed, stage_progress (the current one's share, or the open
  // one's measure).
  std::vector<Metric> Metrics(double open_measure) const;

 private:
  std::vector<StageSpec> stages_;
  int current_ = 0;
  double share_ = 0.0;         // the closed current stage's best share
  double open_measure_ = 0.0;  // the open stage's last measure
};

}  // namespace molecube::sim
