// One master per run dir: a second lock on a locked run dir is refused with
// the holder named, and the lock goes with its holder.
#include "master/run_dir_lock.h"

#include <filesystem>
#include <fstream>
#include <optional>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/text_format.h"

namespace molecube {
namespace {

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name + "-" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(RunDirLock, ASecondLockIsRefusedWithTheHolderNamed) {
  const std::string dir = FreshDir("locked");
  std::optional<RunDirLock> first(std::in_place, dir);
  try {
    RunDirLock second(dir);
    FAIL() << "a second lock on " << dir << " was granted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir + " is in use by another master"), std::string::npos) << what;
    EXPECT_NE(what.find("pid " + std::to_string(getpid()) + " on host "), std::string::npos)
        << what;
  }
  first.reset();
  RunDirLock again(dir);  // released with its holder
}

TEST(RunDirLock, ADeadHoldersLockIsFree) {
  const std::string dir = FreshDir("dead");
  const pid_t child = fork();
  if (child == 0) {
    RunDirLock lock(dir);
    _exit(0);  // no destructor: the kernel releases the lock
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  RunDirLock lock(dir);
  std::ifstream note(dir + "/master.lock");
  std::string line;
  std::getline(note, line);
  EXPECT_NE(line.find("pid " + std::to_string(getpid())), std::string::npos) << line;
}

TEST(RunDirLock, AMissingDirIsNamed) {
  try {
    RunDirLock lock("/nonexistent/run");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/run/master.lock"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace molecube
