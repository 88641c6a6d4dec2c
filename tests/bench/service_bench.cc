// Service benchmarks, printed as tables (docs/performance.md records them):
//  1. efficiency: evaluations/s of the whole service (master + one local
//     worker process per core) over evaluations/s of the simulator alone in
//     as many threads, on the same genomes, measured in one run;
//  2. dispatch capacity: tasks/s with synthetic workers of 0 ms, and the
//     busy share of 200 synthetic workers of 50 ms, population 10,000;
//  3. the generation barrier: busy share of 2, 50 and 200 synthetic workers
//     of 50 ms at the paper's 768 new creatures per generation;
//  4. the scheduler alone with 100,000 queued tasks and 200 workers: the
//     cost of a dispatch decision at the head of the batch and at its tail
//     (second attempts), against 1,000 tasks: it must not grow with the queue;
//  6. the master's own cost per new individual at population 50,000: a
//     whole run (RunSession, as molecube-master has it: breeding, dispatch,
//     checkpoints into run.db) on 4 synthetic workers of 0 ms, as the CPU
//     time of the evolution thread (the generation's critical path) and of
//     the whole master process (the checkpoint's thread and ZeroMQ's too).
// Not a test: run build/tests/bench/service_bench [--skip-physics]
// [--scheduler-only] [--master-only].
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <set>
#include <thread>

#include <spdlog/spdlog.h>
#include <time.h>
#include <unistd.h>

#include "common/random_creature.h"
#include "master/dispatch/run_queue.h"
#include "master/dispatch/scheduler.h"
#include "master/dispatch/worker_pool.h"
#include "master/dispatch/zmq_transport.h"
#include "master/evolution/search.h"
#include "master/run_session.h"
#include "worker/sim/simulator.h"

namespace molecube {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<Genome> Creatures(int count, int min_modules, int max_modules, uint64_t seed) {
  RandomCreatureOptions options;
  options.limits = {min_modules, max_modules, 4};
  Rng rng(seed);
  std::vector<Genome> genomes;
  for (int i = 0; i < count; ++i)
    genomes.push_back(RandomCreature(options, rng));
  return genomes;
}

double SimulateAlone(const std::vector<Genome>& genomes, int threads) {
  const SimConfig config;
  std::atomic<size_t> next{0};
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (size_t i; (i = next++) < genomes.size();)
        (void)sim::Evaluate(genomes[i], config);
    });
  }
  for (std::thread& t : pool)
    t.join();
  return Since(start);
}

std::string Endpoint(const char* name) {
  return fmt::format("ipc:///tmp/molecube-bench-{}-{}.ipc", name, getpid());
}

DispatchOptions Options(const char* name) {
  DispatchOptions options;
  options.run_id = name;
  return options;
}

struct Service {
  Service(const char* name, int workers, int threads, std::vector<std::string> extra)
      : pool(Options(name), SimConfig{}, std::make_unique<ZmqTransport>(Endpoint(name)), clock),
        queue(pool, 0, SimConfig{}.trials) {
    LocalWorkerSpec spec;
    spec.executable = MOLECUBE_BIN_DIR "/molecube-worker";
    spec.threads = threads;
    spec.log_level = "warn";
    spec.extra_arguments = std::move(extra);
    pool.StartLocalWorkers(workers, spec);
    // Warm up: every worker connected before anything is timed.
    const std::vector<Genome> warm = Creatures(workers, 1, 2, 99);
    while (pool.workers() < workers)
      Evaluate(warm);
  }
  ~Service() { pool.Shutdown("benchmark over"); }
  void Evaluate(const std::vector<Genome>& genomes) {
    ServeWhile(pool, [&] {
      (void)queue.Evaluate(genomes);
    });
  }
  double Time(const std::vector<Genome>& genomes) {
    const auto start = Clock::now();
    Evaluate(genomes);
    return Since(start);
  }
  const SteadyClock clock;  // before the pool, which holds it
  WorkerPool pool;
  RunQueue queue;
};

void Efficiency(int cores) {
  std::printf(
      "\n1. Service efficiency, %d cores, 128 random creatures of 8-16 modules, 5 s + 15 s\n",
      cores);
  std::printf("| round | simulator alone (s) | service (s) | efficiency |\n|---|---|---|---|\n");
  const std::vector<Genome> genomes = Creatures(128, 8, 16, 2026);
  Service service("efficiency", cores, 1, {});
  double alone_sum = 0, service_sum = 0;
  for (int round = 1; round <= 2; ++round) {
    const double alone = SimulateAlone(genomes, cores);
    const double served = service.Time(genomes);
    alone_sum += alone;
    service_sum += served;
    std::printf("| %d | %.2f | %.2f | %.3f |\n", round, alone, served, alone / served);
  }
  std::printf("| all | %.2f | %.2f | **%.3f** |\n", alone_sum, service_sum,
              alone_sum / service_sum);
}

