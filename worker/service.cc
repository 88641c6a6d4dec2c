#include "worker/service.h"

#include <chrono>
#include <cstdio>
#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/build_info.h"
#include "common/hash.h"
#include "common/proto_codec.h"
#include "common/wire.h"

namespace molecube {

namespace {

std::string ThisWorkersId() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return fmt::format("{}:{}", host, getpid());
}

}  // namespace

WorkerService::WorkerService(const WorkerOptions& options, WorkerTransport& transport,
                             const Clock& clock, TaskEvaluator evaluate, StopToken* stop)
    : options_(options),
      capacity_(options.capacity > 0 ? options.capacity : options.threads + 1),
      worker_id_(ThisWorkersId()),
      transport_(transport),
      clock_(clock),
      evaluate_(std::move(evaluate)),
      own_stop_(stop == nullptr ? std::make_unique<StopToken>() : nullptr),
      stop_(stop != nullptr ? *stop : *own_stop_),
      jobs_(stop_.wake_fd()) {
  for (int i = 0; i < options_.threads; ++i) {
    threads_.emplace_back([this] {
      SimulationLoop();
    });
  }
}

WorkerService::~WorkerService() {
  jobs_.Close();
  for (std::thread& t : threads_)
    t.join();
}

int WorkerService::Run() {
  spdlog::info("worker {} ({}), {} threads, capacity {}: connecting to {}{}", worker_id_, kBuildId,
               options_.threads, capacity_, options_.endpoint,
               options_.curve_secret_file.empty() ? "" : " with CURVE");
  while (true) {
    transport_.Wait(std::chrono::milliseconds(std::min(options_.heartbeat_ms, 200)),
                    stop_.wake_fd());
    stop_.Drain();
    WatchConnection();
    while (std::optional<v1::Envelope> envelope = transport_.Receive()) {
      if (std::optional<int> exit = Handle(*envelope))
        return *exit;
    }
    FlushResults();
    const bool stop_requested = shutdown_by_master_ || stop_.requested();
    if (stop_requested && !stopping_)
      BeginStop();
    if (stopping_ && jobs_.Running() == 0)
      return FinishStop();
    // Not before the first hello: a heartbeat queued ahead of it would
    // reach the master first and be answered "say hello first".
    if (connections_greeted_ > 0 &&
        clock_.Now() - last_heartbeat_ >= std::chrono::milliseconds(options_.heartbeat_ms)) {
      SendHeartbeat();
    }
    if (std::optional<int> exit = CheckMaster())
      return *exit;
  }
}

EvaluationResult WorkerService::EvaluateJob(const Job& job) const {
  EvaluationResult result;
  if (!job.config_error.empty()) {
    result.status = EvalStatus::kInvalid;
    result.reason = "bad sim config: " + job.config_error;
    return result;
  }
  Genome genome;
  const Validity decoded = GenomeFromProto(job.genome, job.config->max_modules, &genome);
  if (!decoded.ok()) {
    result.status = EvalStatus::kInvalid;
    result.reason = decoded.Message();
    return result;
  }
  return evaluate_(genome, *job.config, static_cast<int>(std::min<uint32_t>(job.trial, 1u << 20)));
}

void WorkerService::SimulationLoop() {
  while (std::optional<Job> job = jobs_.Pop()) {
    v1::TaskResult result;
    result.set_task_id(job->task_id);
    result.set_attempt(job->attempt);
    EvaluationResult evaluated;
    try {
      evaluated = EvaluateJob(*job);
      evaluated.worker = worker_id_;
      // Test hook: a dishonest worker, for the --verify-elites tests.
      if (options_.result_filter)
        options_.result_filter(job->task_id, evaluated);
    } catch (const std::exception& e) {  // a bug worth a line; the task still gets its answer
      spdlog::error("task {}: {}", job->task_id, e.what());
      evaluated = EvaluationResult{};
      evaluated.status = EvalStatus::kUnstable;
      evaluated.reason = fmt::format("worker error: {}", e.what());
      evaluated.worker = worker_id_;
    }
    *result.mutable_result() = ResultToProto(evaluated);
    jobs_.Done(std::move(result));
  }
}

// Hello on every new connection; a word when one is lost.
void WorkerService::WatchConnection() {
  if (transport_.connections() > connections_greeted_) {
    if (connections_greeted_ > 0)
      spdlog::info("reconnected to the master at {}; saying hello again", options_.endpoint);
    connections_greeted_ = transport_.connections();
    SayHello();
  }
  if (was_connected_ && !transport_.connected()) {
    spdlog::warn("lost the connection to the master at {}; reconnecting (1 s rising to 32 s apart)",
                 options_.endpoint);
  }
  was_connected_ = transport_.connected();
}

void WorkerService::SayHello() {
  v1::Envelope hello;
  v1::Hello* h = hello.mutable_hello();
  h->set_worker_id(worker_id_);
  h->set_protocol_version(kProtocolVersion);
  h->set_build_id(kBuildId);
  h->set_threads(static_cast<uint32_t>(options_.threads));
  h->set_capacity(static_cast<uint32_t>(capacity_));
  transport_.Send(hello);
  GrantFreeCredit();
}

void WorkerService::GrantFreeCredit() {
  const int free = stopping_ ? 0 : capacity_ - jobs_.Held();
  if (free <= 0)
    return;
  v1::Envelope request;
  request.mutable_work_request()->set_credit(static_cast<uint32_t>(free));
  transport_.Send(request);
}

