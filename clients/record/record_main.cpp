// myofem-record: subscribes to myofem topics and writes them to a SQLite recording (schema in
// clients/common/recording_schema.hpp and docs/recording-format.md): WAL mode, one transaction per
// commit period. A reader thread takes samples off DDS into memory (and, with --all, subscribes to
// muscles as daemons announce them); only the main thread touches the database, writing what the
// reader queued, so a slow disk never makes a DDS reader's history overflow. After a kill -9 the
// file opens cleanly and holds everything committed: all but the last commit period.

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

#include "common/build_info.hpp"
#include "clients/common/client_options.hpp"
#include "msgs/topics.hpp"
#include "clients/common/recording_schema.hpp"
#include "clients/common/sqlite_db.hpp"

namespace myofem::clients {
namespace {

volatile std::sig_atomic_t g_stop = 0;

template <typename T>
std::vector<uint8_t> bytes_of(const T* data, uint32_t n) {
  const auto* p = reinterpret_cast<const uint8_t*>(data);
  return std::vector<uint8_t>(p, p + sizeof(T) * n);
}
std::string str(const char* s) { return s ? s : ""; }

struct EmgRow {
  int topic;
  msgs::EmgFrame f;
  std::vector<uint8_t> samples;
  int64_t rx;
};
struct MotionRow {
  int topic;
  uint64_t seq;
  int64_t t0_ns;
  double fs;
  std::vector<uint8_t> samples;
  int64_t rx;
};
struct InfoRow {
  int topic;
  int64_t rx;
  std::string stream, labels, units, device;
  double fs;
  uint32_t channels;
};
struct StateRow {
  int topic;
  msgs::MuscleState s;
  int64_t rx;
};
struct MeshRow {
  int topic;
  uint32_t version;
  uint64_t seq;
  int64_t t;
  std::vector<uint8_t> pos, strain;
  int64_t rx;
};
struct TopoRow {
  int topic;
  uint32_t version;
  std::vector<uint8_t> pos, tri, reg;
  std::string names;
  int64_t rx;
};
struct StatusRow {
  int topic;
  msgs::ServerStatus s;
  std::string error;
  int64_t rx;
};
struct MusclesRow {
  int topic;
  std::string daemon, version, muscles;
  int64_t rx;
};
// A topic subscribed to: its id is chosen by the thread that subscribes, and the row queued
// before any row of the topic, so the main thread writes the topic table too.
struct TopicRow {
  int id;
  std::string name, type;
};
using Row = std::variant<TopicRow, EmgRow, MotionRow, InfoRow, StateRow, MeshRow, TopoRow,
                         StatusRow, MusclesRow>;

// Readers of one muscle's or one stream's topics.
struct Subscription {
  std::unique_ptr<msgs::Reader<msgs::MuscleState>> state;
  std::unique_ptr<msgs::Reader<msgs::SurfaceFrame>> mesh;
  std::unique_ptr<msgs::Reader<msgs::SurfaceTopology>> topology;
  std::unique_ptr<msgs::Reader<msgs::ServerStatus>> status;
  std::unique_ptr<msgs::Reader<msgs::MotionFrame>> motion;
  std::unique_ptr<msgs::Reader<msgs::EmgFrame>> emg;
  std::unique_ptr<msgs::Reader<msgs::EmgStreamInfo>> info;
  int state_id = 0, mesh_id = 0, topology_id = 0, status_id = 0, motion_id = 0, emg_id = 0,
      info_id = 0;
};

class Recorder {
 public:
  Recorder(const std::string& out, const msgs::DomainSettings& domain)
      : participant_(resolve_domain(domain)), db_(out, true), ws_(participant_) {
    db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    db_.exec(kRecordingSchema);
    Statement meta(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
    meta.bind(1, std::string("schema_version"))
        .bind(2, std::to_string(kRecordingSchemaVersion))
        .run();
    meta.bind(1, std::string("writer")).bind(2, std::string("myofem-record")).run();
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
      std::vector<std::string> new_muscles, new_streams;
      muscles_reader_->take([&](const msgs::MuscleInfo& m, const dds_sample_info_t&) {
        std::string list;
        for (uint32_t i = 0; i < m.muscles._length; ++i) {
          const msgs::HostedMuscle& h = m.muscles._buffer[i];
          list += (i ? "," : "") + str(h.name) + ":" + str(h.emg_stream);
          if (discover) {
            new_muscles.push_back(h.name);
            new_streams.push_back(h.emg_stream);
          }
        }
        push(MusclesRow{muscles_id_, str(m.daemon), str(m.version), list, rx});
      });
      for (const auto& m : new_muscles) add_muscle(m);
      for (const auto& e : new_streams) add_stream(e);
      std::lock_guard lock(subs_mutex_);
      for (Subscription& s : subs_) {
        if (s.state) {
          while (s.state->take([&](const msgs::MuscleState& v, const dds_sample_info_t&) {
            push(StateRow{s.state_id, v, rx});
          }) > 0) {
          }
          s.mesh->take([&](const msgs::SurfaceFrame& v, const dds_sample_info_t&) {
            push(MeshRow{s.mesh_id, v.mesh_version, v.seq, v.sim_time_ns,
                         bytes_of(v.positions._buffer, v.positions._length),
                         bytes_of(v.strain._buffer, v.strain._length), rx});
          });
          s.topology->take([&](const msgs::SurfaceTopology& v, const dds_sample_info_t&) {
            std::string names;
            for (uint32_t i = 0; i < v.region_names._length; ++i)
              names += (i ? "," : "") + str(v.region_names._buffer[i]);
            push(TopoRow{s.topology_id, v.mesh_version,
                         bytes_of(v.rest_positions._buffer, v.rest_positions._length),
                         bytes_of(v.triangles._buffer, v.triangles._length),
                         bytes_of(v.triangle_region._buffer, v.triangle_region._length), names,
                         rx});
          });
          s.status->take([&](const msgs::ServerStatus& v, const dds_sample_info_t&) {
            StatusRow r{s.status_id, v, str(v.last_error), rx};
            r.s.muscle = nullptr;
            r.s.last_error = nullptr;
            push(std::move(r));
          });
          while (s.motion->take([&](const msgs::MotionFrame& v, const dds_sample_info_t&) {
            push(MotionRow{s.motion_id, v.seq, v.t0_ns, v.sample_rate_hz,
                           bytes_of(v.values._buffer, v.values._length), rx});
          }) > 0) {
          }
        }
        if (s.emg) {
          while (s.emg->take([&](const msgs::EmgFrame& v, const dds_sample_info_t&) {
            EmgRow r{s.emg_id, v, bytes_of(v.samples._buffer, v.samples._length), rx};
            r.f.samples = {};
            push(std::move(r));
          }) > 0) {
          }
          s.info->take([&](const msgs::EmgStreamInfo& v, const dds_sample_info_t&) {
            std::string labels;
            for (uint32_t i = 0; i < v.channel_labels._length; ++i)
              labels += (i ? "," : "") + str(v.channel_labels._buffer[i]);
            push(InfoRow{s.info_id, rx, str(v.stream), labels, str(v.units), str(v.device),
                         v.sample_rate_hz, v.channel_count});
          });
        }
      }
    }
  }

