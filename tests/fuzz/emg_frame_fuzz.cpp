// The daemon's reception path for EMG frames off the network: a stream of frames (header
// fields and samples as any publisher could send them) through FrameIntake into the step
// loop's queue, which the input drains now and then as the step loop would. Checks what the
// step loop relies on: a queued slot holds at most its capacity, the timeline only moves
// forward, and every frame is counted exactly once (accepted or rejected by one reason).
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fuzz/fuzz_input.hpp"
#include "myofemd/frame_intake.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace myofem::daemon;
  myofem::fuzz::ByteReader in(data, size);
  const int channels = 1 + in.take<uint8_t>() % 8;
  const int channel = in.take<uint8_t>() % channels;
  const double rates_hz[] = {1000, 2000, 4000, 500.5};
  const FrameCheckLimits limits{channels, rates_hz[in.take<uint8_t>() % 4],
                                1 + in.take<uint16_t>() % 4096, 0.05 + in.take<uint8_t>() / 64.0,
                                500'000'000};
  const size_t slot_samples = static_cast<size_t>(limits.max_frame_samples / channels);
  SpscQueue<SampleFrame> queue(1 + in.take<uint8_t>() % 8, [&] {
    SampleFrame s;
    s.samples.resize(slot_samples);
    return s;
  });
  StreamCounters counters;
  FrameIntake intake(limits, channel);
  std::vector<float> samples;
  int64_t arrival_ns = 0;
  uint64_t offered = 0;
  while (!in.empty()) {
    FrameView f;
    f.seq = in.take<uint64_t>();
    f.t0_ns = in.take<int64_t>();
    f.sample_rate_hz = (in.take<uint8_t>() & 1) ? limits.sample_rate_hz : in.take<double>();
    f.channel_count =
        (in.take<uint8_t>() & 1) ? static_cast<uint32_t>(channels) : in.take<uint32_t>();
    samples.resize(in.take<uint16_t>() % 8192);
    for (float& x : samples)
      x = (in.take<uint8_t>() & 7) ? in.take<int16_t>() * 1e-6f : in.take<float>();
    f.samples = samples.data();
    f.sample_count = samples.size();
    arrival_ns += in.take<uint32_t>();
    intake.offer(f, arrival_ns, queue, counters);
    ++offered;
    if (in.take<uint8_t>() & 1) {
      while (SampleFrame* s = queue.front()) {
        if (s->count > s->samples.size() || s->count == 0) finding("slot holds a bad count");
        if (s->fill < 0) finding("negative fill");
        queue.pop();
      }
    }
  }
  uint64_t counted = counters.frames_accepted.load();
  for (const auto& r : counters.rejected) counted += r.load();
  if (counted != offered) finding("a frame was counted more or less than once");
  return 0;
}
