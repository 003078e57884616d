// myofem-record: subscribes to myofem topics and writes them to a SQLite recording through
// RecordingWriter (clients/common/recording_writer.hpp; docs/recording-format.md): WAL mode, one
// transaction per commit period. A reader thread takes samples off DDS into memory (and, with
// --all, subscribes to muscles as daemons announce them); only the main thread touches the
// database, writing what the reader queued, so a slow disk never makes a DDS reader's history
// overflow. After a kill -9 the file opens cleanly and holds everything committed: all but the last
// commit period.

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <variant>
#include <vector>

#include "clients/common/client_options.hpp"
#include "clients/common/recording_writer.hpp"
#include "common/build_info.hpp"
#include "msgs/topics.hpp"

namespace myofem::clients {
namespace {

using namespace recording;

volatile std::sig_atomic_t g_stop = 0;

template <typename T>
std::vector<uint8_t> bytes_of(const T* data, uint32_t n) {
  const auto* p = reinterpret_cast<const uint8_t*>(data);
  return std::vector<uint8_t>(p, p + sizeof(T) * n);
}
std::string str(const char* s) { return s ? s : ""; }

// Readers of one muscle's, one limb's or one stream's topics.
struct Subscription {
  std::unique_ptr<msgs::Reader<msgs::JointState>> joint;
  std::unique_ptr<msgs::Reader<msgs::MuscleState>> state;
  std::unique_ptr<msgs::Reader<msgs::SurfaceFrame>> mesh;
  std::unique_ptr<msgs::Reader<msgs::SurfaceTopology>> topology;
  std::unique_ptr<msgs::Reader<msgs::ServerStatus>> status;
  std::unique_ptr<msgs::Reader<msgs::MotionFrame>> motion;
  std::unique_ptr<msgs::Reader<msgs::EmgFrame>> emg;
  std::unique_ptr<msgs::Reader<msgs::EmgStreamInfo>> info;
  int state_id = 0, mesh_id = 0, topology_id = 0, status_id = 0, motion_id = 0, emg_id = 0,
      info_id = 0, joint_id = 0;
};

class Recorder {
 public:
  explicit Recorder(const msgs::DomainSettings& domain)
      : participant_(resolve_domain(domain)), ws_(participant_) {
    muscles_reader_ = std::make_unique<msgs::Reader<msgs::MuscleInfo>>(
        participant_, msgs::muscles_topic(), msgs::QosProfile::kLatchedMany);
    muscles_id_ = topic_id(msgs::muscles_topic(), "MuscleInfo_");
    ws_.attach(muscles_reader_->get());
  }

  void add_muscle(const std::string& m) {
    if (!msgs::valid_name(m)) throw std::invalid_argument("muscle name '" + m + "' is not valid");
    if (!muscles_.insert(m).second) return;
    Subscription s;
    s.state = std::make_unique<msgs::Reader<msgs::MuscleState>>(participant_, msgs::state_topic(m),
                                                                msgs::QosProfile::kStateKeepEvery);
    s.mesh = std::make_unique<msgs::Reader<msgs::SurfaceFrame>>(participant_, msgs::mesh_topic(m),
                                                                msgs::QosProfile::kMesh);
    s.topology = std::make_unique<msgs::Reader<msgs::SurfaceTopology>>(
        participant_, msgs::topology_topic(m), msgs::QosProfile::kLatched);
    s.status = std::make_unique<msgs::Reader<msgs::ServerStatus>>(
        participant_, msgs::status_topic(m), msgs::QosProfile::kLatched);
    s.state_id = topic_id(msgs::state_topic(m), "MuscleState_");
    s.mesh_id = topic_id(msgs::mesh_topic(m), "SurfaceFrame_");
    s.topology_id = topic_id(msgs::topology_topic(m), "SurfaceTopology_");
    s.status_id = topic_id(msgs::status_topic(m), "ServerStatus_");
    // The motion that drives its driven attachments, if anything publishes one.
    s.motion = std::make_unique<msgs::Reader<msgs::MotionFrame>>(
        participant_, msgs::motion_topic(m), msgs::QosProfile::kEmg);
    s.motion_id = topic_id(msgs::motion_topic(m), "MotionFrame_");
    for (dds_entity_t r :
         {s.state->get(), s.mesh->get(), s.topology->get(), s.status->get(), s.motion->get()})
      ws_.attach(r);
    std::lock_guard lock(subs_mutex_);
    subs_.push_back(std::move(s));
  }

