// The run store's writer thread: writes land one at a time in the order
// posted, a failed write stops the ones after it and reaches the run's
// thread, and what is queued is written on the way out.
#include "master/store/store_writer.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace molecube {
namespace {

TEST(StoreWriter, WritesLandOneAtATimeInTheOrderPosted) {
  std::vector<int> order;  // written by the writer's thread only
  std::atomic<int> running{0};
  bool overlapped = false;
  StoreWriter writer;
  for (int i = 0; i < 200; ++i) {
    writer.Post([&, i] {
      if (running.fetch_add(1) != 0)
        overlapped = true;
      if (i % 50 == 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      order.push_back(i);
      running.fetch_sub(1);
    });
  }
  writer.Drain();
  ASSERT_EQ(order.size(), 200u);
  for (int i = 0; i < 200; ++i)
    EXPECT_EQ(order[static_cast<size_t>(i)], i);
  EXPECT_FALSE(overlapped);
}

TEST(StoreWriter, AFailedWriteDropsTheLaterOnesAndIsRethrown) {
  std::atomic<int> written{0};
  std::atomic<bool> queued{false};
  StoreWriter writer;
  writer.Post([&] {
    ++written;
  });
  writer.Post([&] {
    while (!queued)  // fails once the next write is queued behind it
      std::this_thread::yield();
    throw std::runtime_error("disk full");
  });
  writer.Post([&] {
    ++written;
  });  // after the failure: out of order if written
  queued = true;
  EXPECT_THROW(
      {
        try {
          writer.Drain();
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "disk full");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_EQ(written, 1);
  EXPECT_THROW(writer.Post([&] {
    ++written;
  }),
               std::runtime_error);
  EXPECT_EQ(written, 1);
}

TEST(StoreWriter, WhatIsQueuedIsWrittenOnTheWayOut) {
  std::atomic<int> written{0};
  {
    StoreWriter writer;
    writer.Post([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    });
    for (int i = 0; i < 10; ++i)
      writer.Post([&] {
        ++written;
      });
  }
  EXPECT_EQ(written, 10);
}

}  // namespace
}  // namespace molecube
