// --verify-elites, as pure logic: each trial of each genome is simulated
// again on a worker other than the ones that gave it so far, round after
// round, until two workers agree on its outcome (bit for bit); every worker
// whose result disagrees with the agreed one gets a strike. A trial no two
// of kMaxOpinions workers agree on makes its genome UNSTABLE. The run queue
// runs each round's requests as a batch; nothing here knows of workers
// beyond their ids.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/trial_spec.h"

namespace molecube {

// The agreed outcome of some opinions on one simulation: the first of two
// that have the same outcome, or none; and the indices of the opinions
// that disagree with it.
struct Verdict {
  std::optional<EvaluationResult> agreed;
  std::vector<size_t> dissenters;
};
Verdict Arbitrate(std::span<const EvaluationResult> opinions);

class Verification {
 public:
  static constexpr int kMaxOpinions = 5;

  // `first`: the results to verify, one per genome (with its trials, or a
  // single trial's result alone).
  Verification(std::span<const Genome> genomes, std::span<const EvaluationResult> first);

  struct Request {
    size_t genome;
    int trial;
    std::vector<std::string> excluded;  // worker ids that already gave an opinion
  };
  // The simulations of the next round: every trial not agreed on yet; none
  // when all are agreed or each has had kMaxOpinions opinions.
  std::vector<Request> NextRound();
  struct Strike {
    std::string worker_id;
    std::string detail;
  };
  // The results of NextRound's requests, in their order; returns the
  // strikes they settle.
  std::vector<Strike> Record(std::span<const EvaluationResult> again);
  // One result per genome: the aggregate of its agreed trials, or UNSTABLE
  // naming the trial no two workers agree on.
  std::vector<EvaluationResult> Results(const TrialSpec& trials) const;

 private:
  struct Item {
    size_t genome;
    int trial;
    std::vector<EvaluationResult> opinions;
    std::optional<EvaluationResult> agreed;
  };
  std::span<const Genome> genomes_;
  std::vector<Item> items_;
  std::vector<size_t> open_;  // the items of the round in flight
  int rounds_ = 0;
};

}  // namespace molecube
