#pragma once
// The thread that does the solvers' work off the step (BackgroundRefresh: the preconditioner
// refactorisations a step asks for and a later step swaps in), for every muscle of a host.
// A step thread rings bell() when its simulator has work pending; the worker runs it on its own
// core and sleeps again. At normal priority: a late factor leaves the step on a stale one,
// whose extra CG iterations cost more than the share of a core the refresh takes (measured:
// SCHED_IDLE made 40 of 60 swaps late at 2 ms steps; a 0.15 s lag instead pushed the p99
// latency from 9 to 66 ms).

#include <atomic>
#include <thread>
#include <vector>

#include "fem/solve/background_refresh.hpp"
#include "runtime/doorbell.hpp"

namespace myofem {

class RefreshWorker {
 public:
  RefreshWorker() = default;
  /// Stops and joins the thread.
  ~RefreshWorker();
  RefreshWorker(const RefreshWorker&) = delete;
  RefreshWorker& operator=(const RefreshWorker&) = delete;

  /// One more solver's work to do. @pre not started; `work` outlives the worker's thread.
  void add(BackgroundRefresh& work);
  /// Starts the thread (once every solver is added: it reads the list without a lock).
  void start();
  /// Stops and joins the thread (idempotent); work still pending is left to the solvers.
  void stop();
  /// What a step thread rings when its solver has work pending (real-time safe: ring() never
  /// blocks). Without a ring the worker still looks every `kPollNs`.
  Doorbell* bell() { return &bell_; }
  /// Work items done so far (any thread).
  long runs() const { return runs_.load(std::memory_order_relaxed); }

  static constexpr int64_t kPollNs = 100'000'000;  ///< 100 ms

 private:
  void loop();

  std::vector<BackgroundRefresh*> work_;
  Doorbell bell_;
  std::atomic<bool> stop_{false};
  std::atomic<long> runs_{0};
  std::thread thread_;
};

}  // namespace myofem