void Capacity() {
  std::printf("\n2. Dispatch capacity, population 10,000 (one batch of 10,000 tasks)\n");
  std::printf(
      "| synthetic workers | task time | wall (s) | tasks/s | busy share "
      "|\n|---|---|---|---|---|\n");
  const std::vector<Genome> genomes = Creatures(10000, 8, 30, 7);
  {
    Service service("capacity0", 8, 1, {"--synthetic-ms", "0", "--capacity", "64"});
    const double t = service.Time(genomes);
    std::printf("| 8 (capacity 64) | 0 ms | %.2f | **%.0f** | - |\n", t, genomes.size() / t);
  }
  {
    Service service("capacity50", 200, 1, {"--synthetic-ms", "50"});
    const double t = service.Time(genomes);
    const double ideal = genomes.size() * 0.050 / 200;
    std::printf("| 200 | 50 ms | %.2f | %.0f | **%.1f%%** |\n", t, genomes.size() / t,
                100 * ideal / t);
  }
}

void Barrier() {
  std::printf("\n3. Generation barrier: 768 new creatures (the paper's 1024 minus 256 kept)\n");
  std::printf(
      "| synthetic workers | task time | wall (s) | ideal (s) | busy share "
      "|\n|---|---|---|---|---|\n");
  const std::vector<Genome> genomes = Creatures(768, 8, 30, 8);
  for (int workers : {2, 50, 200}) {
    Service service("barrier", workers, 1, {"--synthetic-ms", "50"});
    double total = 0;
    for (int g = 0; g < 3; ++g)
      total += service.Time(genomes);
    const double wall = total / 3;
    const double ideal = genomes.size() * 0.050 / workers;
    std::printf("| %d | 50 ms | %.3f | %.3f | %.1f%% |\n", workers, wall, ideal,
                100 * ideal / wall);
  }
}

// One batch through the scheduler alone, 200 workers of capacity 2: tasks
// dispatched and answered until the queue is empty (the head: each decision
// takes the next queued task), then the last 400 left in flight while idle
// workers ask (the tail: each decision searches for a second attempt).
// Microseconds per decision.
std::pair<double, double> SchedulerDecisions(int tasks) {
  Scheduler s;
  s.Add(1, tasks);
  constexpr int kWorkers = 200;
  std::vector<WorkerKey> keys;
  for (int w = 0; w < kWorkers; ++w) {
    keys.push_back(fmt::format("w{}", w));
    s.AddWorker(keys.back(), 2, fmt::format("id{}", w));
    s.Grant(keys.back(), 2);
  }
  SteadyTime now{};
  int dispatched = 0;
  std::vector<Scheduler::Assignment> assignments;
  const auto head = Clock::now();
  while (dispatched < tasks) {
    now += std::chrono::milliseconds(1);
    assignments = s.Assign(now);
    for (const Scheduler::Assignment& a : assignments)
      dispatched += static_cast<int>(a.tasks.size());
    if (dispatched >= tasks)
      break;  // the last ones stay in flight
    for (const Scheduler::Assignment& a : assignments) {
      for (const auto& [task, attempt] : a.tasks)
        (void)s.OnResult(a.worker, task, attempt, now);
    }
  }
  const double head_us = Since(head) * 1e6 / dispatched;
  // The tail: half the workers finish theirs and go idle; each idle worker's
  // ask is a search for a second attempt of a straggler, round after round
  // (each round's second attempts answered, freeing their workers again).
  const std::set<WorkerKey> finishing(keys.begin(), keys.begin() + kWorkers / 2);
  for (const Scheduler::Assignment& a : assignments) {
    if (finishing.contains(a.worker)) {
      for (const auto& [task, attempt] : a.tasks)
        (void)s.OnResult(a.worker, task, attempt, now);
    }
  }
  int speculative = 0;
  double tail_seconds = 0;
  for (;;) {
    now += std::chrono::milliseconds(1);
    const auto start = Clock::now();
    assignments = s.Assign(now);
    tail_seconds += Since(start);
    if (assignments.empty())
      break;
    for (const Scheduler::Assignment& a : assignments) {
      speculative += static_cast<int>(a.tasks.size());
      for (const auto& [task, attempt] : a.tasks)
        (void)s.OnResult(a.worker, task, attempt, now);
    }
  }
  return {head_us, tail_seconds * 1e6 / std::max(1, speculative)};
}

