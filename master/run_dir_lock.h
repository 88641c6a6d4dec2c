// One master per run dir: an exclusive lock on RUN_DIR/master.lock, held for
// the master's lifetime and released by the kernel when the process ends,
// however it ends (flock(2); the file stays, its lock does not). Taken before
// anything is bound or written, so a second master on a live run dir is
// refused before it can touch the run. Readers (report, the viewer) do not
// lock.
#pragma once

#include <string>

namespace molecube {

class RunDirLock {
 public:
  // Takes the lock on an existing run dir. Throws InputError naming the pid
  // and host of the master that holds it, or why the lock file cannot be
  // made.
  explicit RunDirLock(const std::string& run_dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace molecube
