#include "clients/common/recording_reader.hpp"

#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "clients/common/recording_schema.hpp"

namespace myofem::clients {
namespace {

// The recording's schema version, once it is one this program reads.
int readable_version(Database& db, const std::string& path) {
  const std::string no_version = path + ": not a myofem recording (no meta.schema_version)";
  std::string version;
  try {
    Statement v(db, "SELECT value FROM meta WHERE key = 'schema_version'");
    if (!v.next()) throw std::runtime_error(no_version);
    version = v.text(0);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(no_version);  // no meta table: another program's database
  }
  for (int k = kOldestReadableSchemaVersion; k <= kRecordingSchemaVersion; ++k)
    if (version == std::to_string(k)) return k;
  throw std::runtime_error(path + ": schema version " + version + ", this program reads " +
                           std::to_string(kOldestReadableSchemaVersion) + " to " +
                           std::to_string(kRecordingSchemaVersion));
}

const std::string& existing(const std::string& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(path + ": no such file");
  return path;
}

template <class T>
std::vector<T> array_of(const Statement& q, int col) {
  std::vector<T> out(q.bytes(col) / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), q.blob(col), out.size() * sizeof(T));
  return out;
}

std::vector<recorded::Topic> topics_of(Statement& q) {
  std::vector<recorded::Topic> out;
  while (q.next()) out.push_back({static_cast<int>(q.integer(0)), q.text(1), q.text(2)});
  return out;
}

}  // namespace

RecordingReader::RecordingReader(const std::string& path)
    : db_(existing(path), false), version_(readable_version(db_, path)) {}

bool RecordingReader::has_table(const std::string& table) {
  Statement q(db_, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  q.bind(1, table);
  return q.next();
}

std::vector<recorded::Topic> RecordingReader::topics() {
  Statement q(db_, "SELECT id, name, type FROM topic ORDER BY name");
  return topics_of(q);
}

std::vector<recorded::Topic> RecordingReader::topics_of_type(const std::string& type) {
  Statement q(db_, "SELECT id, name, type FROM topic WHERE type = ? ORDER BY name");
  q.bind(1, type);
  return topics_of(q);
}

void RecordingReader::emg_frames(int topic_id,
                                 const std::function<bool(const recorded::EmgFrame&)>& f) {
  Statement q(db_,
              "SELECT seq, t0_ns, sample_rate_hz, channel_count, samples FROM emg_frame "
              "WHERE topic_id = ? ORDER BY t0_ns, seq");
  q.bind(1, int64_t{topic_id});
  while (q.next()) {
    const recorded::EmgFrame frame{static_cast<uint64_t>(q.integer(0)), q.integer(1), q.real(2),
                                   static_cast<uint32_t>(q.integer(3)), array_of<float>(q, 4)};
    if (!f(frame)) return;
  }
}

std::vector<std::string> RecordingReader::channel_labels(int topic_id) {
  // The labels come from the stream's info topic, <emg topic>/info.
  Statement q(db_,
              "SELECT i.channel_labels FROM emg_stream_info i JOIN topic t ON t.id = i.topic_id "
              "WHERE t.name = (SELECT name FROM topic WHERE id = ?) || '/info' "
              "ORDER BY i.receive_ns DESC LIMIT 1");
  q.bind(1, int64_t{topic_id});
  std::vector<std::string> names;
  if (!q.next()) return names;
  const std::string labels = q.text(0);
  size_t start = 0;
  while (!labels.empty() && start <= labels.size()) {
    const size_t comma = labels.find(',', start);
    names.push_back(
        labels.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

void RecordingReader::motion_frames(int topic_id,
                                    const std::function<bool(const recorded::MotionFrame&)>& f) {
  if (!has_table("motion_frame")) return;  // a recording before schema 3
  Statement q(db_,
              "SELECT t.name, f.seq, f.t0_ns, f.sample_rate_hz, f.samples FROM motion_frame f "
              "JOIN topic t ON t.id = f.topic_id WHERE ? = 0 OR f.topic_id = ? "
              "ORDER BY f.t0_ns, f.seq");
  q.bind(1, int64_t{topic_id}).bind(2, int64_t{topic_id});
  while (q.next()) {
    const recorded::MotionFrame frame{q.text(0), static_cast<uint64_t>(q.integer(1)), q.integer(2),
                                      q.real(3), array_of<float>(q, 4)};
    if (!f(frame)) return;
  }
}

std::vector<recorded::SurfaceTopology> RecordingReader::surface_topologies(
    const std::string& topology_topic) {
  Statement q(db_,
              "SELECT s.mesh_version, s.rest_positions, s.triangles, s.triangle_region FROM "
              "surface_topology s JOIN topic t ON t.id = s.topic_id WHERE t.name = ? ORDER BY "
              "s.receive_ns");
  q.bind(1, topology_topic);
  std::vector<recorded::SurfaceTopology> out;
  while (q.next())
    out.push_back(
        {q.integer(0), array_of<float>(q, 1), array_of<uint32_t>(q, 2), array_of<uint8_t>(q, 3)});
  return out;
}

void RecordingReader::surface_frames(int topic_id,
                                     const std::function<bool(const recorded::SurfaceFrame&)>& f) {
  Statement q(db_,
              "SELECT mesh_version, sim_time_ns, positions, strain FROM surface_frame WHERE "
              "topic_id = ? ORDER BY sim_time_ns, seq");
  q.bind(1, int64_t{topic_id});
  while (q.next()) {
    const recorded::SurfaceFrame frame{q.integer(0), q.integer(1), array_of<float>(q, 2),
                                       array_of<float>(q, 3)};
    if (!f(frame)) return;
  }
}

std::vector<recorded::StateSample> RecordingReader::states(int topic_id) {
  Statement q(db_,
              "SELECT sim_time_ns, activation, force_n FROM muscle_state WHERE topic_id = ? ORDER "
              "BY sim_time_ns, seq");
  q.bind(1, int64_t{topic_id});
  std::vector<recorded::StateSample> out;
  while (q.next()) out.push_back({q.integer(0), q.real(1), q.real(2)});
  return out;
}

std::vector<recorded::JointMoment> RecordingReader::joint_moments(int topic_id) {
  std::vector<recorded::JointMoment> out;
  if (!has_table("joint_state")) return out;
  Statement q(db_,
              "SELECT sim_time_ns, joint, net_torque_n_m FROM joint_state WHERE topic_id = ? "
              "ORDER BY sim_time_ns, seq");
  q.bind(1, int64_t{topic_id});
  while (q.next()) out.push_back({q.integer(0), q.text(1), q.real(2)});
  return out;
}

}  // namespace myofem::clients
