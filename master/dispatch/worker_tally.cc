#include "master/dispatch/worker_tally.h"

#include <algorithm>

namespace molecube {

WorkerRow& WorkerTally::row(const std::string& worker_id) {
  WorkerRow& r = rows_[worker_id];
  if (r.worker_id.empty()) {
    r.worker_id = worker_id;
    const size_t colon = worker_id.rfind(':');
    r.host = colon == std::string::npos ? worker_id : worker_id.substr(0, colon);
  }
  return r;
}

void WorkerTally::Hello(const std::string& worker_id, int threads) {
  WorkerRow& r = row(worker_id);
  r.threads = threads;
  r.connected = true;
  r.state = "calibrating";
}

void WorkerTally::Admitted(const std::string& worker_id) {
  row(worker_id).state = "working";
}

void WorkerTally::Lost(const std::string& worker_id) {
  WorkerRow& r = row(worker_id);
  ++r.lost;
  r.connected = false;
  r.state = "lost";
}

void WorkerTally::Left(const std::string& worker_id) {
  WorkerRow& r = row(worker_id);
  r.connected = false;
  r.state = "left";
}

void WorkerTally::Refused(const std::string& worker_id) {
  WorkerRow& r = row(worker_id);
  r.connected = false;
  r.state = "refused";
}

std::vector<WorkerRow> WorkerTally::Rows() const {
  std::vector<WorkerRow> rows;
  rows.reserve(rows_.size());
  for (const auto& [id, r] : rows_)
    rows.push_back(r);
  std::stable_partition(rows.begin(), rows.end(), [](const WorkerRow& r) {
    return r.connected;
  });
  return rows;
}

}  // namespace molecube
