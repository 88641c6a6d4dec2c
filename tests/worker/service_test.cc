// The worker service's protocol over a fake master (fake_master.h): what a
// worker sends on connecting, how it simulates a batch, heartbeats, a lost
// connection, a master gone for good, refusals, and both ways to stop. The
// real processes over real sockets are the integration tests'
// (tests/integration); these pin the service's own rules, with the clock
// in the test's hands.
#include "worker/service.h"

#include <future>

#include <gtest/gtest.h>

#include "common/proto_codec.h"
#include "common/wire.h"
#include "tests/master/random_genomes.h"
#include "tests/worker/fake_master.h"
#include "worker/sim/simulator.h"
#include "worker/synthetic_evaluator.h"

namespace molecube {
namespace {

using std::chrono::milliseconds;
using testing::FakeClock;
using testing::FakeMaster;
using Body = v1::Envelope::BodyCase;

constexpr auto kRealTimeout = std::chrono::seconds(30);

SimConfig ShortSim() {
  SimConfig sim;
  sim.rest_s = 0.5;
  sim.motion_s = 1.0;
  sim.trials.count = 3;
  sim.trials.friction_range = 0.2;
  sim.trials.mass_range = 0.1;
  EXPECT_EQ(SimConfigError(sim), "");
  return sim;
}

WorkerOptions Options(int threads = 2, int capacity = 0) {
  WorkerOptions options;
  options.endpoint = "fake://master";
  options.threads = threads;
  options.capacity = capacity;
  options.heartbeat_ms = 1000;
  options.master_timeout_s = 60;
  return options;
}

v1::Envelope TaskBatch(const std::vector<Genome>& genomes, const std::vector<uint32_t>& trials,
                       const SimConfig* sim, uint64_t sim_hash, uint64_t first_id = 1) {
  v1::Envelope envelope;
  v1::TaskBatch* batch = envelope.mutable_task_batch();
  if (sim != nullptr)
    *batch->mutable_sim_config() = SimConfigToProto(*sim);
  batch->set_sim_config_hash(sim_hash);
  uint64_t id = first_id;
  for (const Genome& g : genomes) {
    for (uint32_t trial : trials) {
      v1::Task* task = batch->add_tasks();
      task->set_task_id(id++);
      task->set_attempt(7);
      task->set_trial(trial);
      *task->mutable_genome() = GenomeToProto(g);
    }
  }
  return envelope;
}

uint64_t HashOf(const SimConfig& sim) {
  return SimConfigHash(SimConfigToProto(sim));
}

std::vector<Genome> Creatures(int count, uint64_t seed) {
  return testing::RandomGenomes(count, seed);
}

// Holds every evaluation until opened; counts the ones that started.
class Gate {
 public:
  TaskEvaluator Evaluator() {
    return [this](const Genome&, const SimConfig&, int) {
      MutexLock lock(mutex_);
      ++entered_;
      changed_.NotifyAll();
      while (!open_)
        changed_.Wait(lock);
      EvaluationResult result;
      result.status = EvalStatus::kOk;
      result.fitness = 1.5;
      return result;
    };
  }
  bool WaitEntered(int count) {
    const auto deadline = std::chrono::steady_clock::now() + kRealTimeout;
    MutexLock lock(mutex_);
    while (entered_ < count) {
      if (!changed_.WaitUntil(lock, deadline))
        return entered_ >= count;
    }
    return true;
  }
  void Open() {
    MutexLock lock(mutex_);
    open_ = true;
    changed_.NotifyAll();
  }

 private:
  Mutex mutex_;
  CondVar changed_;
  int entered_ MOLECUBE_GUARDED_BY(mutex_) = 0;
  bool open_ MOLECUBE_GUARDED_BY(mutex_) = false;
};

// A service over a fake master, running on its own thread.
struct Running {
  explicit Running(WorkerOptions options, TaskEvaluator evaluate = SimulatorEvaluator(),
                   StopToken* stop = nullptr)
      : master(clock), service(options, master, clock, std::move(evaluate), stop) {
    exit = std::async(std::launch::async, [this] {
      return service.Run();
    });
  }
  ~Running() {
    if (exit.valid() && exit.wait_for(milliseconds(0)) != std::future_status::ready) {
      // A test that failed midway: end the run so the thread joins.
      if (!master.connected())
        master.Connect();
      v1::Envelope bye;
      bye.mutable_shutdown()->set_reason("test over");
      master.Deliver(bye);
      exit.wait_for(kRealTimeout);
    }
  }
  // Run's exit code, or -1 when it has not returned within `timeout`.
  int ExitCode(std::chrono::milliseconds timeout = kRealTimeout) {
    if (exit.wait_for(timeout) != std::future_status::ready)
      return -1;
    return exit.get();
  }
  v1::Envelope Hello() {
    const std::optional<v1::Envelope> hello = master.Next(Body::kHello);
    EXPECT_TRUE(hello.has_value()) << "no hello";
    return hello.value_or(v1::Envelope{});
  }

