#include "clients/common/recording_writer.hpp"

#include <cstdio>

#include "clients/common/recording_schema.hpp"

namespace myofem::clients {

using namespace recording;

RecordingWriter::RecordingWriter(const std::string& path, const std::string& writer_name)
    : db_(path, true) {
  db_.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  db_.exec(kRecordingSchema);
  Statement meta(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES (?, ?)");
  meta.bind(1, std::string("schema_version"))
      .bind(2, std::to_string(kRecordingSchemaVersion))
      .run();
  meta.bind(1, std::string("writer")).bind(2, writer_name).run();
}

RecordingWriter::~RecordingWriter() = default;

void RecordingWriter::write(const std::vector<Row>& rows) {
  if (rows.empty()) return;
  // The counts say what the file holds: a failed transaction's rows are not counted.
  const auto counts_before = counts_;
  const auto seqs_before = last_seq_;
  const auto names_before = names_;
  db_.exec("BEGIN");
  try {
    for (const Row& r : rows) std::visit([this](const auto& x) { insert(x); }, r);
    db_.exec("COMMIT");
  } catch (...) {
    // Leave the file as the last commit left it (a full disk can refuse the commit itself).
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    counts_ = counts_before;
    last_seq_ = seqs_before;
    names_ = names_before;
    throw;
  }
}

Statement& RecordingWriter::statement(const char* sql) {
  auto& s = statements_[sql];
  if (!s) s = std::make_unique<Statement>(db_, sql);
  return *s;
}

void RecordingWriter::count(int topic, uint64_t seq, int64_t receive_ns, Losses losses) {
  TopicCount& c = counts_[names_[topic]];
  ++c.samples;
  const auto it = last_seq_.find(topic);
  if (it == last_seq_.end()) {
    last_seq_[topic] = {seq, receive_ns};
    return;
  }
  const SeqSeen before = it->second;
  it->second = {seq, receive_ns};
  if (seq <= before.seq) {
    ++c.restarts;
    note_gap(topic, "restart", before, seq, receive_ns, 0);
    std::fprintf(stderr, "myofem-record: %s: a new publisher (seq %llu -> %llu) after %.1f s\n",
                 names_[topic].c_str(), static_cast<unsigned long long>(before.seq),
                 static_cast<unsigned long long>(seq),
                 static_cast<double>(receive_ns - before.receive_ns) * 1e-9);
  } else if (seq > before.seq + 1) {
    const uint64_t lost = seq - before.seq - 1;
    c.lost += lost;
    if (losses == Losses::kNoted) note_gap(topic, "lost", before, seq, receive_ns, lost);
  }
}

void RecordingWriter::note_gap(int topic, const char* kind, SeqSeen before, uint64_t seq,
                               int64_t receive_ns, uint64_t lost) {
  statement("INSERT INTO gap VALUES (?,?,?,?,?,?,?)")
      .bind(1, int64_t{topic})
      .bind(2, std::string(kind))
      .bind(3, static_cast<int64_t>(before.seq))
      .bind(4, static_cast<int64_t>(seq))
      .bind(5, before.receive_ns)
      .bind(6, receive_ns)
      .bind(7, static_cast<int64_t>(lost))
      .run();
}

void RecordingWriter::insert(const TopicRow& r) {
  statement("INSERT INTO topic(id, name, type) VALUES (?, ?, ?)")
      .bind(1, int64_t{r.id})
      .bind(2, r.name)
      .bind(3, r.type)
      .run();
  names_[r.id] = r.name;
}

void RecordingWriter::insert(const EmgRow& r) {
  count(r.topic, r.frame.seq, r.receive_ns, Losses::kNoted);
  statement("INSERT INTO emg_frame VALUES (?,?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, static_cast<int64_t>(r.frame.seq))
      .bind(3, int64_t{r.frame.t0_ns})
      .bind(4, r.receive_ns)
      .bind(5, r.frame.sample_rate_hz)
      .bind(6, int64_t{r.frame.channel_count})
      .bind(7, static_cast<int64_t>(r.samples.size() / 4))
      .bind_blob(8, r.samples.data(), r.samples.size())
      .run();
}

void RecordingWriter::insert(const MotionRow& r) {
  count(r.topic, r.seq, r.receive_ns, Losses::kNoted);
  statement("INSERT INTO motion_frame VALUES (?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, static_cast<int64_t>(r.seq))
      .bind(3, r.t0_ns)
      .bind(4, r.receive_ns)
      .bind(5, r.sample_rate_hz)
      .bind(6, static_cast<int64_t>(r.samples.size() / 4))
      .bind_blob(7, r.samples.data(), r.samples.size())
      .run();
}

void RecordingWriter::insert(const StreamInfoRow& r) {
  statement("INSERT INTO emg_stream_info VALUES (?,?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, r.receive_ns)
      .bind(3, r.stream)
      .bind(4, r.sample_rate_hz)
      .bind(5, int64_t{r.channel_count})
      .bind(6, r.channel_labels)
      .bind(7, r.units)
      .bind(8, r.device)
      .run();
}

void RecordingWriter::insert(const StateRow& r) {
  count(r.topic, r.state.seq, r.receive_ns, Losses::kNoted);
  const msgs::MuscleState& s = r.state;
  statement("INSERT INTO muscle_state VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, static_cast<int64_t>(s.seq))
      .bind(3, int64_t{s.sim_time_ns})
      .bind(4, int64_t{s.source_time_ns})
      .bind(5, r.receive_ns)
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

void RecordingWriter::insert(const JointRow& r) {
  count(r.topic, r.seq, r.receive_ns, Losses::kNoted);
  statement("INSERT INTO joint_state VALUES (?,?,?,?,?,?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, static_cast<int64_t>(r.seq))
      .bind(3, r.sim_time_ns)
      .bind(4, r.source_time_ns)
      .bind(5, r.receive_ns)
      .bind(6, r.joint)
      .bind(7, r.angle_rad)
      .bind(8, r.angular_velocity_rad_s)
      .bind(9, r.net_torque_n_m)
      .bind(10, r.co_contraction)
      .bind(11, int64_t{r.step_ok})
      .bind(12, int64_t{r.at_limit})
      .run();
  for (size_t k = 0; k < r.muscles.size(); ++k) {
    const JointRow::Muscle& m = r.muscles[k];
    statement("INSERT INTO joint_muscle VALUES (?,?,?,?,?,?,?,?,?,?)")
        .bind(1, int64_t{r.topic})
        .bind(2, static_cast<int64_t>(r.seq))
        .bind(3, static_cast<int64_t>(k))
        .bind(4, m.name)
        .bind(5, m.force_n)
        .bind(6, m.force_x_n)
        .bind(7, m.force_y_n)
        .bind(8, m.force_z_n)
        .bind(9, m.torque_n_m)
        .bind(10, m.moment_arm_m)
        .run();
  }
}

void RecordingWriter::insert(const SurfaceRow& r) {
  count(r.topic, r.seq, r.receive_ns, Losses::kExpected);
  statement("INSERT INTO surface_frame VALUES (?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, int64_t{r.mesh_version})
      .bind(3, static_cast<int64_t>(r.seq))
      .bind(4, r.sim_time_ns)
      .bind(5, r.receive_ns)
      .bind_blob(6, r.positions.data(), r.positions.size())
      .bind_blob(7, r.strain.data(), r.strain.size())
      .run();
}

void RecordingWriter::insert(const TopologyRow& r) {
  statement("INSERT INTO surface_topology VALUES (?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, int64_t{r.mesh_version})
      .bind(3, r.receive_ns)
      .bind_blob(4, r.rest_positions.data(), r.rest_positions.size())
      .bind_blob(5, r.triangles.data(), r.triangles.size())
      .bind_blob(6, r.triangle_region.data(), r.triangle_region.size())
      .bind(7, r.region_names)
      .run();
}

void RecordingWriter::insert(const StatusRow& r) {
  count(r.topic, r.status.seq, r.receive_ns, Losses::kExpected);
  const msgs::ServerStatus& s = r.status;
  const auto u = [](uint64_t v) { return static_cast<int64_t>(v); };
  statement(
      "INSERT INTO server_status VALUES "
      "(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, u(s.seq))
      .bind(3, int64_t{s.wall_time_ns})
      .bind(4, r.receive_ns)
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
      .bind(26, r.last_error)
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

void RecordingWriter::insert(const MusclesRow& r) {
  statement("INSERT INTO muscle_info VALUES (?,?,?,?,?)")
      .bind(1, int64_t{r.topic})
      .bind(2, r.receive_ns)
      .bind(3, r.daemon)
      .bind(4, r.version)
      .bind(5, r.muscles)
      .run();
}

}  // namespace myofem::clients
