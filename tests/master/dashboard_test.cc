// The dashboard's parts that need no server: --http's address rule and the
// live snapshot's hand-over between threads. The server itself is tested
// on real masters (tests/integration/test_dashboard.py).
#include <thread>

#include <gtest/gtest.h>

#include "common/input_error.h"
#include "master/dashboard/dashboard_server.h"
#include "master/dashboard/live_status.h"

namespace molecube {
namespace {

TEST(HttpAddress, Forms) {
  EXPECT_EQ(ParseHttpAddress("8080").host, "127.0.0.1");
  EXPECT_EQ(ParseHttpAddress("8080").port, 8080);
  EXPECT_EQ(ParseHttpAddress(":0").port, 0);
  EXPECT_EQ(ParseHttpAddress("0.0.0.0:5000").host, "0.0.0.0");
  EXPECT_EQ(ParseHttpAddress("[::1]:81").host, "::1");
  EXPECT_EQ(ParseHttpAddress("localhost:81").host, "localhost");
}

TEST(HttpAddress, BadOnesNameThePart) {
  for (const char* bad : {"", "host:", "host:x", "host:65536", "host:-1", "12ab", "a:1:"}) {
    try {
      ParseHttpAddress(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--http"), std::string::npos) << e.what();
    }
  }
}

TEST(HttpAddress, Loopback) {
  EXPECT_TRUE(IsLoopbackHost("127.0.0.1"));
  EXPECT_TRUE(IsLoopbackHost("127.1.2.3"));
  EXPECT_TRUE(IsLoopbackHost("::1"));
  EXPECT_TRUE(IsLoopbackHost("localhost"));
  EXPECT_FALSE(IsLoopbackHost("0.0.0.0"));
  EXPECT_FALSE(IsLoopbackHost("10.0.0.1"));
  EXPECT_FALSE(IsLoopbackHost("1270.0.0.1"));
}

TEST(LiveStatus, WaitersSeeEveryPublishAndStop) {
  LiveStatus live;
  EXPECT_EQ(live.Get().version, 0u);
  std::thread publisher([&] {
    for (int g = 0; g < 50; ++g) {
      LiveSnapshot s;
      s.generation = g;
      live.Publish(s);
    }
  });
  uint64_t seen = 0;
  while (seen < 50) {
    ASSERT_TRUE(live.WaitNewer(seen, std::chrono::seconds(10)));
    const LiveSnapshot s = live.Get();
    EXPECT_GT(s.version, seen);
    EXPECT_EQ(s.generation, static_cast<int>(s.version) - 1);
    seen = s.version;
  }
  publisher.join();
  std::thread stopper([&] {
    live.Stop();
  });
  EXPECT_FALSE(live.WaitNewer(seen, std::chrono::seconds(30)));  // woken, not timed out
  stopper.join();
}

}  // namespace
}  // namespace molecube
