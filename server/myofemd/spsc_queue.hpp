#pragma once
// A bounded single-producer single-consumer ring of preallocated slots (the real-time rules,
// docs/design.md: EMG enters the step loop through one). The producer fills a slot in place and
// publishes it; the consumer reads it in place and releases it: no copies of the slot type, no
// allocation after construction, no locks.

#include <atomic>
#include <cstddef>
#include <vector>

namespace myofem::daemon {

template <typename Slot>
class SpscQueue {
 public:
  /// `capacity` slots, each built by `make()` (so slots can own buffers sized at start-up).
  template <typename Make>
  SpscQueue(size_t capacity, Make&& make) : slots_(capacity) {
    for (Slot& s : slots_) s = make();
  }
  explicit SpscQueue(size_t capacity) : slots_(capacity) {}

  /// Producer: the next free slot, or nullptr when the queue is full.
  Slot* begin_push() {
    const size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == slots_.size()) return nullptr;
    return &slots_[head % slots_.size()];
  }
  /// Producer: publishes the slot begin_push() returned.
  void end_push() {
    head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  /// Consumer: the oldest published slot, or nullptr when empty.
  Slot* front() {
    const size_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) return nullptr;
    return &slots_[tail % slots_.size()];
  }
  /// Consumer: releases the slot front() returned.
  void pop() { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  size_t capacity() const { return slots_.size(); }

 private:
  std::vector<Slot> slots_;
  alignas(64) std::atomic<size_t> head_{0};  // written by the producer only
  alignas(64) std::atomic<size_t> tail_{0};  // written by the consumer only
};

}  // namespace myofem::daemon
