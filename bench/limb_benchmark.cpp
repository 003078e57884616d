// A limb's step: config/limb-paper.yaml (two of the paper's muscles on one hinge, 7128 tets and
// 61 fibers each), driven by a synthetic agonist-antagonist EMG, isometric; its muscles on one
// thread, or one per core (LimbDriver::set_tasks).
//
//   build/bench/limb_benchmark --benchmark_filter=PaperPair

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "formats/synthetic_emg.hpp"
#include "limb/limb_driver.hpp"
#include "runtime/step_threads.hpp"
#include "setup/limb_config.hpp"

namespace myofem {
namespace {

void BM_PaperPairLimb(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const io::LimbConfig cfg =
      io::load_limb_config(std::string(MYOFEM_SOURCE_DIR) + "/config/limb-paper.yaml");
  io::SyntheticEmgParams synth;
  synth.profile = io::EmgProfile::kAgonistAntagonist;
  synth.channels = 2;
  const io::EmgRecording rec = io::synthesize_emg(synth);
  LimbDefinition limb = io::load_limb(cfg, rec.channels);
  for (size_t k = 0; k < limb.muscles.size(); ++k) {
    const std::vector<double>& x = rec.data[limb.muscles[k].emg_channel];
    limb.muscles[k].emg = cfg.muscles[k].run.emg;
    limb.muscles[k].emg.mvc =
        calibrate_mvc(limb.muscles[k].emg, rec.sample_rate_hz, x, 0, x.size());
  }
  LimbDriver driver(limb, rec.sample_rate_hz, 2);
  StepThreads pool(threads);
  driver.set_tasks(pool);
  driver.begin_timeline(0);
  size_t n = 0;
  float sample[2];
  const auto step = [&] {
    while (!driver.step_due()) {
      if (n == rec.sample_count()) n = 0;  // loop the recording (the schedule goes on)
      sample[0] = static_cast<float>(rec.data[0][n]);
      sample[1] = static_cast<float>(rec.data[1][n]);
      driver.feed(sample);
      ++n;
    }
    return driver.step().ok;
  };
  // Into the recording's first contractions before timing (warm start, first factors).
  for (int i = 0; i < 1500; ++i) step();
  long timed = 0;
  for (auto _ : state) {
    if (!step()) {
      state.SkipWithError("step failed");
      break;
    }
    ++timed;
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(timed), benchmark::Counter::kIsRate);
  state.counters["muscles"] = static_cast<double>(driver.muscle_count());
}
BENCHMARK(BM_PaperPairLimb)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0)
    ->UseRealTime();

}  // namespace
}  // namespace myofem

BENCHMARK_MAIN();
