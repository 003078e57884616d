// myofem-replay: publishes an EMG recording as EmgFrame_s (and its EmgStreamInfo_) on
// rt/myofem/emg/<stream>, at the recording's pace, N times faster, or as fast as the readers
// acknowledge. Frames carry exactly the file's samples (as float32 volts) and its times; a
// myofem recording (.db) is replayed as the frames it holds, seq, times and samples unchanged.
// With --motion, a motion file (a muscle-tendon length or a joint angle, on the EMG's clock) is
// published beside it on rt/myofem/<muscle>/motion, one sample per frame, each at its own time
// (so before the EMG that completes the step taking it).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include <cstring>
#include <filesystem>

#include "clients/common/client_options.hpp"
#include "clients/common/recording_reader.hpp"
#include "common/build_info.hpp"
#include "formats/emg_recording.hpp"
#include "formats/motion_recording.hpp"
#include "msgs/topics.hpp"

namespace myofem::clients {
namespace {

struct ReplayOptions {
  std::string emg;
  std::string stream = "emg0";
  int frame_samples = 20;
  double speed = 1.0;
  double start_s = 0;
  double duration_s = 0;
  bool loop = false;
  std::vector<std::string> channels;
  double wait_s = 10;
  uint32_t readers = 1;  // matched readers to wait for on each topic
  std::string from;      // a recording's stream
  std::string motion, motion_column, muscle;
  double volts_per_unit = 0;  // of a file in counts or of unstated unit; 0: the file's own
  msgs::DomainSettings domain;
};

// The wire carries volts: a file in another unit is converted by --volts-per-unit, and one
// whose channels say they are not volts ("adu") is refused without it, as is one of unstated
// unit (a CSV) whose samples no amplifier gives in volts (every frame would be refused).
void make_volts(io::EmgRecording* rec, double volts_per_unit) {
  if (volts_per_unit != 0) return io::to_volts(rec, volts_per_unit);
  const std::string not_volts = io::channels_not_in_volts(*rec);
  if (not_volts.empty()) return;
  const std::string advice =
      ", and the wire carries volts: give --volts-per-unit V (the amplifier's volts per file "
      "unit; docs/clients.md)";
  for (size_t c = 0; c < rec->channels.size(); ++c) {
    if (rec->units[c] == "V") continue;
    if (!rec->units[c].empty())
      throw std::invalid_argument(rec->source + ": channel " + std::to_string(c + 1) + " '" +
                                  rec->channels[c] + "' is in '" + rec->units[c] +
                                  "', not a voltage" + advice);
    for (double v : rec->data[c])
      if (!(std::abs(v) <= io::kMaxSampleVolts))
        throw std::invalid_argument(rec->source + ": channel " + std::to_string(c + 1) + " '" +
                                    rec->channels[c] + "' has samples beyond " +
                                    std::to_string(io::kMaxSampleVolts) +
                                    " V, which no amplifier gives in volts (ADC counts?)" + advice);
  }
}

std::vector<int> pick_channels(const io::EmgRecording& rec, const std::vector<std::string>& want) {
  std::vector<int> out;
  if (want.empty()) {
    for (size_t c = 0; c < rec.channels.size(); ++c) out.push_back(static_cast<int>(c));
    return out;
  }
  for (const std::string& w : want) {
    char* end = nullptr;
    const long i = std::strtol(w.c_str(), &end, 10);
    if (end != w.c_str() && *end == 0 && i >= 0 && i < static_cast<long>(rec.channels.size()))
      out.push_back(static_cast<int>(i));
    else
      out.push_back(rec.channel(w));  // throws, listing the channels
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

// The EMG frames of one stream of a myofem recording, in time order.
std::vector<recorded::EmgFrame> read_recorded_frames(RecordingReader& recording,
                                                     std::string* stream) {
  const std::vector<recorded::Topic> topics = recording.topics_of_type("EmgFrame_");
  const std::string want = stream->empty() ? "" : msgs::emg_topic(*stream);
  const recorded::Topic* topic = nullptr;
  for (const recorded::Topic& t : topics)
    if (t.name == want) topic = &t;
  if (want.empty()) {
    if (topics.size() != 1) {
      std::string list;
      for (const auto& t : topics) list += " " + t.name;
      throw std::invalid_argument(recording.path() + ": holds " + std::to_string(topics.size()) +
                                  " EMG streams (" + list + " ): choose one with --from");
    }
    topic = &topics.front();
    *stream = topic->name.substr(std::string("rt/myofem/emg/").size());
  }
  std::vector<recorded::EmgFrame> frames;
  if (topic != nullptr)
    recording.emg_frames(topic->id, [&](const recorded::EmgFrame& f) {
      frames.push_back(f);
      return true;
    });
  if (frames.empty())
    throw std::invalid_argument(recording.path() + ": no frames of " +
                                (topic != nullptr ? topic->name : want));
  return frames;
}

// The motion frames of a myofem recording (schema 3 on), every muscle's, in time order.
std::vector<recorded::MotionFrame> read_recorded_motion(RecordingReader& recording) {
  std::vector<recorded::MotionFrame> frames;
  recording.motion_frames(0, [&](const recorded::MotionFrame& m) {
    frames.push_back(m);
    return true;
  });
  return frames;
}

// The replay's clock, one rule for a recording's frames and a file's, and for their motion
// samples: what lies `played_s` into the replay is due `played_s / speed` after start() (speed
// 0: as fast as the readers take it, never waiting).
class Pacer {
 public:
  explicit Pacer(double speed) : speed_(speed) {}
  void start() { start_ns_ = monotonic_ns(); }
  /// Seconds of wall time since start().
  double elapsed_s() const { return static_cast<double>(monotonic_ns() - start_ns_) * 1e-9; }
  /// Sleeps until `played_s` is due (at once unpaced).
  void wait(double played_s) const {
    if (speed_ > 0) sleep_until_ns(due_ns(played_s));
  }
  /// As wait(), keeping how late it woke (us) for the summary's percentiles.
  void wait_measured(double played_s) {
    if (speed_ <= 0) return;
    const int64_t due = due_ns(played_s);
    sleep_until_ns(due);
    lateness_us_.push_back(static_cast<double>(monotonic_ns() - due) * 1e-3);
  }
  const std::vector<double>& lateness_us() const { return lateness_us_; }

 private:
  int64_t due_ns(double played_s) const {
    return start_ns_ + std::llround(played_s / speed_ * 1e9);
  }
  double speed_;
  int64_t start_ns_ = 0;
  std::vector<double> lateness_us_;
};

// Waits up to `wait_s` while `unmatched()` (frames written before a reader matched would be
// lost), looking every 10 ms.
template <class Unmatched>
void wait_for_readers(Unmatched unmatched, double wait_s) {
  const int64_t wait_until = monotonic_ns() + static_cast<int64_t>(wait_s * 1e9);
  while (unmatched() && monotonic_ns() < wait_until) sleep_until_ns(monotonic_ns() + 10'000'000);
}

// A myofem recording: its frames exactly as recorded (seq, t0, samples), paced by their times;
// its motion frames too, on their own topics, each before the EMG frame that ends after it.
int run_recording(const ReplayOptions& o) {
  if (!o.channels.empty())
    throw std::invalid_argument(
        "--channels selects columns of a CSV or EDF file; a recording's "
        "frames are replayed whole");
  std::string from = o.from;
  RecordingReader recording(o.emg);
  const std::vector<recorded::EmgFrame> frames = read_recorded_frames(recording, &from);
  const std::vector<recorded::MotionFrame> motion = read_recorded_motion(recording);
  msgs::Participant participant(resolve_domain(o.domain));
  msgs::Writer<msgs::EmgFrame> writer(participant, msgs::emg_topic(o.stream),
                                      msgs::QosProfile::kEmg);
  std::map<std::string, msgs::Writer<msgs::MotionFrame>> motion_writers;
  for (const recorded::MotionFrame& m : motion)
    if (!motion_writers.count(m.topic))
      motion_writers.emplace(
          m.topic, msgs::Writer<msgs::MotionFrame>(participant, m.topic, msgs::QosProfile::kEmg));
  size_t next_motion = 0;
  long motion_sent = 0;
  wait_for_readers(
      [&] {
        bool any = writer.matched_readers() < o.readers;
        for (const auto& [topic, w] : motion_writers) any |= w.matched_readers() < o.readers;
        return any;
      },
      o.wait_s);
  const int64_t t_first = frames.front().t0_ns;
  Pacer pacer(o.speed);
  pacer.start();
  long sent = 0, failed = 0;
  for (const recorded::EmgFrame& r : frames) {
    const double frame_s =
        static_cast<double>(r.samples.size() / r.channel_count) / r.sample_rate_hz;
    const int64_t end_ns = r.t0_ns + std::llround(frame_s * 1e9);
    // The motion samples up to this frame's end, each when its last sample was taken.
    for (; next_motion < motion.size() && motion[next_motion].t0_ns <= end_ns; ++next_motion) {
      const recorded::MotionFrame& m = motion[next_motion];
      if (m.t0_ns > t_first)
        pacer.wait(static_cast<double>(m.t0_ns - t_first) * 1e-9 +
                   static_cast<double>(m.values.size() - 1) / m.sample_rate_hz);
      msgs::MotionFrame f{};
      f.seq = m.seq;
      f.t0_ns = m.t0_ns;
      f.sample_rate_hz = m.sample_rate_hz;
      msgs::borrow(f.values, const_cast<float*>(m.values.data()), m.values.size());
      if (!motion_writers.at(m.topic).write(f)) ++failed;
      ++motion_sent;
    }
    pacer.wait_measured(static_cast<double>(r.t0_ns - t_first) * 1e-9 + frame_s);
    msgs::EmgFrame f{};
    f.seq = r.seq;
    f.t0_ns = r.t0_ns;
    f.sample_rate_hz = r.sample_rate_hz;
    f.channel_count = r.channel_count;
    msgs::borrow(f.samples, const_cast<float*>(r.samples.data()), r.samples.size());
    if (!writer.write(f)) ++failed;
    ++sent;
    if (o.speed == 0 && sent % 64 == 0) writer.wait_for_acks(5'000'000'000);
  }
  writer.wait_for_acks(5'000'000'000);
  std::printf(
      "replayed %ld recorded frames of rt/myofem/emg/%s from %s as rt/myofem/emg/%s in %.3f s",
      sent, from.c_str(), o.emg.c_str(), o.stream.c_str(), pacer.elapsed_s());
  if (motion_sent > 0) std::printf(", and %ld recorded motion frames", motion_sent);
  const std::vector<double>& lateness_us = pacer.lateness_us();
  if (!lateness_us.empty())
    std::printf("; pacing lateness p50 %.0f us, p99 %.0f us", percentile(lateness_us, 0.5),
                percentile(lateness_us, 0.99));
  std::printf("\n");
  return failed ? 1 : 0;
}

// The motion file's samples as MotionFrame_s, one per frame, from the last sample at or before
// the EMG's first (the daemon's muscle starts at rest at it, as offline at the file's first).
// Looping, the samples of one EMG pass repeat with times continuing, as the EMG's do.
class MotionPublisher {
 public:
  /// `loop_span_s`: the EMG's span when it loops (s), else 0.
  MotionPublisher(const ReplayOptions& o, const msgs::Participant& participant, double emg_start_s,
                  double loop_span_s)
      : file_(io::read_motion(o.motion, o.motion_column)),
        writer_(participant, msgs::motion_topic(o.muscle), msgs::QosProfile::kEmg) {
    while (first_ + 1 < file_.time_s.size() && file_.time_s[first_ + 1] <= emg_start_s) ++first_;
    next_ = first_;
    if (loop_span_s > 0) {
      per_pass_ = static_cast<size_t>(std::llround(loop_span_s * file_.sample_rate_hz()));
      if (first_ + per_pass_ > file_.value.size())
        throw std::invalid_argument(o.motion +
                                    ": --loop needs the motion to cover the replayed "
                                    "EMG's span (" +
                                    std::to_string(loop_span_s) + " s)");
    }
  }
  const msgs::Writer<msgs::MotionFrame>& writer() const { return writer_; }
  /// Waits until the readers have every sample written (or `timeout_ns` passed).
  void wait_for_acks(int64_t timeout_ns) { writer_.wait_for_acks(timeout_ns); }

  /// Publishes the samples at or before source time `until_s`, each after `wait(its time)`.
  /// @returns the writes that failed.
  template <class Wait>
  long publish_until(double until_s, Wait&& wait) {
    constexpr double kSameTime = 1e-9;  // s: rounding of the file's times, far below a sample
    long failed = 0;
    const double rate = file_.sample_rate_hz();
    // On the file's uniform grid, continuing past its end when looping: the daemon times
    // samples by count and rate, as offline.
    const auto time_of = [&](size_t g) {
      return file_.time_s.front() + static_cast<double>(g) / rate;
    };
    while ((per_pass_ > 0 || next_ < file_.value.size()) && time_of(next_) <= until_s + kSameTime) {
      wait(time_of(next_));
      const size_t sample = per_pass_ > 0 ? first_ + (next_ - first_) % per_pass_ : next_;
      float value = file_.wire_value(sample);
      msgs::MotionFrame f{};
      f.seq = seq_++;
      f.t0_ns = std::llround(time_of(next_) * 1e9);
      f.sample_rate_hz = rate;
      msgs::borrow(f.values, &value, 1);
      if (!writer_.write(f)) ++failed;
      ++next_;
    }
    return failed;
  }
  long sent() const { return static_cast<long>(next_ - first_); }

 private:
  io::MotionRecording file_;
  msgs::Writer<msgs::MotionFrame> writer_;
  size_t first_ = 0;     // the file's sample the replay starts at
  size_t next_ = 0;      // the next sample on the grid (past the file's end when looping)
  size_t per_pass_ = 0;  // samples of one EMG pass when looping, else 0
  uint64_t seq_ = 0;
};

int run(const ReplayOptions& o) {
  if (!o.motion.empty() && !msgs::valid_name(o.muscle))
    throw std::invalid_argument(
        "--motion needs --muscle, the <muscle> of rt/myofem/<muscle>/motion (accepted 1..64 of "
        "A-Z a-z 0-9 _)");
  if (std::filesystem::path(o.emg).extension() == ".db") {
    if (!o.motion.empty())
      throw std::invalid_argument(
          "--motion with a recording (.db): not accepted; its frames are replayed as recorded");
    return run_recording(o);
  }
  io::EmgRecording rec = io::read_emg(o.emg);
  make_volts(&rec, o.volts_per_unit);
  if (!msgs::valid_name(o.stream))
    throw std::invalid_argument("--stream '" + o.stream + "': accepted " +
                                std::string(msgs::kNameRule));
  if (o.frame_samples < 1 || o.frame_samples > 4096)
    throw std::invalid_argument("--frame-samples " + std::to_string(o.frame_samples) +
                                ": accepted 1..4096");
  if (!(o.speed >= 0)) throw std::invalid_argument("--speed must be >= 0 (0: as fast as acked)");
  const std::vector<int> chans = pick_channels(rec, o.channels);
  const double fs = rec.sample_rate_hz;
  const long total = static_cast<long>(rec.sample_count());
  const long first = std::clamp<long>(std::lround(o.start_s * fs), 0, total);
  const long last =
      o.duration_s > 0 ? std::min<long>(total, first + std::lround(o.duration_s * fs)) : total;
  if (first >= last)
    throw std::invalid_argument(o.emg + ": nothing to replay from " + std::to_string(o.start_s) +
                                " s (the recording lasts " + std::to_string(total / fs) + " s)");

  msgs::Participant participant(resolve_domain(o.domain));
  msgs::Writer<msgs::EmgFrame> writer(participant, msgs::emg_topic(o.stream),
                                      msgs::QosProfile::kEmg);
  msgs::Writer<msgs::EmgStreamInfo> info_writer(participant, msgs::emg_info_topic(o.stream),
                                                msgs::QosProfile::kLatched);
  std::vector<char*> labels;
  for (int c : chans) labels.push_back(msgs::borrow(rec.channels[c]));
  msgs::EmgStreamInfo info{};
  info.stream = msgs::borrow(o.stream);
  info.sample_rate_hz = fs;
  info.channel_count = static_cast<uint32_t>(chans.size());
  msgs::borrow(info.channel_labels, labels.data(), labels.size());
  info.units = const_cast<char*>("V");
  info.device = msgs::borrow(rec.source);
  info_writer.write(info);
  std::unique_ptr<MotionPublisher> motion;
  if (!o.motion.empty())
    motion = std::make_unique<MotionPublisher>(
        o, participant, rec.start_time_s + static_cast<double>(first) / fs,
        o.loop ? static_cast<double>(last - first) / fs : 0.0);

  // Frames written before a reader matched would be lost: wait for one (on each topic).
  wait_for_readers(
      [&] {
        return writer.matched_readers() < o.readers ||
               (motion && motion->writer().matched_readers() < o.readers);
      },
      o.wait_s);
  const auto warn_unmatched = [&](const auto& w) {
    if (w.matched_readers() < o.readers)
      std::cerr << "myofem-replay: " << w.matched_readers() << " of " << o.readers
                << " reader(s) on " << w.topic() << " after " << o.wait_s
                << " s; publishing anyway\n";
  };
  warn_unmatched(writer);
  if (motion) {
    warn_unmatched(motion->writer());
    // The samples at the EMG's start, acknowledged before the first EMG frame: the first sample
    // of a just-matched writer can reach a reader a heartbeat late, after the EMG frame whose
    // steps take it (those steps then held, counted as motion holds).
    constexpr int64_t kFirstSampleAckNs = 2'000'000'000;
    motion->publish_until(rec.start_time_s + static_cast<double>(first) / fs, [](double) {});
    motion->wait_for_acks(kFirstSampleAckNs);
  }

  const size_t nc = chans.size();
  std::vector<float> buf(static_cast<size_t>(o.frame_samples) * nc);
  uint64_t seq = 0;
  long frames = 0, failed = 0;
  Pacer pacer(o.speed);
  pacer.start();
  const double span_s = static_cast<double>(last - first) / fs;
  for (long pass = 0; pass == 0 || o.loop; ++pass) {
    for (long i = first; i < last; i += o.frame_samples) {
      const long n = std::min<long>(o.frame_samples, last - i);
      // Source time of the frame's first sample: the file's, shifted by whole passes when looping.
      const double t_file = rec.start_time_s + static_cast<double>(i) / fs;
      const double t_played =
          static_cast<double>(pass) * span_s + static_cast<double>(i - first) / fs;
      if (motion) {
        // The motion samples up to this frame's end, each due at its own time: all are out
        // before the frame, which is due at its end.
        const double t_begin = rec.start_time_s + static_cast<double>(first) / fs;
        const double t_end =
            t_file + static_cast<double>(pass) * span_s + static_cast<double>(n) / fs;
        failed += motion->publish_until(t_end, [&](double t) {
          if (t > t_begin) pacer.wait(t - t_begin);
        });
      }
      // The frame is due once its last sample has been "acquired".
      pacer.wait_measured(t_played + static_cast<double>(n) / fs);
      for (long s = 0; s < n; ++s)
        for (size_t c = 0; c < nc; ++c)
          buf[static_cast<size_t>(s) * nc + c] = static_cast<float>(rec.data[chans[c]][i + s]);
      msgs::EmgFrame f{};
      f.seq = seq++;
      f.t0_ns = std::llround((t_file + static_cast<double>(pass) * span_s) * 1e9);
      f.sample_rate_hz = fs;
      f.channel_count = static_cast<uint32_t>(nc);
      msgs::borrow(f.samples, buf.data(), static_cast<size_t>(n) * nc);
      if (!writer.write(f)) ++failed;
      ++frames;
      if (o.speed == 0 && frames % 64 == 0) writer.wait_for_acks(5'000'000'000);
    }
  }
  writer.wait_for_acks(5'000'000'000);
  const double wall = pacer.elapsed_s();
  std::printf("replayed %ld frames (%ld samples x %zu channels) of %s in %.3f s", frames,
              last - first, nc, o.emg.c_str(), wall);
  if (motion)
    std::printf(", and %ld motion samples of %s on rt/myofem/%s/motion", motion->sent(),
                o.motion.c_str(), o.muscle.c_str());
  const std::vector<double>& lateness_us = pacer.lateness_us();
  if (!lateness_us.empty())
    std::printf("; pacing lateness p50 %.0f us, p99 %.0f us, max %.0f us",
                percentile(lateness_us, 0.5), percentile(lateness_us, 0.99),
                percentile(lateness_us, 1.0));
  std::printf("%s\n", failed ? (", " + std::to_string(failed) + " writes failed").c_str() : "");
  return failed ? 1 : 0;
}

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  myofem::clients::ReplayOptions o;
  CLI::App app{"myofem-replay: publish an EMG recording over DDS as myofem EmgFrame_s"};
  app.set_version_flag("--version", myofem::version_text("myofem-replay"));
  app.add_option("--emg", o.emg,
                 "Recording: .csv (time_s,<channels>), .edf, .bdf, .gdf, or .db (myofem-record)")
      ->required();
  app.add_option("--stream", o.stream, "Stream name: rt/myofem/emg/<stream>")
      ->capture_default_str();
  app.add_option("--frame-samples", o.frame_samples, "Samples per channel per frame")
      ->capture_default_str();
  app.add_option("--speed", o.speed, "1: real time, N: N times faster, 0: as fast as acked")
      ->capture_default_str();
  app.add_option("--start", o.start_s, "Start offset in the recording (s)")->capture_default_str();
  app.add_option("--duration", o.duration_s, "Seconds to replay (default: to the end)");
  app.add_flag("--loop", o.loop, "Start again at the end, times continuing");
  app.add_option("--channels", o.channels, "Channels by index or label (default: all)")
      ->delimiter(',');
  app.add_option("--volts-per-unit", o.volts_per_unit,
                 "Volts per file unit, for a file in ADC counts or of unstated unit (default: "
                 "the file's own voltage unit)");
  app.add_option("--from", o.from, "A recording's EMG stream to replay (default: its only one)");
  app.add_option("--motion", o.motion,
                 "Motion of the muscle's driven attachments, on the EMG's clock: .csv "
                 "(time_s,<column>: m, rad or *_deg) or OpenSim .sto/.mot, published on "
                 "rt/myofem/<muscle>/motion");
  app.add_option("--motion-column", o.motion_column,
                 "The motion file's column (default: its only one after time)");
  app.add_option("--muscle", o.muscle, "The <muscle> the motion drives");
  app.add_option("--readers", o.readers,
                 "Readers to wait for on each topic (e.g. 2: a daemon and a recorder)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1000u));
  app.add_option("--wait", o.wait_s, "Seconds to wait for a reader before publishing")
      ->capture_default_str();
  myofem::clients::add_domain_options(app, &o.domain);
  try {
    app.parse(argc, argv);
    return myofem::clients::run(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "myofem-replay: error: " << e.what() << "\n";
    return 1;
  }
}
