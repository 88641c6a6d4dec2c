// The process host's rules that scripts rely on: which failure ends a
// command with which exit code, the lock a second host cannot take, and a
// stop request waking a host that waits for one (`serve`). The whole
// processes, signals included, are the integration tests'.
#include "master/process_host.h"

#include <filesystem>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "master/dispatch/batch.h"
#include "master/store/sqlite.h"

namespace molecube {
namespace {

int CodeOf(const std::function<void()>& fail, int otherwise = kMasterFailed) {
  try {
    fail();
  } catch (...) {
    return ExitCodeOf(std::current_exception(), otherwise);
  }
  ADD_FAILURE() << "did not throw";
  return -1;
}

TEST(ProcessHost, EachFailureEndsWithItsDocumentedExitCode) {
  EXPECT_EQ(CodeOf([] {
              throw InputError("a bad flag");
            }),
            kMasterBadInput);
  EXPECT_EQ(CodeOf([] {
              throw StoreError("a broken run.db");
            }),
            kMasterBadInput);
  EXPECT_EQ(CodeOf([] {
              throw Interrupted();
            }),
            kMasterInterrupted);
  EXPECT_EQ(CodeOf([] {
              throw std::runtime_error("the disk is full");
            }),
            kMasterFailed);
  // While a command still reads its input, any failure is the input's.
  EXPECT_EQ(CodeOf(
                [] {
                  throw std::runtime_error("cannot read");
                },
                kMasterBadInput),
            kMasterBadInput);
  EXPECT_EQ(CodeOf(
                [] {
                  throw Interrupted();
                },
                kMasterBadInput),
            kMasterInterrupted);
  EXPECT_EQ(kMasterBadInput, 2);
  EXPECT_EQ(kMasterFailed, 1);
  EXPECT_EQ(kMasterInterrupted, 130);
}

TEST(ProcessHost, ASecondHostCannotTakeTheDirsLock) {
  const std::filesystem::path dir = ::testing::TempDir() + "process-host-lock";
  std::filesystem::create_directories(dir);
  MasterOptions options;
  ProcessHost first(options, dir);
  first.Lock();
  EXPECT_TRUE(first.locked());
  ProcessHost second(options, dir);
  EXPECT_THROW(second.Lock(), InputError);
  EXPECT_FALSE(second.locked());
  std::filesystem::remove_all(dir);
}

TEST(ProcessHost, AStopRequestWakesAHostWaitingForIt) {
  MasterOptions options;
  ProcessHost host(options, ::testing::TempDir());
  auto waited = std::async(std::launch::async, [&] {
    host.WaitForStop();
  });
  EXPECT_EQ(waited.wait_for(std::chrono::milliseconds(200)), std::future_status::timeout);
  host.stop().Request();
  EXPECT_EQ(waited.wait_for(std::chrono::seconds(10)), std::future_status::ready);
}

TEST(ProcessHost, FlagsThatContradictAreRefusedBeforeAnythingIsWritten) {
  const std::filesystem::path dir = ::testing::TempDir() + "process-host-flags";
  MasterOptions options;
  options.http = "0.0.0.0:8080";  // beyond loopback without --http-remote
  ProcessHost host(options, dir);
  EXPECT_THROW(host.CheckFlags(), InputError);
  MasterOptions insecure;
  insecure.bind = "tcp://0.0.0.0:5555";
  insecure.insecure = true;
  insecure.allow_keys_path = "keys";
  ProcessHost contradicting(insecure, dir);
  EXPECT_THROW(contradicting.CheckFlags(), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace molecube