  // A limb's joint and its own status and angle stream (its muscles are muscles: add_muscle).
  void add_limb(const std::string& l) {
    if (!msgs::valid_name(l)) throw std::invalid_argument("limb name '" + l + "' is not valid");
    if (!limbs_.insert(l).second) return;
    Subscription s;
    s.joint = std::make_unique<msgs::Reader<msgs::JointState>>(participant_, msgs::joint_topic(l),
                                                               msgs::QosProfile::kStateKeepEvery);
    s.status = std::make_unique<msgs::Reader<msgs::ServerStatus>>(
        participant_, msgs::status_topic(l), msgs::QosProfile::kLatched);
    s.motion = std::make_unique<msgs::Reader<msgs::MotionFrame>>(
        participant_, msgs::motion_topic(l), msgs::QosProfile::kEmg);
    s.joint_id = topic_id(msgs::joint_topic(l), "JointState_");
    s.status_id = topic_id(msgs::status_topic(l), "ServerStatus_");
    s.motion_id = topic_id(msgs::motion_topic(l), "MotionFrame_");
    for (dds_entity_t r : {s.joint->get(), s.status->get(), s.motion->get()}) ws_.attach(r);
    std::lock_guard lock(subs_mutex_);
    subs_.push_back(std::move(s));
  }

  void add_stream(const std::string& e) {
    if (!msgs::valid_name(e))
      throw std::invalid_argument("EMG stream name '" + e + "' is not valid");
    if (!streams_.insert(e).second) return;
    Subscription s;
    s.emg = std::make_unique<msgs::Reader<msgs::EmgFrame>>(participant_, msgs::emg_topic(e),
                                                           msgs::QosProfile::kEmg);
    s.info = std::make_unique<msgs::Reader<msgs::EmgStreamInfo>>(
        participant_, msgs::emg_info_topic(e), msgs::QosProfile::kLatched);
    s.emg_id = topic_id(msgs::emg_topic(e), "EmgFrame_");
    s.info_id = topic_id(msgs::emg_info_topic(e), "EmgStreamInfo_");
    ws_.attach(s.emg->get());
    ws_.attach(s.info->get());
    std::lock_guard lock(subs_mutex_);
    subs_.push_back(std::move(s));
  }

