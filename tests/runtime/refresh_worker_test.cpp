// The daemon's refresh worker: it runs a solver's pending work when rung (or on its poll), off
// the ringing thread, and a muscle whose factors it refreshes steps as the inline run does, bit
// for bit (the swap waits for a late factor: LateFactor::kWait).
#include "runtime/refresh_worker.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "sim/muscle_simulator.hpp"
#include "sim/paper_muscle.hpp"

namespace myofem {
namespace {

// Work requested by a flag; records the thread that ran it.
class FlagWork final : public BackgroundRefresh {
 public:
  void request() { requested_.store(true, std::memory_order_release); }
  bool pending() const override { return requested_.load(std::memory_order_acquire); }
  bool in_flight() const override { return pending(); }
  bool run_pending() override {
    if (!requested_.load(std::memory_order_acquire)) return false;
    ran_on_ = std::this_thread::get_id();
    done_.fetch_add(1, std::memory_order_release);
    requested_.store(false, std::memory_order_release);
    return true;
  }
  PreconditionerCounts counts() const override { return {}; }
  int done() const { return done_.load(std::memory_order_acquire); }
  std::thread::id ran_on() const { return ran_on_; }

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> done_{0};
  std::thread::id ran_on_;
};

// Waits (up to 30 s, a busy machine's worst) for `done`.
template <class F>
bool eventually(F done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(RefreshWorker, RunsEachSolversPendingWorkOnItsOwnThreadWhenRung) {
  FlagWork a, b;
  RefreshWorker worker;
  worker.add(a);
  worker.add(b);
  worker.start();
  EXPECT_THROW(worker.add(a), std::logic_error);  // the list is the thread's once started
  a.request();
  worker.bell()->ring();
  ASSERT_TRUE(eventually([&] { return a.done() == 1; }));
  EXPECT_NE(a.ran_on(), std::this_thread::get_id());
  EXPECT_EQ(b.done(), 0);  // nothing asked of it
  b.request();
  a.request();
  worker.bell()->ring();
  ASSERT_TRUE(eventually([&] { return a.done() == 2 && b.done() == 1; }));
  EXPECT_TRUE(eventually([&] { return worker.runs() == 3; }));
  // Unrung, pending work is still found on the worker's poll.
  a.request();
  ASSERT_TRUE(eventually([&] { return a.done() == 3; }));
  worker.stop();
  worker.stop();  // idempotent
  a.request();
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * RefreshWorker::kPollNs / 1'000'000));
  EXPECT_EQ(a.done(), 3);  // stopped: nothing runs any more
}

TEST(RefreshWorker, AMuscleRefreshedByItStepsAsTheInlineRunBitForBit) {
  const auto drive = [](MuscleSimulator& sim, int k) {
    return sim.step(k % 200 < 100 ? 0.9 : 0.05);  // bursts: the CG slows, refreshes follow
  };
  SimulatorConfig config;  // refresh_lag_s 30 ms, late_factor kWait
  MuscleSimulator inline_sim(make_paper_definition(), config),
      hosted(make_paper_definition(), config);
  RefreshWorker worker;
  worker.add(hosted.background());
  worker.start();
  for (int k = 0; k < 300; ++k) {  // two bursts: a refresh at each onset at least
    const MuscleOutputs a = drive(inline_sim, k);
    const MuscleOutputs& b = drive(hosted, k);
    if (hosted.background().pending()) worker.bell()->ring();  // as the step loop does
    ASSERT_TRUE(a.report.ok && b.report.ok) << k;
    ASSERT_EQ(a.force, b.force) << "step " << k;
    ASSERT_EQ(a.report.solve.iterations, b.report.solve.iterations) << "step " << k;
  }
  worker.stop();
  const PreconditionerCounts c = hosted.background().counts();
  EXPECT_GE(c.refreshes, 2);
  EXPECT_EQ(c.refreshes, inline_sim.background().counts().refreshes);
  // The factors swapped in were the worker's, unless a swap came before it was done and
  // factorised inline (counted then as a wait or as no run of the worker's).
  EXPECT_GE(worker.runs() + c.waits, 1);
}

}  // namespace
}  // namespace myofem
