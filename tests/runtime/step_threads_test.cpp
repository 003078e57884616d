#include "runtime/step_threads.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace myofem {
namespace {

TEST(StepThreads, RunsEveryTaskExactlyOnceJobAfterJob) {
  for (int threads : {1, 2}) {
    StepThreads pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    std::vector<std::atomic<int>> runs(9);
    for (int job = 0; job < 20000; ++job) {
      const int count = job % 9 + 1;
      for (int i = 0; i < count; ++i) runs[i].store(0);
      pool.run(count, [&](int task) { runs[task].fetch_add(1); });
      for (int i = 0; i < count; ++i)
        ASSERT_EQ(runs[i].load(), 1) << "threads " << threads << " job " << job << " task " << i;
    }
  }
}

TEST(StepThreads, TheWorkerTakesPartInLongTasks) {
  StepThreads pool(2);
  std::atomic<int> on_caller{0}, elsewhere{0};
  const std::thread::id caller = std::this_thread::get_id();
  for (int job = 0; job < 200; ++job)
    pool.run(2, [&](int) {
      volatile double sink = 0;
      for (int i = 0; i < 200000; ++i) sink = sink + i;
      (std::this_thread::get_id() == caller ? on_caller : elsewhere).fetch_add(1);
    });
  EXPECT_EQ(on_caller + elsewhere, 400);
  EXPECT_GT(elsewhere.load(), 0);
}

TEST(StepThreads, RefusesAThreadCountItDoesNotHave) {
  EXPECT_THROW(StepThreads(0), std::invalid_argument);
  EXPECT_THROW(StepThreads(3), std::invalid_argument);
  EXPECT_GE(StepThreads::machine_default(), 1);
  EXPECT_LE(StepThreads::machine_default(), 2);
}

}  // namespace
}  // namespace myofem
