#include "master/dispatch/physics_check.h"

#include <algorithm>
#include <bit>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/proto_codec.h"
#include "common/random_creature.h"
#include "common/rng.h"

namespace molecube {

namespace {

// Fixed for ever: changing them changes every run's calibration set (runs
// keep theirs in run.db, so a resumed run is not affected).
constexpr uint64_t kCalibrationSeed = 0x6d6f6c6563756265;  // "molecube"
constexpr int kCalibrationSizes[] = {3, 5, 8};

std::string Figure(double v) {
  return fmt::format("{:a} ({})", v, v);
}

void CompareFigure(const char* name, double here, double there, std::vector<std::string>* out) {
  if (std::bit_cast<uint64_t>(here) != std::bit_cast<uint64_t>(there)) {
    out->push_back(
        fmt::format("{} {} here, {} in the reference", name, Figure(here), Figure(there)));
  }
}

}  // namespace

std::vector<CalibrationItem> CalibrationSet(const SimConfig& sim) {
  Rng rng(kCalibrationSeed);
  RandomCreatureOptions options;
  options.limits = sim.Limits();
  options.controller = sim.controller;
  options.passive_fraction = 0.2;
  std::vector<CalibrationItem> items;
  for (int size : kCalibrationSizes) {
    Genome genome = RandomCreature(std::min(size, sim.max_modules), options, rng);
    items.push_back({genome, 0});
    if (sim.trials.count > 1)
      items.push_back({std::move(genome), sim.trials.count - 1});
  }
  return items;
}

std::string PhysicsDifference(const PhysicsReference& reference,
                              std::span<const EvaluationResult> got) {
  if (got.size() != reference.results.size()) {
    return fmt::format("{} calibration results for {} in the reference", got.size(),
                       reference.results.size());
  }
  std::vector<std::string> lines;
  for (size_t i = 0; i < got.size(); ++i) {
    const EvaluationResult& here = got[i];
    const EvaluationResult& there = reference.results[i];
    if (here.SameOutcome(there))
      continue;
    std::vector<std::string> figures;
    CompareFigure("fitness", here.fitness, there.fitness, &figures);
    for (const Metric& m : here.metrics) {
      if (const double* theirs = there.FindMetric(m.name))
        CompareFigure(m.name.c_str(), m.value, *theirs, &figures);
      else
        figures.push_back(fmt::format("metric {} here, not in the reference", m.name));
    }
    for (const Metric& m : there.metrics) {
      if (here.FindMetric(m.name) == nullptr)
        figures.push_back(fmt::format("metric {} in the reference, not here", m.name));
    }
    if (here.status != there.status || here.reason != there.reason) {
      figures.push_back(fmt::format("status {} '{}' here, {} '{}' in the reference",
                                    StatusName(here.status), here.reason, StatusName(there.status),
                                    there.reason));
    }
    if (here.steps != there.steps) {
      figures.push_back(fmt::format("{} steps here, {} in the reference", here.steps, there.steps));
    }
    lines.push_back(fmt::format("calibration item {} ({} modules, trial {}): {}", i,
                                reference.items[i].genome.modules.size(), reference.items[i].trial,
                                fmt::join(figures, "; ")));
  }
  return fmt::format("{}", fmt::join(lines, "\n"));
}

PhysicsCheck::PhysicsCheck(const SimConfig& sim) {
  SetItems(CalibrationSet(sim));
}

void PhysicsCheck::SetItems(std::vector<CalibrationItem> items) {
  items_ = std::move(items);
  genomes_.clear();
  for (const CalibrationItem& item : items_)
    genomes_.push_back(GenomeToProto(item.genome));
}

void PhysicsCheck::set_reference(PhysicsReference reference) {
  SetItems(reference.items);
  reference_ = std::move(reference);
}

void PhysicsCheck::AddTasks(v1::TaskBatch* batch, uint64_t first_id) const {
  for (size_t i = 0; i < items_.size(); ++i) {
    v1::Task* task = batch->add_tasks();
    task->set_task_id(first_id + i);
    task->set_attempt(1);
    *task->mutable_genome() = genomes_[i];
    task->set_trial(static_cast<uint32_t>(items_[i].trial));
  }
}

PhysicsCheck::Judgement PhysicsCheck::Judge(const std::vector<EvaluationResult>& results) {
  if (!reference_) {
    reference_ = PhysicsReference{items_, results};
    return {Verdict::kReference, ""};
  }
  std::string difference = PhysicsDifference(*reference_, results);
  if (difference.empty())
    return {Verdict::kSame, ""};
  return {Verdict::kOther, std::move(difference)};
}

}  // namespace molecube