  // DDS side: take everything into memory.
  void take_loop(bool discover) {
    while (!stop_) {
      ws_.wait(20'000'000);
      const int64_t rx = monotonic_ns();
      std::vector<std::string> new_muscles, new_streams, new_limbs;
      muscles_reader_->take([&](const msgs::MuscleInfo& m, const dds_sample_info_t&) {
        std::string list;
        for (uint32_t i = 0; i < m.muscles._length; ++i) {
          const msgs::HostedMuscle& h = m.muscles._buffer[i];
          list += (i ? "," : "") + str(h.name) + ":" + str(h.emg_stream);
          if (discover) {
            new_muscles.push_back(h.name);
            new_streams.push_back(h.emg_stream);
            if (h.limb && h.limb[0] != '\0') new_limbs.push_back(h.limb);
          }
        }
        push(MusclesRow{muscles_id_, str(m.daemon), str(m.version), list, rx});
      });
      for (const auto& m : new_muscles) add_muscle(m);
      for (const auto& e : new_streams) add_stream(e);
      for (const auto& l : new_limbs) add_limb(l);
      std::lock_guard lock(subs_mutex_);
      for (Subscription& s : subs_) {
        if (s.joint) {
          while (s.joint->take([&](const msgs::JointState& v, const dds_sample_info_t&) {
            JointRow r{s.joint_id,
                       v.seq,
                       v.sim_time_ns,
                       v.source_time_ns,
                       str(v.joint),
                       v.angle_rad,
                       v.angular_velocity_rad_s,
                       v.net_torque_n_m,
                       v.co_contraction,
                       v.step_ok,
                       v.at_limit,
                       {},
                       rx};
            for (uint32_t k = 0; k < v.muscles._length; ++k) {
              const msgs::JointMuscle& m = v.muscles._buffer[k];
              r.muscles.push_back({str(m.name), m.force_n, m.force_vector_n[0], m.force_vector_n[1],
                                   m.force_vector_n[2], m.torque_n_m, m.moment_arm_m});
            }
            push(std::move(r));
          }) > 0) {
          }
          take_status(s, rx);
          take_motion(s, rx);
          continue;
        }
        if (s.state) {
          while (s.state->take([&](const msgs::MuscleState& v, const dds_sample_info_t&) {
            push(StateRow{s.state_id, v, rx});
          }) > 0) {
          }
          s.mesh->take([&](const msgs::SurfaceFrame& v, const dds_sample_info_t&) {
            push(SurfaceRow{s.mesh_id, v.mesh_version, v.seq, v.sim_time_ns,
                            bytes_of(v.positions._buffer, v.positions._length),
                            bytes_of(v.strain._buffer, v.strain._length), rx});
          });
          s.topology->take([&](const msgs::SurfaceTopology& v, const dds_sample_info_t&) {
            std::string names;
            for (uint32_t i = 0; i < v.region_names._length; ++i)
              names += (i ? "," : "") + str(v.region_names._buffer[i]);
            push(TopologyRow{s.topology_id, v.mesh_version,
                             bytes_of(v.rest_positions._buffer, v.rest_positions._length),
                             bytes_of(v.triangles._buffer, v.triangles._length),
                             bytes_of(v.triangle_region._buffer, v.triangle_region._length), names,
                             rx});
          });
          take_status(s, rx);
          take_motion(s, rx);
        }
        if (s.emg) {
          while (s.emg->take([&](const msgs::EmgFrame& v, const dds_sample_info_t&) {
            EmgRow r{s.emg_id, v, bytes_of(v.samples._buffer, v.samples._length), rx};
            r.frame.samples = {};
            push(std::move(r));
          }) > 0) {
          }
          s.info->take([&](const msgs::EmgStreamInfo& v, const dds_sample_info_t&) {
            std::string labels;
            for (uint32_t i = 0; i < v.channel_labels._length; ++i) {
              // Appended piecewise: g++ 12's -Wrestrict misfires on ("," + str) here.
              if (i > 0) labels += ',';
              labels += str(v.channel_labels._buffer[i]);
            }
            push(StreamInfoRow{s.info_id, rx, str(v.stream), labels, str(v.units), str(v.device),
                               v.sample_rate_hz, v.channel_count});
          });
        }
      }
    }
  }

  // `rx`: when the wait that brought them ended (monotonic ns), as every row of the pass.
  void take_status(Subscription& s, int64_t rx) {
    s.status->take([&](const msgs::ServerStatus& v, const dds_sample_info_t&) {
      StatusRow r{s.status_id, v, str(v.last_error), rx};
      r.status.muscle = nullptr;
      r.status.last_error = nullptr;
      push(std::move(r));
    });
  }
  void take_motion(Subscription& s, int64_t rx) {
    while (s.motion->take([&](const msgs::MotionFrame& v, const dds_sample_info_t&) {
      push(MotionRow{s.motion_id, v.seq, v.t0_ns, v.sample_rate_hz,
                     bytes_of(v.values._buffer, v.values._length), rx});
    }) > 0) {
    }
  }

  /// What arrived since the last call, in arrival order (a topic's row before its samples).
  std::vector<Row> take_rows() {
    std::vector<Row> rows;
    std::lock_guard lock(pending_mutex_);
    rows.swap(pending_);
    return rows;
  }

  void stop() {
    stop_ = true;
    ws_.wake();
  }

