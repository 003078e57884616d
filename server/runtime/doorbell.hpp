#pragma once
// A wake-up between threads that shares no lock: a counter and a futex. ring() never blocks
// and never allocates (one atomic add and a FUTEX_WAKE system call), so the real-time step
// thread may ring the publisher's bell; wait() sleeps until a ring or a deadline.

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <ctime>

namespace myofem {

class Doorbell {
 public:
  /// The counter before a check; pass it to wait() to sleep only if nothing rang since.
  uint32_t ticket() const { return count_.load(std::memory_order_acquire); }

  void ring() {
    count_.fetch_add(1, std::memory_order_release);
    syscall(SYS_futex, &count_, FUTEX_WAKE_PRIVATE, 1, nullptr, nullptr, 0);
  }

  /// Sleeps until ring() after `ticket` was taken, or `timeout_ns` passes (spurious wake-ups
  /// possible: callers re-check their condition).
  void wait(uint32_t ticket, int64_t timeout_ns) {
    if (timeout_ns <= 0) return;
    timespec ts{static_cast<time_t>(timeout_ns / 1000000000),
                static_cast<long>(timeout_ns % 1000000000)};
    syscall(SYS_futex, &count_, FUTEX_WAIT_PRIVATE, ticket, &ts, nullptr, 0);
  }

 private:
  std::atomic<uint32_t> count_{0};
  static_assert(sizeof(std::atomic<uint32_t>) == 4, "the futex word is 32 bits");
};

}  // namespace myofem
