// The stop request the programs' loops share with their signal handlers: a
// request is seen by the flag and wakes a poll on the token's fd at once;
// SIGINT and SIGTERM request the token of the live StopOnSignals, and
// the one it replaced again once it goes.
#include "common/stop_token.h"

#include <csignal>

#include <gtest/gtest.h>
#include <poll.h>

namespace molecube {
namespace {

bool Readable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, 0) == 1 && (p.revents & POLLIN) != 0;
}

TEST(StopToken, ARequestIsSeenAndWakesAPollOnItsFd) {
  StopToken token;
  EXPECT_FALSE(token.requested());
  EXPECT_FALSE(Readable(token.wake_fd()));
  token.Request();
  EXPECT_TRUE(token.requested());
  EXPECT_TRUE(Readable(token.wake_fd()));
  token.Drain();
  EXPECT_FALSE(Readable(token.wake_fd()));
  EXPECT_TRUE(token.requested()) << "draining the wake-ups does not take the request back";
}

TEST(StopToken, SignalsRequestTheTokenOfTheLiveGuardOnly) {
  StopToken outer, inner;
  {
    const StopOnSignals outer_signals(outer);
    {
      const StopOnSignals inner_signals(inner);
      ASSERT_EQ(std::raise(SIGTERM), 0);
      EXPECT_TRUE(inner.requested());
      EXPECT_FALSE(outer.requested());
    }
    ASSERT_EQ(std::raise(SIGINT), 0);
    EXPECT_TRUE(outer.requested());
  }
  // No guard left: a signal finds no token, and the process goes on.
  StopToken after;
  ASSERT_EQ(std::raise(SIGTERM), 0);
  EXPECT_FALSE(after.requested());
}

}  // namespace
}  // namespace molecube