 private:
  // The id of topic `name`, new ones numbered from 1 (the file is new): called by the
  // subscribing thread (main before the reader starts, the reader after), which alone reads
  // topic_ids_; the database learns of it through the queued TopicRow.
  int topic_id(const std::string& name, const std::string& type) {
    const auto [it, added] = topic_ids_.emplace(name, static_cast<int>(topic_ids_.size()) + 1);
    if (added) push(TopicRow{it->second, name, type});
    return it->second;
  }
  void push(Row&& r) {
    std::lock_guard lock(pending_mutex_);
    pending_.push_back(std::move(r));
  }
  msgs::Participant participant_;
  msgs::WaitSet ws_;
  std::unique_ptr<msgs::Reader<msgs::MuscleInfo>> muscles_reader_;
  int muscles_id_ = 0;
  std::set<std::string> muscles_, streams_, limbs_;
  std::vector<Subscription> subs_;
  std::mutex subs_mutex_, pending_mutex_;
  std::vector<Row> pending_;
  std::map<std::string, int> topic_ids_;  // the subscribing thread's
  std::atomic<bool> stop_{false};
};

void print_summary(const std::map<std::string, TopicCount>& counts) {
  for (const auto& [topic, c] : counts) {
    std::printf("  %-40s %9llu samples, %llu lost (seq gaps)", topic.c_str(),
                static_cast<unsigned long long>(c.samples),
                static_cast<unsigned long long>(c.lost));
    if (c.restarts)
      std::printf(", %llu new publisher(s)", static_cast<unsigned long long>(c.restarts));
    std::printf("\n");
  }
}

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  using namespace myofem::clients;
  std::string out;
  std::vector<std::string> muscles, streams, limbs;
  bool all = false, overwrite = false;
  double duration = 0, commit_s = 0.25;
  myofem::msgs::DomainSettings domain;
  CLI::App app{"myofem-record: myofem topics to a SQLite recording"};
  app.set_version_flag("--version", myofem::version_text("myofem-record"));
  app.add_option("--out", out, "Recording file (.db)")->required();
  app.add_option("--muscle", muscles, "Record a muscle's state, mesh, topology and status");
  app.add_option("--emg", streams, "Record an EMG stream's frames and info");
  app.add_option("--limb", limbs,
                 "Record a limb's joint, status and angle stream (its muscles: --muscle each)");
  app.add_flag("--all", all,
               "Every muscle on the domain (rt/myofem/muscles), its EMG stream and its limb");
  app.add_option("--duration", duration, "Seconds to record (0: until SIGINT/SIGTERM)")
      ->capture_default_str();
  app.add_option("--commit", commit_s,
                 "Seconds between transactions (at most this is lost on a crash)")
      ->capture_default_str();
  app.add_flag("--overwrite", overwrite, "Replace an existing file");
  add_domain_options(app, &domain);
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  try {
    app.parse(argc, argv);
    if (muscles.empty() && streams.empty() && limbs.empty() && !all)
      throw std::invalid_argument("nothing to record: give --muscle, --limb, --emg or --all");
    if (!(commit_s > 0 && commit_s <= 1))
      throw std::invalid_argument("--commit: accepted (0, 1] s");
    if (std::FILE* f = std::fopen(out.c_str(), "r")) {
      std::fclose(f);
      if (!overwrite) throw std::invalid_argument(out + ": exists (--overwrite to replace it)");
      std::remove(out.c_str());
      std::remove((out + "-wal").c_str());
      std::remove((out + "-shm").c_str());
    }
    RecordingWriter file(out, "myofem-record");
    Recorder rec(domain);
    for (const auto& m : muscles) rec.add_muscle(m);
    for (const auto& e : streams) rec.add_stream(e);
    for (const auto& l : limbs) rec.add_limb(l);
    std::thread taker([&] { rec.take_loop(all); });
    const int64_t start = monotonic_ns();
    size_t rows = 0;
    // A commit that fails (the disk full, the file gone) stops the recording: the file keeps
    // every transaction committed before it, and the taker thread is joined before we report.
    std::string failure;
    const auto commit = [&] {  // false once a commit failed (`failure` says why)
      try {
        std::vector<Row> taken = rec.take_rows();
        file.write(taken);
        rows += taken.size();
      } catch (const std::exception& e) {
        failure = e.what();
      }
      return failure.empty();
    };
    while (!g_stop &&
           (duration <= 0 || static_cast<double>(monotonic_ns() - start) * 1e-9 < duration)) {
      sleep_until_ns(monotonic_ns() + static_cast<int64_t>(commit_s * 1e9));
      if (!commit()) break;
    }
    rec.stop();
    taker.join();
    if (failure.empty()) commit();
    std::printf("myofem-record: %zu rows in %s over %.1f s\n", rows, out.c_str(),
                static_cast<double>(monotonic_ns() - start) * 1e-9);
    print_summary(file.counts());
    if (!failure.empty()) {
      std::fprintf(stderr,
                   "myofem-record: error: %s: recording stopped; %s holds the %zu rows "
                   "committed before\n",
                   failure.c_str(), out.c_str(), rows);
      return 1;
    }
    return 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myofem-record: error: %s\n", e.what());
    return 1;
  }
}
