// myofem-synth: synthetic surface EMG - 20-450 Hz Gaussian noise whose amplitude follows an
// activation profile (bursts, ramp, sine, plateau at MVC), powerline interference, movement
// artefacts, a noise floor; seeded, so the same options give the same samples. Written as CSV
// or EDF, or published live as EmgFrame_s. Its defaults are the bundled sample recording.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <vector>

#include "clients/common/client_options.hpp"
#include "common/build_info.hpp"
#include "formats/emg_recording.hpp"
#include "formats/synthetic_emg.hpp"
#include "msgs/topics.hpp"

namespace myofem::clients {
namespace {

int publish(const io::EmgRecording& rec, const std::string& stream, int frame_samples, bool loop,
            double wait_s, const msgs::DomainSettings& domain) {
  msgs::Participant p(resolve_domain(domain));
  msgs::Writer<msgs::EmgFrame> writer(p, msgs::emg_topic(stream), msgs::QosProfile::kEmg);
  msgs::Writer<msgs::EmgStreamInfo> info_writer(p, msgs::emg_info_topic(stream),
                                                msgs::QosProfile::kLatched);
  std::vector<char*> labels;
  for (const auto& c : rec.channels) labels.push_back(msgs::borrow(c));
  msgs::EmgStreamInfo info{};
  info.stream = msgs::borrow(stream);
  info.sample_rate_hz = rec.sample_rate_hz;
  info.channel_count = static_cast<uint32_t>(rec.channels.size());
  msgs::borrow(info.channel_labels, labels.data(), labels.size());
  info.units = const_cast<char*>("V");
  info.device = const_cast<char*>("myofem-synth");
  info_writer.write(info);
  const int64_t until = monotonic_ns() + static_cast<int64_t>(wait_s * 1e9);
  while (writer.matched_readers() == 0 && monotonic_ns() < until)
    sleep_until_ns(monotonic_ns() + 10'000'000);
  const size_t nc = rec.channels.size(), n = rec.sample_count();
  const double fs = rec.sample_rate_hz;
  std::vector<float> buf(static_cast<size_t>(frame_samples) * nc);
  uint64_t seq = 0;
  const int64_t start = monotonic_ns();
  long total = 0;
  for (long pass = 0; pass == 0 || loop; ++pass) {
    for (size_t i = 0; i < n; i += frame_samples) {
      const size_t m = std::min<size_t>(frame_samples, n - i);
      const long first = pass * static_cast<long>(n) + static_cast<long>(i);
      sleep_until_ns(start +
                     std::llround(static_cast<double>(first + static_cast<long>(m)) / fs * 1e9));
      for (size_t s = 0; s < m; ++s)
        for (size_t c = 0; c < nc; ++c) buf[s * nc + c] = static_cast<float>(rec.data[c][i + s]);
      msgs::EmgFrame f{};
      f.seq = seq++;
      f.t0_ns = std::llround(static_cast<double>(first) / fs * 1e9);
      f.sample_rate_hz = fs;
      f.channel_count = static_cast<uint32_t>(nc);
      msgs::borrow(f.samples, buf.data(), m * nc);
      writer.write(f);
      total += static_cast<long>(m);
    }
  }
  writer.wait_for_acks(5'000'000'000);
  std::printf("published %llu frames (%ld samples x %zu channels) on %s\n",
              static_cast<unsigned long long>(seq), total, nc, writer.topic().c_str());
  return 0;
}

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  using namespace myofem;
  io::SyntheticEmgParams p;
  std::string out, stream, profile = "bursts";
  int frame_samples = 20;
  bool loop = false;
  double wait_s = 10;
  msgs::DomainSettings domain;
  CLI::App app{"myofem-synth: synthetic surface EMG to CSV, EDF or live DDS"};
  app.set_version_flag("--version", myofem::version_text("myofem-synth"));
  app.add_option("--out", out, "Write a recording: .csv or .edf");
  app.add_option("--publish", stream, "Publish live at real time on rt/myofem/emg/<stream>");
  app.add_option("--profile", profile,
                 "bursts | ramp | sine | plateau | agonist-antagonist (2+ channels: a joint's "
                 "two sides, alternating)")
      ->capture_default_str();
  app.add_option("--level", p.level, "ramp/sine/plateau peak, fraction of MVC")
      ->capture_default_str();
  app.add_option("--sine-hz", p.sine_hz, "sine profile frequency (Hz)")->capture_default_str();
  app.add_option("--duration", p.duration_s, "Length of the recording (s)")->capture_default_str();
  app.add_option("--rate", p.sample_rate_hz, "Sample rate (Hz, >= 1000)")->capture_default_str();
  app.add_option("--channels", p.channels, "Channels (independent noise, one profile)")
      ->capture_default_str();
  app.add_option("--mvc-rms", p.mvc_rms_v, "V RMS at full activation")->capture_default_str();
  app.add_option("--powerline-hz", p.powerline_hz, "Powerline frequency (Hz): 50 or 60")
      ->capture_default_str();
  app.add_option("--powerline-v", p.powerline_v, "V amplitude (0: none)")->capture_default_str();
  app.add_option("--artifacts-per-min", p.artifacts_per_min, "Movement artefacts per minute")
      ->capture_default_str();
  app.add_option("--artifact-v", p.artifact_v, "V amplitude of each artefact")
      ->capture_default_str();
  app.add_option("--seed", p.seed, "Random seed")->capture_default_str();
  app.add_option("--frame-samples", frame_samples, "--publish: samples per channel per frame")
      ->capture_default_str();
  app.add_flag("--loop", loop, "--publish: start again at the end");
  app.add_option("--wait", wait_s, "--publish: seconds to wait for a reader")
      ->capture_default_str();
  clients::add_domain_options(app, &domain);
  try {
    app.parse(argc, argv);
    const std::map<std::string, io::EmgProfile> profiles = {
        {"bursts", io::EmgProfile::kBursts},
        {"ramp", io::EmgProfile::kRamp},
        {"sine", io::EmgProfile::kSine},
        {"plateau", io::EmgProfile::kPlateau},
        {"agonist-antagonist", io::EmgProfile::kAgonistAntagonist}};
    if (!profiles.count(profile))
      throw std::invalid_argument("--profile '" + profile +
                                  "': accepted bursts, ramp, sine, plateau, agonist-antagonist");
    p.profile = profiles.at(profile);
    if (out.empty() == stream.empty())
      throw std::invalid_argument("give one of --out FILE or --publish STREAM");
    if (!stream.empty() && !msgs::valid_name(stream))
      throw std::invalid_argument("--publish '" + stream + "': accepted " +
                                  std::string(msgs::kNameRule));
    if (frame_samples < 1 || frame_samples > 4096)
      throw std::invalid_argument("--frame-samples: accepted 1..4096");
    const io::EmgRecording rec = io::synthesize_emg(p);
    if (!stream.empty()) return clients::publish(rec, stream, frame_samples, loop, wait_s, domain);
    const std::string ext = std::filesystem::path(out).extension();
    if (ext == ".csv")
      io::write_emg_csv(out, rec);
    else if (ext == ".edf")
      io::write_emg_edf(out, rec);
    else
      throw std::invalid_argument("--out " + out + ": accepted .csv or .edf");
    std::printf("wrote %s: %zu samples x %zu channels at %g Hz (%s, seed %llu)\n", out.c_str(),
                rec.sample_count(), rec.channels.size(), rec.sample_rate_hz, profile.c_str(),
                static_cast<unsigned long long>(p.seed));
    return 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem-synth: error: %s\n", e.what());
    return 1;
  }
}
