#include "myofemd/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "runtime/doorbell.hpp"

namespace myofem::daemon {
namespace {

TEST(SpscQueue, HoldsCapacitySlotsInOrder) {
  SpscQueue<int> q(3);
  for (int i = 0; i < 3; ++i) {
    int* s = q.begin_push();
    ASSERT_NE(s, nullptr);
    *s = i;
    q.end_push();
  }
  EXPECT_EQ(q.begin_push(), nullptr);  // full
  for (int i = 0; i < 3; ++i) {
    ASSERT_NE(q.front(), nullptr);
    EXPECT_EQ(*q.front(), i);
    q.pop();
  }
  EXPECT_EQ(q.front(), nullptr);
}

TEST(SpscQueue, AMillionItemsCrossThreadsInOrderWithoutLoss) {
  SpscQueue<long> q(64);
  Doorbell bell;
  constexpr long kItems = 1'000'000;
  std::thread producer([&] {
    for (long i = 0; i < kItems;) {
      if (long* s = q.begin_push()) {
        *s = i++;
        q.end_push();
        bell.ring();
      }
    }
  });
  long expected = 0;
  while (expected < kItems) {
    const uint32_t t = bell.ticket();
    while (long* s = q.front()) {
      ASSERT_EQ(*s, expected);
      ++expected;
      q.pop();
    }
    if (expected < kItems) bell.wait(t, 1'000'000);
  }
  producer.join();
  EXPECT_EQ(q.size(), 0u);
}

TEST(Doorbell, WaitReturnsAtTheTimeoutWithoutARing) {
  Doorbell bell;
  const auto t0 = std::chrono::steady_clock::now();
  bell.wait(bell.ticket(), 20'000'000);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(19));
}

TEST(Doorbell, ARingBeforeTheWaitIsNotLost) {
  Doorbell bell;
  const uint32_t t = bell.ticket();
  bell.ring();
  const auto t0 = std::chrono::steady_clock::now();
  bell.wait(t, 5'000'000'000);  // returns at once: the counter moved past the ticket
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
}

}  // namespace
}  // namespace myofem::daemon
