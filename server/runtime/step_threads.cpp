#include "runtime/step_threads.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace myofem {
namespace {

// How long an idle worker spins before it sleeps on a futex. Short: the caller never waits for
// a sleeping worker (it claims the tasks itself), and a spinning worker takes the core from
// the daemon's refresh thread (50 us: 1.11 ms per paper-muscle step; 5 us: 1.03 ms).
constexpr auto kSpinBeforeSleep = std::chrono::microseconds(5);
// Pause instructions between two clock reads while spinning.
constexpr int kPausesPerClockRead = 64;

inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// A job in one word: generation (bits 32-63), task count (16-31), next task to claim (0-15).
constexpr std::uint64_t job_word(std::uint32_t generation, int count) {
  return static_cast<std::uint64_t>(generation) << 32 | static_cast<std::uint64_t>(count) << 16;
}
constexpr std::uint32_t generation_of(std::uint64_t word) {
  return static_cast<std::uint32_t>(word >> 32);
}
constexpr int count_of(std::uint64_t word) { return static_cast<int>((word >> 16) & 0xffff); }
constexpr int index_of(std::uint64_t word) { return static_cast<int>(word & 0xffff); }
constexpr int kMaxTasks = 0xffff;

}  // namespace

StepThreads::StepThreads(int threads) {
  if (threads != 1 && threads != 2)
    throw std::invalid_argument("fem.threads must be 1 or 2 (got " + std::to_string(threads) + ")");
  if (threads == 2) worker_ = std::thread([this] { work(); });
}

StepThreads::~StepThreads() {
  if (!worker_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  posted_.fetch_add(1, std::memory_order_acq_rel);
  posted_.notify_one();
  worker_.join();
}

int StepThreads::machine_default() {
  const unsigned hw = std::thread::hardware_concurrency();
  return hw >= 2 ? 2 : 1;
}

int StepThreads::machine_default_beside_one() {
  return std::thread::hardware_concurrency() >= 3 ? 2 : 1;
}

void StepThreads::run(int count, TaskRef task) {
  if (!worker_.joinable() || count <= 1 || count > kMaxTasks) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  task_ = &task;
  done_.store(0, std::memory_order_relaxed);
  const std::uint32_t generation = posted_.load(std::memory_order_relaxed) + 1;
  claim_.store(job_word(generation, count), std::memory_order_release);
  posted_.store(generation, std::memory_order_release);
  posted_.notify_one();
  run_claimed(generation);
  while (done_.load(std::memory_order_acquire) < count) cpu_pause();
}

void StepThreads::run_claimed(std::uint32_t generation) {
  // A task claimed is one the caller waits for, so task_ stays this job's until it is done.
  std::uint64_t c = claim_.load(std::memory_order_acquire);
  while (generation_of(c) == generation && index_of(c) < count_of(c)) {
    if (!claim_.compare_exchange_weak(c, c + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire))
      continue;
    (*task_)(index_of(c));
    done_.fetch_add(1, std::memory_order_release);
    c = claim_.load(std::memory_order_acquire);
  }
}

void StepThreads::work() {
  // Generation 0, the one before any job, not posted_'s value when this thread starts: a
  // thread that starts late may find jobs and even the destructor's stop posted, and must not
  // then wait for a change that has already happened (the destructor's join hung so, in
  // StepThreads.RunsEveryTaskExactlyOnceJobAfterJob, whose caller ran all 20000 jobs alone).
  std::uint32_t seen = 0;
  while (true) {
    auto spin_until = std::chrono::steady_clock::now() + kSpinBeforeSleep;
    std::uint32_t now = seen;
    while ((now = posted_.load(std::memory_order_acquire)) == seen) {
      for (int i = 0; i < kPausesPerClockRead; ++i) cpu_pause();
      if (std::chrono::steady_clock::now() > spin_until) {
        posted_.wait(seen, std::memory_order_acquire);
        spin_until = std::chrono::steady_clock::now() + kSpinBeforeSleep;
      }
    }
    seen = now;
    if (stop_.load(std::memory_order_acquire)) return;
    run_claimed(seen);
  }
}

}  // namespace myofem
