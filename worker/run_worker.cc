// RunWorker: the worker service with its production seams.
#include <optional>

#include "common/curve_keys.h"
#include "common/input_error.h"
#include "worker/service.h"
#include "worker/synthetic_evaluator.h"
#include "worker/zmq_worker_transport.h"

namespace molecube {

namespace {

std::optional<ZmqWorkerTransport::Curve> CurveOf(const WorkerOptions& options) {
  if (options.curve_secret_file.empty() && options.master_key_file.empty())
    return std::nullopt;
  if (options.curve_secret_file.empty() || options.master_key_file.empty()) {
    throw InputError(
        "CURVE needs both --curve-secret (this worker's key pair) and --master-key "
        "(the master's public key)");
  }
  const CurveKeyPair own = ReadSecretKeyFile(options.curve_secret_file);
  return ZmqWorkerTransport::Curve{own.public_key, own.secret_key,
                                   ReadPublicKeyFile(options.master_key_file)};
}

}  // namespace

int RunWorker(const WorkerOptions& options, StopToken* stop) {
  const SteadyClock clock;
  ZmqWorkerTransport transport(options.endpoint, std::chrono::milliseconds(options.heartbeat_ms),
                               std::chrono::milliseconds(options.liveness_ms), CurveOf(options),
                               clock);
  WorkerService service(
      options, transport, clock,
      options.synthetic_ms ? SyntheticEvaluator(*options.synthetic_ms) : SimulatorEvaluator(),
      stop);
  return service.Run();
}

}  // namespace molecube
