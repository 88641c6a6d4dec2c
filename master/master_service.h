// The master's side of the wire, the same for one run and for a campaign:
// the endpoint (ipc in the dir by default), CURVE by MasterOptions' rules,
// and the worker pool with its local workers. `dir` is the run dir, or the
// campaign's: the keys, the endpoint file and the ipc socket live there.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "master/dispatch/worker_pool.h"
#include "master/dispatch/zmq_transport.h"
#include "master/experiment.h"

namespace molecube {

// --bind, or ipc in `dir` (tcp on loopback when that path is too long for
// a unix socket).
std::string BindFor(const MasterOptions& options, const std::filesystem::path& dir);

// Whether the master's socket on `bind` uses CURVE: not on loopback unless
// asked, always beyond it unless --insecure. Throws InputError for flags
// that contradict each other or a missing --allow-keys; writes nothing, so
// it is checked before a run dir is made.
bool CurveWanted(const MasterOptions& options, const std::string& bind);

// The CURVE setup of the master's socket: none on loopback unless asked;
// required beyond it (or --insecure). Throws InputError with what to do
// instead. Makes the master's key pair in `dir` when none is given, and the
// local workers' key when there are local workers.
std::optional<CurveServerConfig> CurveFor(const MasterOptions& options, const std::string& bind,
                                          const std::filesystem::path& dir);

// The worker pool on `bind`, for run `run_id` with `sim` as its run 0; it
// writes DIR/master.endpoint. Local workers are started separately
// (StartLocalWorkers), once every run of a campaign has joined.
std::unique_ptr<WorkerPool> MakeWorkerPool(const MasterOptions& options, const std::string& bind,
                                           const std::optional<CurveServerConfig>& curve,
                                           const std::filesystem::path& dir,
                                           const std::string& run_id, const SimConfig& sim,
                                           const Clock& clock, StopToken& stop);
void StartLocalWorkers(WorkerPool& pool, const MasterOptions& options, bool curve,
                       const std::filesystem::path& dir);

}  // namespace molecube
