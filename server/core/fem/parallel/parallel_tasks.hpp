#pragma once
// How the core runs a step's independent pieces on two cores without owning a thread: the host
// supplies a ParallelTasks (docs/design.md, "The core's second thread is the host's"). The core
// splits its work into a fixed partition and reduces the pieces in a fixed order, so a result is
// the same bits with one thread or two, whatever the threads' timing.

#include <type_traits>

namespace myofem {

/// A non-owning reference to a callable `void(int task)`, cheap to copy and never allocating
/// (a lambda's address and a trampoline). The callable must outlive the reference.
class TaskRef {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, TaskRef>>>
  TaskRef(const F& f)  // NOLINT(google-explicit-constructor): passed as a lambda
      : self_(&f),
        call_([](const void* self, int task) { (*static_cast<const F*>(self))(task); }) {}
  void operator()(int task) const { call_(self_, task); }

 private:
  const void* self_;
  void (*call_)(const void*, int);
};

/// Runs tasks 0 .. count-1 of one step, concurrently where it has threads.
class ParallelTasks {
 public:
  virtual ~ParallelTasks() = default;
  /// Threads that run tasks at once (the caller's included), >= 1.
  virtual int threads() const = 0;
  /// Calls task(i) for every i in [0, count) and returns when all have returned. The tasks
  /// must be independent (no task reads what another writes) and must not throw. Does not
  /// allocate, log or block on I/O: it runs inside the step.
  virtual void run(int count, TaskRef task) = 0;
};

/// The caller's thread alone: tasks in index order.
class InlineTasks final : public ParallelTasks {
 public:
  int threads() const override { return 1; }
  void run(int count, TaskRef task) override {
    for (int i = 0; i < count; ++i) task(i);
  }
};

/// The process-wide InlineTasks, the default wherever no host pool is given.
ParallelTasks& inline_tasks();

}  // namespace myofem