  /// Writes what arrived since the last commit in one transaction; returns the rows written.
  size_t commit() {
    std::vector<Row> rows;
    {
      std::lock_guard lock(pending_mutex_);
      rows.swap(pending_);
    }
    if (rows.empty()) return 0;
    // The counts say what the file holds: a failed transaction's rows are not counted.
    const auto counts_before = counts_;
    const auto seqs_before = last_seq_;
    db_.exec("BEGIN");
    try {
      for (const Row& r : rows) std::visit([this](const auto& x) { insert(x); }, r);
      db_.exec("COMMIT");
    } catch (...) {
      // Leave the file as the last commit left it (a full disk can refuse the commit itself).
      sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
      counts_ = counts_before;
      last_seq_ = seqs_before;
      throw;
    }
    return rows.size();
  }

  void stop() {
    stop_ = true;
    ws_.wake();
  }

  void print_summary() const {
    for (const auto& [topic, c] : counts_) {
      std::printf("  %-40s %9llu samples, %llu lost (seq gaps)", topic.c_str(),
                  static_cast<unsigned long long>(c.samples),
                  static_cast<unsigned long long>(c.lost));
      if (c.restarts)
        std::printf(", %llu new publisher(s)", static_cast<unsigned long long>(c.restarts));
      std::printf("\n");
    }
  }

