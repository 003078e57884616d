#pragma once
// A solver's work that may run off the step: a preconditioner refactorisation one solve asks
// for and a later solve swaps in (PcgSolver's deferred refresh). The interface a host sees:
// the step thread solves and rings, one other thread (runtime/RefreshWorker) calls
// run_pending(); nothing else of the solver is shared between them.

namespace myofem {

/// What a solver's preconditioner did so far.
struct PreconditionerCounts {
  long refreshes = 0;   ///< factors swapped in, off the step or inline
  long late_swaps = 0;  ///< swaps that came after their step (the refresh thread was late)
  long waits = 0;       ///< swaps that waited for the refresh thread (LateFactor::kWait)
};

class BackgroundRefresh {
 public:
  virtual ~BackgroundRefresh() = default;
  /// Work is requested and not yet started (any thread).
  virtual bool pending() const = 0;
  /// Work is requested or under way, not yet ready (any thread).
  virtual bool in_flight() const = 0;
  /// Does the requested work on the calling thread, which must not be the solving one;
  /// returns false when none was requested. One thread at a time.
  virtual bool run_pending() = 0;
  /// The solving thread's counters (read by that thread).
  virtual PreconditionerCounts counts() const = 0;
};

/// A solver with nothing to do off the step: never pending, counts all zero.
class NoBackgroundRefresh final : public BackgroundRefresh {
 public:
  bool pending() const override { return false; }
  bool in_flight() const override { return false; }
  bool run_pending() override { return false; }
  PreconditionerCounts counts() const override { return {}; }
};

}  // namespace myofem