std::optional<int> WorkerService::Handle(const v1::Envelope& envelope) {
  if (envelope.protocol_version() != kProtocolVersion) {
    spdlog::error("the master at {} speaks protocol version {}; this worker speaks {}",
                  options_.endpoint, envelope.protocol_version(), kProtocolVersion);
    return kWorkerWrongVersion;
  }
  switch (envelope.body_case()) {
    case v1::Envelope::kTaskBatch:
      AcceptTasks(envelope.task_batch());
      return std::nullopt;
    case v1::Envelope::kHeartbeat:
      return std::nullopt;
    case v1::Envelope::kError:
      return HandleError(envelope.error());
    case v1::Envelope::kShutdown:
      spdlog::info("worker {}: the master ends the run: {}", worker_id_,
                   envelope.shutdown().reason());
      shutdown_by_master_ = true;
      return std::nullopt;
    default:
      spdlog::warn("dropped an unexpected message (body {}) from the master",
                   static_cast<int>(envelope.body_case()));
      return std::nullopt;
  }
}

std::optional<int> WorkerService::HandleError(const v1::Error& error) {
  switch (error.code()) {
    case v1::Error::WRONG_VERSION:
      spdlog::error("the master refused this worker: {}", error.reason());
      return kWorkerWrongVersion;
    case v1::Error::OTHER_PHYSICS:
      spdlog::error("the master refused this worker: {}", error.reason());
      return kWorkerOtherPhysics;
    case v1::Error::UNKNOWN_WORKER:
      spdlog::info("the master does not know this connection ({}); saying hello again",
                   error.reason());
      SayHello();
      return std::nullopt;
    default:
      spdlog::warn("the master reports: {}", error.reason());
      return std::nullopt;
  }
}

void WorkerService::AcceptTasks(const v1::TaskBatch& batch) {
  if (batch.has_sim_config()) {
    auto config = std::make_shared<SimConfig>(SimConfigFromProto(batch.sim_config()));
    if (options_.sim_config_filter)
      options_.sim_config_filter(*config);
    std::string error = PartnerDecodeError(batch.sim_config());
    if (error.empty())
      error = SimConfigError(*config);
    configs_[batch.sim_config_hash()] = {config, error};
  }
  auto found = configs_.find(batch.sim_config_hash());
  if (found == configs_.end()) {
    v1::Envelope error;
    error.mutable_error()->set_code(v1::Error::UNKNOWN_SIM_CONFIG);
    error.mutable_error()->set_reason(fmt::format("sim config {} was never sent to this worker",
                                                  HashToHex(batch.sim_config_hash())));
    transport_.Send(error);
    return;
  }
  std::vector<Job> jobs;
  for (const v1::Task& task : batch.tasks()) {
    Job job;
    job.task_id = task.task_id();
    job.attempt = task.attempt();
    job.genome = task.genome();
    job.trial = task.trial();
    job.config = found->second.config;
    job.config_error = found->second.error;
    jobs.push_back(std::move(job));
  }
  if (stopping_) {
    for (Job& j : jobs)
      returned_.push_back(std::move(j));
    return;
  }
  jobs_.Push(std::move(jobs));
}

void WorkerService::FlushResults() {
  std::vector<v1::TaskResult> done = jobs_.TakeDone();
  if (done.empty())
    return;
  v1::Envelope envelope;
  for (v1::TaskResult& r : done)
    *envelope.mutable_result_batch()->add_results() = std::move(r);
  transport_.Send(envelope);
}

void WorkerService::WriteHealth() {
  if (options_.health_file.empty())
    return;
  const std::string temporary = options_.health_file + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << (transport_.connected() ? "connected" : "disconnected") << " "
        << std::chrono::duration_cast<std::chrono::seconds>(
               std::chrono::system_clock::now().time_since_epoch())
               .count()
        << " " << options_.endpoint << "\n";
  }
  std::rename(temporary.c_str(), options_.health_file.c_str());
}

void WorkerService::SendHeartbeat() {
  WriteHealth();
  v1::Envelope heartbeat;
  heartbeat.mutable_heartbeat()->set_tasks_held(static_cast<uint32_t>(jobs_.Held()));
  transport_.Send(heartbeat);
  last_heartbeat_ = clock_.Now();
}

void WorkerService::BeginStop() {
  stopping_ = true;
  for (Job& j : jobs_.TakeQueued())
    returned_.push_back(std::move(j));
  spdlog::info("stopping: {} running task(s) finish, {} queued handed back", jobs_.Running(),
               returned_.size());
}

int WorkerService::FinishStop() {
  FlushResults();
  v1::Envelope bye;
  bye.mutable_shutdown()->set_reason("worker stopping");
  for (const Job& j : returned_) {
    bye.mutable_shutdown()->add_returned_task_ids(j.task_id);
    bye.mutable_shutdown()->add_returned_attempts(j.attempt);
  }
  transport_.Send(bye);
  transport_.Close(std::chrono::milliseconds(1000));  // let the goodbye out
  spdlog::info("worker {} stopped", worker_id_);
  return kWorkerOk;
}

std::optional<int> WorkerService::CheckMaster() {
  if (transport_.connected())
    return std::nullopt;
  const double down = std::chrono::duration<double>(clock_.Now() - transport_.down_since()).count();
  if (down > options_.master_timeout_s) {
    spdlog::error("no connection to the master at {} for {:.0f} s (--master-timeout {}): giving up",
                  options_.endpoint, down, options_.master_timeout_s);
    return kWorkerMasterGone;
  }
  return std::nullopt;
}

}  // namespace molecube
