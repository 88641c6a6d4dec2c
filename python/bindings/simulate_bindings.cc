// molecube.simulate, molecube.evaluate_many and molecube.Creature: the
// simulator the workers run (worker/sim/simulator.h), called in this
// process. The GIL is released while a simulation runs, so Python threads
// and evaluate_many's C++ threads simulate in parallel.
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "python/bindings/bindings.h"
#include "python/bindings/record.h"
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "common/evaluation.h"
#include "common/genome.h"
#include "common/genome_file.h"
#include "common/input_error.h"
#include "common/sim_config.h"
#include "common/trials.h"
#include "worker/sim/simulator.h"

namespace py = pybind11;

namespace molecube::python {

namespace {

// A trial asked for must be one of the config's.
void CheckTrial(const SimConfig& config, std::optional<int> trial) {
  if (trial && (*trial < 0 || *trial >= config.trials.count)) {
    throw InputError(fmt::format("simulate: trial = {} is outside 0..{} (the sim config's trials)",
                                 *trial, config.trials.count - 1));
  }
}

// One evaluation as molecube-sim makes it: every trial and their aggregate,
// or the one trial asked for.
EvaluationResult Simulate(const Genome& genome, const SimConfig& config, std::optional<int> trial) {
  CheckTrial(config, trial);
  py::gil_scoped_release unlocked;
  return trial ? sim::Evaluate(genome, config, *trial) : sim::EvaluateTrials(genome, config);
}

template <typename T>
py::array_t<T> Array(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  py::array_t<T> array(shape);
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

// simulate(record=True): the evaluation, with the nominal trial (or the one
// asked for) recorded; the trajectory as a dict of numpy arrays.
py::tuple SimulateRecorded(const Genome& genome, const SimConfig& config,
                           std::optional<int> trial) {
  CheckTrial(config, trial);
  Trajectory t;
  EvaluationResult result;
  {
    py::gil_scoped_release unlocked;
    if (trial) {
      result = RecordTrial(genome, config, *trial, &t);
    } else {
      std::vector<EvaluationResult> trials;
      for (int k = 0; k < config.trials.count; ++k)
        trials.push_back(k == 0 ? RecordTrial(genome, config, 0, &t)
                                : sim::Evaluate(genome, config, k));
      result = AggregateTrials(std::move(trials), config.trials);
    }
  }
  const auto ticks = static_cast<py::ssize_t>(t.time_s.size());
  const py::ssize_t g = t.groups, j = t.joints;
  py::dict arrays;
  arrays["time_s"] = Array(t.time_s, {ticks});
  arrays["com"] = Array(t.com, {ticks, 3});
  arrays["group_positions"] = Array(t.positions, {ticks, g, 3});
  arrays["group_quaternions"] = Array(t.quaternions, {ticks, g, 4});
  arrays["joint_angles"] = Array(t.joint_angles, {ticks, j});
  arrays["joint_velocities"] = Array(t.joint_velocities, {ticks, j});
  arrays["commands"] = Array(t.commands, {ticks, j});
  arrays["latches"] = Array(t.latches, {ticks, j});
  arrays["ground_contacts"] = Array(t.ground_contacts, {ticks, g});
  return py::make_tuple(result, arrays);
}

std::vector<EvaluationResult> EvaluateMany(const std::vector<Genome>& genomes,
                                           const SimConfig& config, std::optional<int> threads) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int count = threads.value_or(hardware);
  if (count < 1)
    throw InputError(fmt::format("evaluate_many: threads = {} is not at least 1", count));
  std::vector<EvaluationResult> results(genomes.size());
  py::gil_scoped_release unlocked;
  // Each evaluation owns its world: the results do not depend on which
  // thread took which genome.
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < genomes.size(); i = next++)
      results[i] = sim::EvaluateTrials(genomes[i], config);
  };
  std::vector<std::thread> pool;
  const size_t spawned = std::min(static_cast<size_t>(count), genomes.size());
  for (size_t t = 1; t < spawned; ++t)
    pool.emplace_back(work);
  work();
  for (std::thread& thread : pool)
    thread.join();
  return results;
}

py::dict MetricsDict(const EvaluationResult& r) {
  py::dict metrics;
  for (const Metric& metric : r.metrics)
    metrics[py::str(metric.name)] = metric.value;
  return metrics;
}

py::object WeldsList(const EvaluationResult& r) {
  return py::module_::import("json").attr("loads")(WeldsJson(r.welds).dump());
}

}  // namespace

void BindSimulate(py::module_& m) {
  py::class_<EvaluationResult>(m, "Result", py::dynamic_attr(),
                               "An evaluation: the fitness (the aggregate over the trials, or "
                               "the one trial's), its status and reason, the task's metrics, "
                               "and each trial's own result.")
      .def_readonly("fitness", &EvaluationResult::fitness)
      .def_property_readonly("status",
                             [](const EvaluationResult& r) {
                               return StatusName(r.status);
                             })
      .def_readonly("reason", &EvaluationResult::reason)
      .def_readonly("steps", &EvaluationResult::steps)
      .def_readonly("wall_ms", &EvaluationResult::wall_ms,
                    "Wall time (ms), the one figure that is not deterministic.")
      .def_property_readonly("metrics", &MetricsDict)
      .def_property_readonly("trials",
                             [](const EvaluationResult& r) {
                               return r.trials;
                             })
      .def_property_readonly("welds", &WeldsList,
                             "With connectors: every capture, release and break "
                             "(docs/reconfiguration.md), as molecube-sim --json gives them.")
      .def("__repr__", [](const EvaluationResult& r) {
        return fmt::format("<molecube.Result {} fitness {}{}>", StatusName(r.status), r.fitness,
                           r.trials.empty() ? "" : fmt::format(" ({} trials)", r.trials.size()));
      });

  py::class_<CreatureFile>(m, "Creature",
                           "A creature file (report's best.pbtxt, a run's exported creature) "
                           "or a genome file: the genome, and the sim config and fitness it "
                           "was stored with when the file has them.")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            RequireFile(path);
            return LoadCreatureFile(path.string(), SimConfig{}.max_modules);
          },
          py::arg("path"))
      .def_readonly("genome", &CreatureFile::genome)
      .def_readonly("sim_config", &CreatureFile::sim_config, "None when the file has none.")
      .def_readonly("fitness", &CreatureFile::fitness, "The stored fitness, or None.")
      .def_readonly("trial_fitness", &CreatureFile::trial_fitness)
      .def_readonly("physics_version", &CreatureFile::physics_version,
                    "The physics version its fitness was computed under.");

  m.def("_simulate", &Simulate, py::arg("genome"), py::arg("sim_config"),
        py::arg("trial") = py::none());
  m.def("_simulate_recorded", &SimulateRecorded, py::arg("genome"), py::arg("sim_config"),
        py::arg("trial") = py::none());
  m.def("_evaluate_many", &EvaluateMany, py::arg("genomes"), py::arg("sim_config"),
        py::arg("threads") = py::none());
}

}  // namespace molecube::python
