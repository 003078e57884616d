// A lab's acquisition loop publishing surface EMG to myofemd, in C++ through myofem's msgs/
// layer (RAII participant and writers, the contract's QoS profiles and topic names). Replace
// read_adc() with your device's driver call.
//
//   run: CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml
//        build/msgs/examples/myofem_emg_publisher_cpp emg0 10 0   (stream, seconds, domain)

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "msgs/topics.hpp"

namespace {

constexpr int kChannels = 2, kRateHz = 2000, kBlock = 20;  // 10 ms per frame

// Stand-in for the device: kBlock x kChannels samples, channel-interleaved, volts.
void read_adc(std::array<float, kBlock * kChannels>& out, long first_sample) {
  for (int i = 0; i < kBlock; ++i)
    for (int c = 0; c < kChannels; ++c) {
      const double t = static_cast<double>(first_sample + i) / kRateHz;
      const double envelope = 0.5 - 0.5 * std::cos(2 * M_PI * 0.25 * t);
      out[i * kChannels + c] =
          static_cast<float>(1e-3 * envelope * std::sin(2 * M_PI * (80.0 + 40 * c) * t));
    }
}

}  // namespace

int main(int argc, char** argv) {
  namespace msgs = myofem::msgs;
  const std::string stream = argc > 1 ? argv[1] : "emg0";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10.0;
  try {
    const uint32_t domain = argc > 3 ? static_cast<uint32_t>(std::atoi(argv[3])) : 0;
    msgs::Participant participant({domain, ""});  // the config: CYCLONEDDS_URI
    msgs::Writer<msgs::EmgFrame> frames(participant, msgs::emg_topic(stream),
                                        msgs::QosProfile::kEmg);
    msgs::Writer<msgs::EmgStreamInfo> info_writer(participant, msgs::emg_info_topic(stream),
                                                  msgs::QosProfile::kLatched);
    std::array<char*, kChannels> labels = {const_cast<char*>("biceps"),
                                           const_cast<char*>("triceps")};
    msgs::EmgStreamInfo info{};
    info.stream = msgs::borrow(stream);
    info.sample_rate_hz = kRateHz;
    info.channel_count = kChannels;
    msgs::borrow(info.channel_labels, labels.data(), labels.size());
    info.units = const_cast<char*>("V");
    info.device = const_cast<char*>("example C++ acquisition loop");
    info_writer.write(info);

    // Frames written before a reader has matched are gone (volatile): wait up to 5 s for one.
    for (int i = 0; i < 500 && frames.matched_readers() == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));

    std::array<float, kBlock * kChannels> samples{};
    msgs::EmgFrame frame{};
    frame.sample_rate_hz = kRateHz;
    frame.channel_count = kChannels;
    msgs::borrow(frame.samples, samples.data(), samples.size());
    // Source time from the sample counter: frames are exactly contiguous on the stream's clock.
    const int64_t t_start_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count();
    const auto start = std::chrono::steady_clock::now();
    const long total = static_cast<long>(seconds * kRateHz / kBlock);
    long failed = 0;
    for (long k = 0; k < total; ++k) {
      std::this_thread::sleep_until(
          start + std::chrono::nanoseconds((k + 1) * kBlock * 1'000'000'000LL / kRateHz));
      read_adc(samples, k * kBlock);
      frame.seq = static_cast<uint64_t>(k);
      frame.t0_ns = t_start_ns + k * kBlock * 1'000'000'000LL / kRateHz;
      if (!frames.write(frame)) ++failed;  // counted, never fatal: the next block goes out
    }
    frames.wait_for_acks(2'000'000'000);
    std::printf("published %ld frames on %s (%ld writes failed)\n", total, frames.topic().c_str(),
                failed);
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem_emg_publisher_cpp: %s\n", e.what());
    return 1;
  }
}
