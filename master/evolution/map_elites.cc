#include "master/evolution/map_elites.h"

#include <chrono>
#include <map>

#include "common/check.h"
#include "master/evolution/generation.h"
#include "master/evolution/selection.h"
#include "master/evolution/statistics.h"
#include "master/evolution/verify_picked.h"

namespace molecube {

namespace {

// The batch's members that would hold a cell once the batch is offered:
// each cell's best OK member, where it ranks above the cell's elite. Only
// these can change the archive (it keeps the best offer, whatever the order).
std::vector<Individual*> Entrants(Population& batch, const Archive& archive) {
  std::map<size_t, Individual*> best;  // by cell
  for (Individual& i : batch.individuals) {
    if (i.result->status != EvalStatus::kOk)
      continue;
    Individual*& cell_best = best[archive.CellOf(i.genome)];
    if (!cell_best || RanksAbove(i, *cell_best))
      cell_best = &i;
  }
  std::vector<Individual*> entrants;
  for (const auto& [cell, i] : best) {
    if (archive.WouldTake(*i))
      entrants.push_back(i);
  }
  return entrants;
}

// Evaluates and ranks the batch; with `verify`, every result that would
// enter the archive is verified first, until the entrants are all verified
// (a lie found out may let another member of its cell in).
GenerationStats CompleteBatch(Population* batch, const Archive& archive,
                              const ExperimentConfig& config, Evaluator& evaluator, bool verify) {
  const GenerationStats stats = CompleteGeneration(batch, config, evaluator);
  if (!verify)
    return stats;
  VerifyPicked(batch, evaluator, [&archive](Population& b) {
    return Entrants(b, archive);
  });
  return ComputeStats(*batch, config);
}

}  // namespace

Population NextBatch(const Archive& archive, const ExperimentConfig& config, int generation) {
  const std::vector<size_t> occupied = archive.Occupied();
  if (occupied.empty())
    return RandomPopulation(config, generation);
  Rng rng = Rng::ForStream(config.seed, static_cast<uint64_t>(generation));
  const OperatorContext ctx = OperatorContextOf(config);
  const int last = static_cast<int>(occupied.size()) - 1;
  Population batch;
  batch.generation = generation;
  for (int slot = 0; slot < config.population_size; ++slot) {
    const OperatorKind op = DrawOperator(config, rng);
    const size_t a = occupied[static_cast<size_t>(rng.UniformInt(0, last))];
    const Individual* donor = nullptr;
    if (IsCrossover(op)) {
      // Another elite when there is one.
      size_t b = occupied[static_cast<size_t>(rng.UniformInt(0, last))];
      for (int attempt = 0; b == a && last > 0 && attempt < config.operator_attempts; ++attempt) {
        b = occupied[static_cast<size_t>(rng.UniformInt(0, last))];
      }
      donor = &*archive.elite(b);
    }
    batch.individuals.push_back(
        MakeChild(op, *archive.elite(a), donor, ctx, MakeId(generation, slot), generation, rng));
  }
  return batch;
}

Archive ReplayArchive(const ExperimentConfig& config, int last,
                      const std::function<Population(int generation)>& load_batch) {
  Archive archive(config.algorithm.Get<MapElitesConfig>().axes);
  for (int g = 0; g <= last; ++g) {
    for (const Individual& i : load_batch(g).individuals)
      archive.Offer(i);
  }
  return archive;
}

ArchiveFigures FiguresOf(const Archive& archive, const ExperimentConfig& config) {
  ArchiveFigures f;
  f.cells = archive.cell_count();
  f.occupied = archive.Occupied().size();
  f.coverage = archive.Coverage();
  f.qd_offset = config.algorithm.Get<MapElitesConfig>().qd_offset;
  f.qd_score = archive.QdScore(f.qd_offset);
  f.digest = archive.Digest();
  return f;
}

Population RankedElites(const Archive& archive, int generation) {
  Population elites;
  elites.generation = generation;
  for (size_t cell : archive.Occupied())
    elites.individuals.push_back(*archive.elite(cell));
  RankPopulation(&elites);
  return elites;
}

EvolutionOutcome RunMapElites(const ExperimentConfig& config, Evaluator& evaluator,
                              EvolutionOptions options) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return options.elapsed_before_s +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  Archive archive(config.algorithm.Get<MapElitesConfig>().axes);
  Population batch;
  if (options.resume_from) {
    MOLECUBE_CHECK(static_cast<bool>(options.load_generation),
                   "a MAP-Elites resume needs the stored batches");
    archive = ReplayArchive(config, options.resume_from->generation, options.load_generation);
    batch = NextBatch(archive, config, options.resume_from->generation + 1);
  } else {
    batch = InitialPopulation(config);
  }
  EvolutionOutcome outcome;
  while (true) {
    outcome.last = CompleteBatch(&batch, archive, config, evaluator, options.verify_kept);
    for (const Individual& i : batch.individuals)
      archive.Offer(i);
    outcome.reason = AfterGeneration(config, batch, outcome.last, elapsed(), options);
    if (outcome.reason != StopReason::kNotYet)
      break;
    batch = NextBatch(archive, config, batch.generation + 1);
  }
  // Nothing OK ever: the last batch stands for the run.
  outcome.final_ranked =
      archive.Occupied().empty() ? std::move(batch) : RankedElites(archive, batch.generation);
  outcome.archive = FiguresOf(archive, config);
  return outcome;
}

}  // namespace molecube
