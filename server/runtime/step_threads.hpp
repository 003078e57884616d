#pragma once
// The host's threads for a step's parallel parts (fem/parallel/parallel_tasks.hpp): the calling
// thread and at most one worker. Tasks are claimed one at a time, so a worker that is slow to wake
// costs nothing (the caller runs the tasks itself); which thread runs a task never changes what
// it computes, so results do not depend on the threads' timing.

#include <atomic>
#include <cstdint>
#include <thread>

#include "fem/parallel/parallel_tasks.hpp"

namespace myofem {

class StepThreads final : public ParallelTasks {
 public:
  /// @param threads 1 (the caller alone) or 2 (one worker thread, started here).
  /// @throws std::invalid_argument for another count.
  explicit StepThreads(int threads);
  ~StepThreads() override;
  StepThreads(const StepThreads&) = delete;
  StepThreads& operator=(const StepThreads&) = delete;

  int threads() const override { return worker_.joinable() ? 2 : 1; }
  /// Runs the tasks on the caller and the worker; returns when all are done. Spins while
  /// waiting for the worker's last task (the wait is one task at most). Does not allocate.
  void run(int count, TaskRef task) override;

  /// What `fem.threads` defaults to offline: the machine's hardware threads, at most 2.
  static int machine_default();
  /// The same for a host that keeps one core for another busy thread (the daemon's
  /// preconditioner refresh): 2 only where the machine has 3 or more.
  static int machine_default_beside_one();

 private:
  void work();
  /// Claims and runs tasks of job `generation` until none is left or the job is gone.
  void run_claimed(std::uint32_t generation);

  // The current job: its generation, task count and next task index in one word.
  std::atomic<std::uint64_t> claim_{0};
  std::atomic<std::uint32_t> posted_{0};  // generation of the newest job; worker waits on it
  std::atomic<int> done_{0};              // tasks of the current job finished
  std::atomic<bool> stop_{false};
  // Written by run() before the job is posted; read by a thread only after it claims a task.
  const TaskRef* task_ = nullptr;
  std::thread worker_;
};

}  // namespace myofem
