// What each worker has done for the run, by worker id ("host:pid"), for
// the dashboard's worker table: its host and threads, results accepted,
// how often it was lost (dropped without a goodbye), strikes from
// verification, and whether it is connected now. Pure bookkeeping, kept by
// the worker pool's loop thread; a copy of Rows() is what leaves it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace molecube {

struct WorkerRow {
  std::string worker_id;
  std::string host;  // the worker id's part before the last ':'
  int threads = 0;
  int64_t tasks_done = 0;  // results accepted from it
  int64_t lost = 0;        // dropped: silent, unreachable or stuck
  int strikes = 0;         // results contradicted by others (--verify-elites)
  bool connected = false;
  std::string state;  // "calibrating", "working", "left", "lost", "refused"
};

class WorkerTally {
 public:
  void Hello(const std::string& worker_id, int threads);
  void Admitted(const std::string& worker_id);
  void Done(const std::string& worker_id) { ++row(worker_id).tasks_done; }
  void Lost(const std::string& worker_id);
  void Left(const std::string& worker_id);
  void Refused(const std::string& worker_id);
  void Strike(const std::string& worker_id) { ++row(worker_id).strikes; }
  // Connected workers first, then the others, each by worker id.
  std::vector<WorkerRow> Rows() const;

 private:
  WorkerRow& row(const std::string& worker_id);
  std::map<std::string, WorkerRow> rows_;
};

}  // namespace molecube