void SchedulerAtScale() {
  std::printf(
      "\n4. Scheduler alone, 200 workers of capacity 2: microseconds per dispatch decision\n");
  std::printf("| queued tasks | at the head | at the tail (second attempts) |\n|---|---|---|\n");
  for (int tasks : {1000, 100000}) {
    const auto [head, tail] = SchedulerDecisions(tasks);
    std::printf("| %d | %.2f | %.2f |\n", tasks, head, tail);
  }
}

double CpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void MasterCost() {
  constexpr int kPopulation = 50000;
  constexpr int kGenerations = 6;
  std::printf(
      "\n6. The master's own cost: experiments/paper.pbtxt at population %d (%d new per "
      "generation), 4 synthetic workers of 0 ms, checkpoints into run.db\n",
      kPopulation, kPopulation * 3 / 4);
  std::printf(
      "| generation | wall (s) | evolution thread: CPU (s) | us per new individual | store "
      "thread: CPU (s) | us per new individual | evolution thread waited for the store (s) | "
      "whole master: CPU (s) | us per new individual |\n|---|---|---|---|---|---|---|---|---|\n");
  const std::string run_dir = fmt::format("/tmp/molecube-bench-master-{}", getpid());
  std::filesystem::remove_all(run_dir);
  std::filesystem::create_directories(run_dir);
  RunSource source;
  source.config_path = MOLECUBE_SOURCE_DIR "/experiments/paper.pbtxt";
  source.run_dir = run_dir;
  source.population = kPopulation;
  source.generations = kGenerations;
  {
    RunSession session(source, MasterHooks{});
    const SteadyClock clock;
    WorkerPool pool(Options("master"), session.config().sim,
                    std::make_unique<ZmqTransport>(Endpoint("master")), clock);
    session.Attach(pool, 0);
    LocalWorkerSpec spec;
    spec.executable = MOLECUBE_BIN_DIR "/molecube-worker";
    spec.threads = 1;
    spec.log_level = "warn";
    spec.extra_arguments = {"--synthetic-ms", "0", "--capacity", "64"};
    pool.StartLocalWorkers(4, spec);

    struct Mark {
      Clock::time_point wall;
      double thread_cpu, store_cpu, store_wait, process_cpu;
    };
    auto mark = [&] {
      return Mark{Clock::now(), CpuSeconds(CLOCK_THREAD_CPUTIME_ID),
                  session.store_writer().cpu_seconds(), session.store_writer().waited_seconds(),
                  CpuSeconds(CLOCK_PROCESS_CPUTIME_ID)};
    };
    Mark last = mark();
    double sums[5] = {0, 0, 0, 0, 0};
    int rows = 0;
    EvolutionOptions options = session.Settings(
        false, [&](const GenerationStats& stats, const GenerationRecord&, const DispatchTotals&) {
          const Mark now = mark();
          const double wall = std::chrono::duration<double>(now.wall - last.wall).count();
          const double thread = now.thread_cpu - last.thread_cpu;
          const double store = now.store_cpu - last.store_cpu;
          const double waited = now.store_wait - last.store_wait;
          const double process = now.process_cpu - last.process_cpu;
          last = now;
          if (stats.generation == 0)
            return;  // random creatures, all new, and the workers joining
          const double n = stats.new_individuals;
          std::printf("| %d | %.2f | %.2f | %.1f | %.2f | %.1f | %.2f | %.2f | %.1f |\n",
                      stats.generation, wall, thread, thread / n * 1e6, store, store / n * 1e6,
                      waited, process, process / n * 1e6);
          sums[0] += wall;
          sums[1] += thread / n * 1e6;
          sums[2] += store / n * 1e6;
          sums[3] += waited;
          sums[4] += process / n * 1e6;
          ++rows;
        });
    EvolutionOutcome outcome;
    ServeWhile(pool, [&] {
      outcome = RunSearch(session.config(), session.queue(), std::move(options));
    });
    session.Finish(outcome, 0);
    pool.Shutdown("benchmark over");
    std::printf("| mean | %.2f | | **%.1f** | | %.1f | %.2f | | %.1f |\n", sums[0] / rows,
                sums[1] / rows, sums[2] / rows, sums[3] / rows, sums[4] / rows);
  }
  std::filesystem::remove_all(run_dir);
}

}  // namespace
}  // namespace molecube

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  const bool skip_physics = argc > 1 && std::strcmp(argv[1], "--skip-physics") == 0;
  const bool scheduler_only = argc > 1 && std::strcmp(argv[1], "--scheduler-only") == 0;
  if (argc > 1 && std::strcmp(argv[1], "--master-only") == 0) {
    molecube::MasterCost();
    return 0;
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!skip_physics && !scheduler_only)
    molecube::Efficiency(cores);
  if (!scheduler_only) {
    molecube::Capacity();
    molecube::Barrier();
  }
  molecube::SchedulerAtScale();
  if (!scheduler_only)
    molecube::MasterCost();
  return 0;
}