 private:
  struct TopicCount {
    uint64_t samples = 0, lost = 0, restarts = 0;
  };
  struct SeqSeen {
    uint64_t seq;
    int64_t rx;  // receive time, ns
  };

  // The id of topic `name`, new ones numbered from 1 (the file is new): called by the
  // subscribing thread (main before the reader starts, the reader after), which alone reads
  // topic_ids_; the database learns of it through the queued TopicRow.
  int topic_id(const std::string& name, const std::string& type) {
    const auto [it, added] = topic_ids_.emplace(name, static_cast<int>(topic_ids_.size()) + 1);
    if (added) push(TopicRow{it->second, name, type});
    return it->second;
  }
  void insert(const TopicRow& r) {
    stmt("INSERT INTO topic(id, name, type) VALUES (?, ?, ?)")
        .bind(1, int64_t{r.id})
        .bind(2, r.name)
        .bind(3, r.type)
        .run();
    names_[r.id] = r.name;
  }
  void push(Row&& r) {
    std::lock_guard lock(pending_mutex_);
    pending_.push_back(std::move(r));
  }
  // Which sequence breaks go into the gap table: a new publisher always; lost samples only
  // where the QoS is reliable (best-effort, keep-last mesh frames and latched status skip by
  // design).
  enum class Losses { kNoted, kExpected };
  // Counts samples and sequence gaps per topic (what proves a recording lost nothing), and
  // notes where the sequence broke in the gap table.
  void count(int topic, uint64_t seq, int64_t rx, Losses losses) {
    TopicCount& c = counts_[names_[topic]];
    ++c.samples;
    const auto it = last_seq_.find(topic);
    if (it == last_seq_.end()) {
      last_seq_[topic] = {seq, rx};
      return;
    }
    const SeqSeen before = it->second;
    it->second = {seq, rx};
    if (seq <= before.seq) {
      ++c.restarts;
      note_gap(topic, "restart", before, seq, rx, 0);
      std::fprintf(stderr, "myofem-record: %s: a new publisher (seq %llu -> %llu) after %.1f s\n",
                   names_[topic].c_str(), static_cast<unsigned long long>(before.seq),
                   static_cast<unsigned long long>(seq),
                   static_cast<double>(rx - before.rx) * 1e-9);
    } else if (seq > before.seq + 1) {
      const uint64_t lost = seq - before.seq - 1;
      c.lost += lost;
      if (losses == Losses::kNoted) note_gap(topic, "lost", before, seq, rx, lost);
    }
  }
  void note_gap(int topic, const char* kind, SeqSeen before, uint64_t seq, int64_t rx,
                uint64_t lost) {
    stmt("INSERT INTO gap VALUES (?,?,?,?,?,?,?)")
        .bind(1, int64_t{topic})
        .bind(2, std::string(kind))
        .bind(3, static_cast<int64_t>(before.seq))
        .bind(4, static_cast<int64_t>(seq))
        .bind(5, before.rx)
        .bind(6, rx)
        .bind(7, static_cast<int64_t>(lost))
        .run();
  }
  Statement& stmt(const char* sql) {
    auto& s = statements_[sql];
    if (!s) s = std::make_unique<Statement>(db_, sql);
    return *s;
  }
  void insert(const EmgRow& r) {
    count(r.topic, r.f.seq, r.rx, Losses::kNoted);
    stmt("INSERT INTO emg_frame VALUES (?,?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, static_cast<int64_t>(r.f.seq))
        .bind(3, int64_t{r.f.t0_ns})
        .bind(4, r.rx)
        .bind(5, r.f.sample_rate_hz)
        .bind(6, int64_t{r.f.channel_count})
        .bind(7, static_cast<int64_t>(r.samples.size() / 4))
        .bind_blob(8, r.samples.data(), r.samples.size())
        .run();
  }
  void insert(const MotionRow& r) {
    count(r.topic, r.seq, r.rx, Losses::kNoted);
    stmt("INSERT INTO motion_frame VALUES (?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, static_cast<int64_t>(r.seq))
        .bind(3, r.t0_ns)
        .bind(4, r.rx)
        .bind(5, r.fs)
        .bind(6, static_cast<int64_t>(r.samples.size() / 4))
        .bind_blob(7, r.samples.data(), r.samples.size())
        .run();
  }
  void insert(const InfoRow& r) {
    stmt("INSERT INTO emg_stream_info VALUES (?,?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, r.rx)
        .bind(3, r.stream)
        .bind(4, r.fs)
        .bind(5, int64_t{r.channels})
        .bind(6, r.labels)
        .bind(7, r.units)
        .bind(8, r.device)
        .run();
  }
  void insert(const StateRow& r) {
    count(r.topic, r.s.seq, r.rx, Losses::kNoted);
    const msgs::MuscleState& s = r.s;
    stmt("INSERT INTO muscle_state VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, static_cast<int64_t>(s.seq))
        .bind(3, int64_t{s.sim_time_ns})
        .bind(4, int64_t{s.source_time_ns})
        .bind(5, r.rx)
        .bind(6, s.excitation)
        .bind(7, s.activation)
        .bind(8, s.force_n)
        .bind(9, s.force_vector_n[0])
        .bind(10, s.force_vector_n[1])
        .bind(11, s.force_vector_n[2])
        .bind(12, s.contractile_force_n)
        .bind(13, s.ce_strain_mean)
        .bind(14, s.ce_strain_min)
        .bind(15, s.ce_strain_max)
        .bind(16, s.ce_strain_rate_mean)
        .bind(17, s.volume_ratio)
        .bind(18, int64_t{s.cg_iterations})
        .bind(19, int64_t{s.step_ok})
        .bind(20, s.step_compute_us)
        .bind(21, s.latency_us)
        .bind(22, s.mtu_length_m)
        .bind(23, s.mtu_velocity_m_s)
        .run();
  }
  void insert(const MeshRow& r) {
    count(r.topic, r.seq, r.rx, Losses::kExpected);
    stmt("INSERT INTO surface_frame VALUES (?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, int64_t{r.version})
        .bind(3, static_cast<int64_t>(r.seq))
        .bind(4, r.t)
        .bind(5, r.rx)
        .bind_blob(6, r.pos.data(), r.pos.size())
        .bind_blob(7, r.strain.data(), r.strain.size())
        .run();
  }
  void insert(const TopoRow& r) {
    stmt("INSERT INTO surface_topology VALUES (?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, int64_t{r.version})
        .bind(3, r.rx)
        .bind_blob(4, r.pos.data(), r.pos.size())
        .bind_blob(5, r.tri.data(), r.tri.size())
        .bind_blob(6, r.reg.data(), r.reg.size())
        .bind(7, r.names)
        .run();
  }
  void insert(const StatusRow& r) {
    count(r.topic, r.s.seq, r.rx, Losses::kExpected);
    const msgs::ServerStatus& s = r.s;
    const auto u = [](uint64_t v) { return static_cast<int64_t>(v); };
    stmt(
        "INSERT INTO server_status VALUES "
        "(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, u(s.seq))
        .bind(3, int64_t{s.wall_time_ns})
        .bind(4, r.rx)
        .bind(5, std::string(msgs::run_state_name(s.state)))
        .bind(6, s.real_time_factor)
        .bind(7, u(s.steps))
        .bind(8, u(s.deadline_misses))
        .bind(9, u(s.frames_accepted))
        .bind(10, u(s.samples_accepted))
        .bind(11, u(s.rejected.non_finite))
        .bind(12, u(s.rejected.channel_count))
        .bind(13, u(s.rejected.sample_rate))
        .bind(14, u(s.rejected.too_large))
        .bind(15, u(s.rejected.empty))
        .bind(16, u(s.rejected.seq_not_increasing))
        .bind(17, u(s.rejected.time_not_increasing))
        .bind(18, u(s.rejected.queue_full))
        .bind(19, u(s.gaps_filled))
        .bind(20, u(s.samples_filled))
        .bind(21, u(s.stream_restarts))
        .bind(22, u(s.simulation_resets))
        .bind(23, u(s.publish_errors))
        .bind(24, s.step_compute_us_max)
        .bind(25, s.mvc)
        .bind(26, r.error)
        .bind(27, u(s.frames_lost))
        .bind(28, u(s.rejected.out_of_range))
        .bind(29, u(s.motion_frames_accepted))
        .bind(30, u(msgs::rejected_total(s.motion_rejected)))
        .bind(31, u(s.motion_frames_lost))
        .bind(32, u(s.motion_holds))
        .bind(33, int64_t{s.motion_stale})
        .bind(34, u(s.preconditioner_refreshes))
        .bind(35, u(s.late_refreshes))
        .bind(36, u(s.refresh_waits))
        .bind(37, int64_t{s.deterministic})
        .bind(38, u(s.motion_gaps_filled))
        .run();
  }
  void insert(const MusclesRow& r) {
    stmt("INSERT INTO muscle_info VALUES (?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, r.rx)
        .bind(3, r.daemon)
        .bind(4, r.version)
        .bind(5, r.muscles)
        .run();
  }

  msgs::Participant participant_;
  Database db_;
  msgs::WaitSet ws_;
  std::unique_ptr<msgs::Reader<msgs::MuscleInfo>> muscles_reader_;
  int muscles_id_ = 0;
  std::set<std::string> muscles_, streams_;
  std::vector<Subscription> subs_;
  std::mutex subs_mutex_, pending_mutex_;
  std::vector<Row> pending_;
  std::map<std::string, int> topic_ids_;  // the subscribing thread's
  std::map<int, std::string> names_;      // the main thread's (written with the topic rows)
  std::map<std::string, TopicCount> counts_;
  std::map<int, SeqSeen> last_seq_;
  std::map<std::string, std::unique_ptr<Statement>> statements_;
  std::atomic<bool> stop_{false};
};

}  // namespace
}  // namespace myofem::clients

int main(int argc, char** argv) {
  using namespace myofem::clients;
  std::string out;
  std::vector<std::string> muscles, streams;
  bool all = false, overwrite = false;
  double duration = 0, commit_s = 0.25;
  myofem::msgs::DomainSettings domain;
  CLI::App app{"myofem-record: myofem topics to a SQLite recording"};
  app.set_version_flag("--version", myofem::version_text("myofem-record"));
  app.add_option("--out", out, "Recording file (.db)")->required();
  app.add_option("--muscle", muscles, "Record a muscle's state, mesh, topology and status");
  app.add_option("--emg", streams, "Record an EMG stream's frames and info");
  app.add_flag("--all", all, "Every muscle on the domain (rt/myofem/muscles) and its EMG stream");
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
    if (muscles.empty() && streams.empty() && !all)
      throw std::invalid_argument("nothing to record: give --muscle, --emg or --all");
    if (!(commit_s > 0 && commit_s <= 1))
      throw std::invalid_argument("--commit: accepted (0, 1] s");
    if (std::FILE* f = std::fopen(out.c_str(), "r")) {
      std::fclose(f);
      if (!overwrite) throw std::invalid_argument(out + ": exists (--overwrite to replace it)");
      std::remove(out.c_str());
      std::remove((out + "-wal").c_str());
      std::remove((out + "-shm").c_str());
    }
    Recorder rec(out, domain);
    for (const auto& m : muscles) rec.add_muscle(m);
    for (const auto& e : streams) rec.add_stream(e);
    std::thread taker([&] { rec.take_loop(all); });
    const int64_t start = monotonic_ns();
    size_t rows = 0;
    // A commit that fails (the disk full, the file gone) stops the recording: the file keeps
    // every transaction committed before it, and the taker thread is joined before we report.
    std::string failure;
    const auto commit = [&] {  // false once a commit failed (`failure` says why)
      try {
        rows += rec.commit();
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
    rec.print_summary();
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
