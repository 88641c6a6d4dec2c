// The search-algorithm seam: the experiment's `algorithm` names the loop
// that breeds and keeps creatures, and every loop uses the same operators
// (operators.h, generation.h MakeChild), the same evaluator (a
// run's queue to the worker pool), the same checkpoint hook and resume. A kind registers its
// name, its settings (a struct with the schema's defaults, their range
// check and codec) and its runtime from one file under
// master/evolution/algorithms/:
// - GENERATIONAL: the paper's GA (evolution.h, RunEvolution);
// - MAP_ELITES: quality diversity over body descriptors (map_elites.h);
// Callers (the run, the campaign, the summary, the reports) hold an
// AlgorithmChoice and ask its SearchAlgorithm; none asks which one runs.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "master/evolution/algorithm_choice.h"
#include "master/evolution/evolution.h"

namespace google::protobuf {
class Message;
}

namespace molecube {

class SearchAlgorithm {
 public:
  virtual ~SearchAlgorithm() = default;
  // Runs from generation 0, or on from options.resume_from, until the
  // experiment's stop criteria (or on_generation) end it.
  virtual EvolutionOutcome Run(const ExperimentConfig& config, Evaluator& evaluator,
                               EvolutionOptions options) const = 0;
  // What Run returned, for a run that already ended after `last`, with its
  // stored generations (load_generation) at hand: a resume of a finished
  // run writes its summary from it. Default: the last generation as ranked.
  virtual EvolutionOutcome Ended(const ExperimentConfig& config, Population last_ranked,
                                 const GenerationStats& last, StopReason reason,
                                 const std::function<Population(int)>& load_generation) const;
  // Creatures evaluated in each generation after the first, its new ones:
  // what a campaign counts as the work left.
  virtual int FreshPerGeneration(const ExperimentConfig& config) const = 0;
  // A line for the log when the run starts, "" for none.
  virtual std::string Describe(const ExperimentConfig&) const { return ""; }
};

// What a search-algorithm kind registers (RegisterAlgorithmKind).
struct AlgorithmKind {
  // As the experiment names it (algorithm): "MAP_ELITES". Its settings, if
  // any, are the ExperimentConfig field of this name in lower case.
  std::string name;
  const SearchAlgorithm* algorithm = nullptr;
  AlgorithmChoice (*defaults)() = nullptr;
  // "" when the settings are in range for this experiment, else the first
  // field that is not, by name. Null: nothing to check.
  std::string (*error)(const ExperimentConfig& config) = nullptr;
  // The settings from their message and into it; null without settings.
  AlgorithmChoice (*from_proto)(const google::protobuf::Message& settings) = nullptr;
  void (*to_proto)(const AlgorithmChoice& algorithm, google::protobuf::Message* settings) = nullptr;
};

// Adds a kind; returns true, for a registrar at namespace scope in a file
// under master/evolution/algorithms/, which is linked whole
// (master/evolution/CMakeLists.txt). Not thread-safe: before main.
bool RegisterAlgorithmKind(const AlgorithmKind& kind);
const AlgorithmKind* FindAlgorithmKind(std::string_view name);
// Every registered kind's name, sorted.
std::vector<std::string> AlgorithmKindNames();

// The kind of this name with its defaults; an unregistered name gives a
// choice of that name with no settings, which AlgorithmError refuses.
AlgorithmChoice AlgorithmOfName(std::string_view name);
// "" when the experiment's algorithm is registered and its settings are in
// range, else why not, naming the field.
std::string AlgorithmError(const ExperimentConfig& config);
// The experiment's algorithm. Precondition: registered (the config's
// checks refuse any other).
const SearchAlgorithm& AlgorithmOf(const ExperimentConfig& config);

// Runs the experiment's algorithm.
inline EvolutionOutcome RunSearch(const ExperimentConfig& config, Evaluator& evaluator,
                                  EvolutionOptions options) {
  return AlgorithmOf(config).Run(config, evaluator, std::move(options));
}

}  // namespace molecube
