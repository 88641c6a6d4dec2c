#include "master/master_service.h"

#include <fstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/curve_keys.h"
#include "common/text_format.h"
#include "master/dispatch/zap_handler.h"

namespace molecube {

namespace fs = std::filesystem;

namespace {

// ipc in the run dir for a local run (no port to pick, nothing exposed);
// loopback tcp when the path is too long for a unix socket.
std::string DefaultBind(const fs::path& dir) {
  const std::string path = fs::absolute(dir / "master.ipc").string();
  if (path.size() < 100)
    return "ipc://" + path;
  return "tcp://127.0.0.1:*";
}

bool IsLoopbackOrIpc(const std::string& endpoint) {
  return endpoint.starts_with("ipc://") || endpoint.starts_with("inproc://") ||
         endpoint.starts_with("tcp://127.") || endpoint.starts_with("tcp://localhost:") ||
         endpoint.starts_with("tcp://[::1]:");
}

}  // namespace

std::string BindFor(const MasterOptions& options, const fs::path& dir) {
  return options.bind.empty() ? DefaultBind(dir) : options.bind;
}

bool CurveWanted(const MasterOptions& options, const std::string& bind) {
  const bool beyond_loopback = !IsLoopbackOrIpc(bind);
  const bool asked = !options.curve_secret_path.empty() || !options.allow_keys_path.empty();
  if (!asked && (!beyond_loopback || options.insecure))
    return false;
  if (options.insecure)
    throw InputError("--insecure contradicts --curve-secret and --allow-keys");
  if (options.allow_keys_path.empty()) {
    throw InputError(fmt::format(
        "{} is beyond loopback, so CURVE is on: give --allow-keys FILE|DIR with the workers' "
        "public "
        "keys (molecube-master keygen NAME makes a key pair), or --insecure to serve plain TCP",
        bind));
  }
  return true;
}

std::optional<CurveServerConfig> CurveFor(const MasterOptions& options, const std::string& bind,
                                          const fs::path& dir) {
  if (!CurveWanted(options, bind)) {
    if (!IsLoopbackOrIpc(bind)) {
      spdlog::warn(
          "SERVING PLAIN TCP BEYOND LOOPBACK on {} (--insecure): anyone who reaches this "
          "port can take tasks and send results",
          bind);
    }
    return std::nullopt;
  }
  CurveServerConfig curve;
  curve.allowed_worker_keys = ReadAllowedKeys(options.allow_keys_path);
  std::string secret = options.curve_secret_path;
  if (secret.empty()) {
    secret = (dir / "master.secret").string();
    if (!fs::exists(secret)) {
      WriteKeyFiles((dir / "master").string(), NewCurveKeyPair());
      spdlog::info("made the master's key pair {}; workers need {}", secret,
                   (dir / "master.public").string());
    }
  }
  curve.master = ReadSecretKeyFile(secret);
  // Workers find the master's public key in the run dir.
  const fs::path master_public = dir / "master.public";
  if (!fs::exists(master_public) ||
      ReadPublicKeyFile(master_public.string()) != curve.master.public_key) {
    std::ofstream(master_public) << "# molecube CURVE public key of the master\npublic-key = \""
                                 << curve.master.public_key << "\"\n";
  }
  if (options.workers > 0) {
    // Local workers need a key the master admits: their own, made here.
    const std::string local = (dir / "local-worker").string();
    if (!fs::exists(local + ".secret"))
      WriteKeyFiles(local, NewCurveKeyPair());
    curve.allowed_worker_keys.push_back(ReadSecretKeyFile(local + ".secret").public_key);
  }
  return curve;
}

std::unique_ptr<WorkerPool> MakeWorkerPool(const MasterOptions& options, const std::string& bind,
                                           const std::optional<CurveServerConfig>& curve,
                                           const fs::path& dir, const std::string& run_id,
                                           const SimConfig& sim, const Clock& clock,
                                           StopToken& stop) {
  DispatchOptions dispatch;
  dispatch.run_id = run_id;
  dispatch.heartbeat = std::chrono::milliseconds(options.heartbeat_ms);
  dispatch.liveness = std::chrono::milliseconds(options.liveness_ms);
  dispatch.verify_elites = options.verify_elites;
  dispatch.accept_any_physics = options.accept_any_physics;
  dispatch.stop = &stop;
  auto transport = std::make_unique<ZmqTransport>(bind, curve);
  spdlog::info(
      "master listening on {}{}", transport->endpoint(),
      curve ? fmt::format(" (CURVE, {} allowed worker key(s))", curve->allowed_worker_keys.size())
            : "");
  auto pool = std::make_unique<WorkerPool>(dispatch, sim, std::move(transport), clock);
  std::ofstream(dir / "master.endpoint") << pool->endpoint() << "\n";
  return pool;
}

void StartLocalWorkers(WorkerPool& pool, const MasterOptions& options, bool curve,
                       const fs::path& dir) {
  LocalWorkerSpec local;
  local.log_level = options.log_level;
  if (curve && options.workers > 0) {
    local.extra_arguments = {"--curve-secret", (dir / "local-worker.secret").string(),
                             "--master-key", (dir / "master.public").string()};
  }
  pool.StartLocalWorkers(options.workers, local);
}

}  // namespace molecube