  FakeClock clock;
  FakeMaster master;
  WorkerService service;
  std::future<int> exit;
};

TEST(WorkerService, SaysHelloOnConnectingAndGrantsItsWholeCapacity) {
  Running worker(Options(/*threads=*/3, /*capacity=*/5));
  EXPECT_EQ(worker.master.Next(Body::kHello, milliseconds(300)), std::nullopt)
      << "a hello before there is a connection";
  worker.master.Connect();
  const v1::Envelope hello = worker.Hello();
  EXPECT_EQ(hello.protocol_version(), kProtocolVersion);
  EXPECT_EQ(hello.hello().threads(), 3u);
  EXPECT_EQ(hello.hello().capacity(), 5u);
  EXPECT_EQ(hello.hello().worker_id(), worker.service.worker_id());
  EXPECT_FALSE(hello.hello().build_id().empty());
  const std::optional<v1::Envelope> credit = worker.master.Next(Body::kWorkRequest);
  ASSERT_TRUE(credit.has_value());
  EXPECT_EQ(credit->work_request().credit(), 5u);
  // The first message is the hello: a heartbeat ahead of it would be refused.
  EXPECT_EQ(worker.master.Sent().front().body_case(), Body::kHello);
}

TEST(WorkerService, HeartbeatsEveryIntervalOfItsClockAndNotBeforeHello) {
  Running worker(Options());
  worker.clock.Advance(milliseconds(5000));
  EXPECT_EQ(worker.master.Next(Body::kHeartbeat, milliseconds(400)), std::nullopt)
      << "a heartbeat before the hello";
  worker.master.Connect();
  worker.Hello();
  // The clock has not moved since the hello's first turn: the heartbeat that
  // the first turn sends is the only one until it moves a whole interval.
  ASSERT_TRUE(worker.master.Next(Body::kHeartbeat).has_value());
  const int after_first = worker.master.Count(Body::kHeartbeat);
  EXPECT_EQ(worker.master.Next(Body::kHeartbeat, milliseconds(500)), std::nullopt);
  worker.clock.Advance(milliseconds(999));
  EXPECT_EQ(worker.master.Next(Body::kHeartbeat, milliseconds(500)), std::nullopt);
  worker.clock.Advance(milliseconds(1));
  const std::optional<v1::Envelope> beat = worker.master.Next(Body::kHeartbeat);
  ASSERT_TRUE(beat.has_value());
  EXPECT_EQ(beat->heartbeat().tasks_held(), 0u);
  EXPECT_EQ(worker.master.Count(Body::kHeartbeat), after_first + 1);
}

// The master's calibration at hello and every generation's batch alike:
// each task's result must be the simulator's own, bit for bit, under the
// config sent. Calibration tasks have ids of their own range, from 2^62
// (master/dispatch/physics_check.h); the worker answers them as any task.
TEST(WorkerService, ACalibrationAndABatchGetTheSimulatorsResultsBitForBit) {
  Running worker(Options(/*threads=*/2));
  worker.master.Connect();
  worker.Hello();
  const SimConfig sim = ShortSim();
  const std::vector<Genome> genomes = Creatures(3, 11);
  constexpr uint64_t kCalibrationIds = uint64_t{1} << 62;
  worker.master.Deliver(TaskBatch(genomes, {0, 2}, &sim, HashOf(sim), kCalibrationIds));
  std::map<uint64_t, v1::TaskResult> results;
  while (results.size() < 6) {
    const std::optional<v1::Envelope> batch = worker.master.Next(Body::kResultBatch);
    ASSERT_TRUE(batch.has_value()) << results.size() << " of 6 results";
    for (const v1::TaskResult& r : batch->result_batch().results())
      EXPECT_TRUE(results.emplace(r.task_id(), r).second) << "task " << r.task_id() << " twice";
  }
  uint64_t id = kCalibrationIds;
  for (const Genome& genome : genomes) {
    for (int trial : {0, 2}) {
      ASSERT_TRUE(results.count(id)) << "no result for task " << id;
      const v1::TaskResult& r = results.at(id++);
      EXPECT_EQ(r.attempt(), 7u);
      const EvaluationResult got = ResultFromProto(r.result());
      const EvaluationResult want = sim::Evaluate(genome, sim, trial);
      ASSERT_EQ(want.status, EvalStatus::kOk) << want.reason;
      EXPECT_EQ(got.status, want.status) << got.reason;
      EXPECT_EQ(got.fitness, want.fitness) << "task " << r.task_id() << " trial " << trial;
      EXPECT_EQ(got.worker, worker.service.worker_id());
    }
  }
  // A second batch under the same config needs no config: the hash names it.
  worker.master.Deliver(TaskBatch({genomes[0]}, {1}, nullptr, HashOf(sim), /*first_id=*/200));
  const std::optional<v1::Envelope> more = worker.master.Next(Body::kResultBatch);
  ASSERT_TRUE(more.has_value());
  EXPECT_EQ(ResultFromProto(more->result_batch().results(0).result()).fitness,
            sim::Evaluate(genomes[0], sim, 1).fitness);
}

TEST(WorkerService, ATaskUnderAConfigNeverSentIsAnsweredWithAnError) {
  Running worker(Options());
  worker.master.Connect();
  worker.Hello();
  worker.master.Deliver(TaskBatch(Creatures(1, 3), {0}, nullptr, /*sim_hash=*/0xfeed));
  const std::optional<v1::Envelope> error = worker.master.Next(Body::kError);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->error().code(), v1::Error::UNKNOWN_SIM_CONFIG);
  EXPECT_NE(error->error().reason().find("000000000000feed"), std::string::npos)
      << error->error().reason();
  EXPECT_EQ(worker.ExitCode(milliseconds(300)), -1) << "the worker stays";
}

TEST(WorkerService, AGenomeThatDoesNotDecodeGetsAnInvalidResultNotACrash) {
  Running worker(Options());
  worker.master.Connect();
  worker.Hello();
  const SimConfig sim = ShortSim();
  v1::Envelope envelope = TaskBatch(Creatures(1, 5), {0}, &sim, HashOf(sim));
  envelope.mutable_task_batch()->mutable_tasks(0)->mutable_genome()->clear_body();
  worker.master.Deliver(envelope);
  const std::optional<v1::Envelope> batch = worker.master.Next(Body::kResultBatch);
  ASSERT_TRUE(batch.has_value());
  const EvaluationResult r = ResultFromProto(batch->result_batch().results(0).result());
  EXPECT_EQ(r.status, EvalStatus::kInvalid);
  EXPECT_FALSE(r.reason.empty());
}

// Heartbeats lost: libzmq (ZMQ_HEARTBEAT_TIMEOUT, --liveness-ms) drops a
// connection whose heartbeats stop, which the transport reports as down,
// and reconnects. The master on the other end may be a new one, so the
// worker introduces itself again; it does not give up within the timeout.
TEST(WorkerService, HeartbeatsLostThenAReconnectGetANewHello) {
  Running worker(Options(/*threads=*/1, /*capacity=*/2));
  worker.master.Connect();
  worker.Hello();
  worker.master.Disconnect();
  worker.clock.Advance(milliseconds(30'000));  // half the master timeout
  EXPECT_EQ(worker.ExitCode(milliseconds(400)), -1) << "gave up within --master-timeout";
  worker.master.Connect();
  const v1::Envelope again = worker.Hello();
  EXPECT_EQ(again.hello().worker_id(), worker.service.worker_id());
  const std::optional<v1::Envelope> credit = worker.master.Next(Body::kWorkRequest);
  ASSERT_TRUE(credit.has_value());
  EXPECT_EQ(credit->work_request().credit(), 2u);
}

TEST(WorkerService, GivesUpWithExit3WhenTheMasterIsGoneLongerThanTheTimeout) {
  WorkerOptions options = Options();
  options.master_timeout_s = 10;
  Running worker(options);
  worker.master.Connect();
  worker.Hello();
  worker.master.Disconnect();
  worker.clock.Advance(milliseconds(9'000));
  EXPECT_EQ(worker.ExitCode(milliseconds(400)), -1);
  worker.clock.Advance(milliseconds(1'500));
  EXPECT_EQ(worker.ExitCode(), kWorkerMasterGone);
}

TEST(WorkerService, NeverConnectingCountsAsTheMasterGone) {
  WorkerOptions options = Options();
  options.master_timeout_s = 5;
  Running worker(options);
  worker.clock.Advance(milliseconds(6'000));
  EXPECT_EQ(worker.ExitCode(), kWorkerMasterGone);
}

TEST(WorkerService, AMasterOfAnotherProtocolEndsTheWorkerWithExit4) {
  Running worker(Options());
  worker.master.Connect();
  worker.Hello();
  v1::Envelope heartbeat;
  heartbeat.mutable_heartbeat();
  worker.master.Deliver(heartbeat, kProtocolVersion + 1);
  EXPECT_EQ(worker.ExitCode(), kWorkerWrongVersion);
}

TEST(WorkerService, RefusalsEndTheWorkerWithTheirExitCodes) {
  for (const auto& [code, exit] : {std::pair{v1::Error::WRONG_VERSION, kWorkerWrongVersion},
                                   std::pair{v1::Error::OTHER_PHYSICS, kWorkerOtherPhysics}}) {
    Running worker(Options());
    worker.master.Connect();
    worker.Hello();
    v1::Envelope error;
    error.mutable_error()->set_code(code);
    error.mutable_error()->set_reason("refused by the test");
    worker.master.Deliver(error);
    EXPECT_EQ(worker.ExitCode(), exit) << v1::Error::Code_Name(code);
  }
}

TEST(WorkerService, AnUnknownWorkerErrorGetsAnotherHello) {
  Running worker(Options());
  worker.master.Connect();
  worker.Hello();
  v1::Envelope error;
  error.mutable_error()->set_code(v1::Error::UNKNOWN_WORKER);
  worker.master.Deliver(error);
  worker.Hello();
  EXPECT_EQ(worker.ExitCode(milliseconds(200)), -1);
}

// Stopping, by the master's word or by a signal's: the running task
// finishes and is sent, the queued ones are handed back by id in the
// goodbye, and the worker exits 0.
void ExpectAGracefulStop(const std::function<void(Running&)>& stop, StopToken* token) {
  Gate gate;
  Running worker(Options(/*threads=*/1, /*capacity=*/3), gate.Evaluator(), token);
  worker.master.Connect();
  worker.Hello();
  const SimConfig sim = ShortSim();
  worker.master.Deliver(TaskBatch(Creatures(3, 9), {0}, &sim, HashOf(sim), /*first_id=*/1));
  ASSERT_TRUE(gate.WaitEntered(1));
  stop(worker);
  EXPECT_EQ(worker.ExitCode(milliseconds(400)), -1) << "left before its running task finished";
  gate.Open();
  EXPECT_EQ(worker.ExitCode(), kWorkerOk);
  const std::optional<v1::Envelope> result = worker.master.Next(Body::kResultBatch);
  ASSERT_TRUE(result.has_value());
  ASSERT_EQ(result->result_batch().results_size(), 1);
  EXPECT_EQ(result->result_batch().results(0).task_id(), 1u);
  const std::optional<v1::Envelope> bye = worker.master.Next([](const v1::Envelope& e) {
    return e.has_shutdown();
  });
  ASSERT_TRUE(bye.has_value());
  EXPECT_EQ(std::vector<uint64_t>(bye->shutdown().returned_task_ids().begin(),
                                  bye->shutdown().returned_task_ids().end()),
            (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(bye->shutdown().returned_attempts_size(), 2);
  EXPECT_TRUE(worker.master.closed());
}

TEST(WorkerService, TheMastersShutdownLetsTheRunningTaskFinishAndHandsTheQueuedBack) {
  ExpectAGracefulStop(
      [](Running& worker) {
        v1::Envelope shutdown;
        shutdown.mutable_shutdown()->set_reason("the run is complete");
        worker.master.Deliver(shutdown);
      },
      nullptr);
}

TEST(WorkerService, AStopRequestDoesTheSameAsTheMastersShutdown) {
  StopToken token;
  ExpectAGracefulStop(
      [&token](Running&) {
        token.Request();
      },
      &token);
}

TEST(WorkerService, TheSyntheticEvaluatorIsAPureFunctionOfGenomeAndTrial) {
  const TaskEvaluator synthetic = SyntheticEvaluator(0.0);
  const SimConfig sim = ShortSim();
  for (const Genome& g : Creatures(20, 4)) {
    const EvaluationResult a = synthetic(g, sim, 1);
    EXPECT_EQ(a.status, EvalStatus::kOk);
    EXPECT_EQ(a.fitness, synthetic(g, sim, 1).fitness);
    EXPECT_EQ(synthetic(g, sim, 2).fitness - a.fitness, 0.125);
    EXPECT_GE(a.fitness, 0.0);
    EXPECT_LT(a.fitness, 10.125);
  }
}

}  // namespace
}  // namespace molecube
