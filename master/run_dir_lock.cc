#include "master/run_dir_lock.h"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include "common/input_error.h"

namespace molecube {

namespace {

std::string Holder(int fd) {
  char buffer[256] = {};
  const ssize_t n = pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = n > 0 ? std::string(buffer, static_cast<size_t>(n)) : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
    text.pop_back();
  return text.empty() ? "a master that has not written its pid yet" : text;
}

}  // namespace

RunDirLock::RunDirLock(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "master.lock").string();
  // CLOEXEC: the local workers must not inherit (and so hold) the lock.
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(
        fmt::format("cannot open {}: {}", path, std::generic_category().message(errno)));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = error == EWOULDBLOCK ? Holder(fd_) : "";
    close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) {
      throw InputError(
          fmt::format("{} is in use by another master ({}); one master per run dir: "
                      "wait for it to end, or stop it first",
                      run_dir, holder));
    }
    throw InputError(
        fmt::format("cannot lock {}: {}", path, std::generic_category().message(error)));
  }
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char started[32];
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", &tm);
  const std::string text = fmt::format("pid {} on host {}, since {}\n", getpid(), host, started);
  // Only a note for the master refused next: the lock holds without it.
  (void)!ftruncate(fd_, 0);
  (void)!pwrite(fd_, text.data(), text.size(), 0);
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0)
    close(fd_);
}

}  // namespace molecube
