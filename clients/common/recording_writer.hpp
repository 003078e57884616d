#pragma once
// Writes a myofem recording (recording_schema.hpp, docs/recording-format.md): the schema, its
// version and the column order of every table are this class's, so no program writes rows of
// its own. One thread owns a writer: myofem-record's main thread, fed by its DDS thread's rows.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "clients/common/sqlite_db.hpp"
#include "msgs/topics.hpp"

namespace myofem::clients {

/// The rows a writer takes, one type per table; receive_ns is when the sample arrived
/// (monotonic ns), blobs are the wire's arrays as little-endian bytes.
namespace recording {
struct TopicRow {
  int id;
  std::string name, type;  ///< rt/myofem/..., the IDL type (MuscleState_, ...)
};
struct EmgRow {
  int topic;
  msgs::EmgFrame frame;  ///< its samples left empty: they are `samples`
  std::vector<uint8_t> samples;
  int64_t receive_ns;
};
struct MotionRow {
  int topic;
  uint64_t seq;
  int64_t t0_ns;
  double sample_rate_hz;
  std::vector<uint8_t> samples;
  int64_t receive_ns;
};
struct StreamInfoRow {
  int topic;
  int64_t receive_ns;
  std::string stream, channel_labels, units, device;  ///< labels comma-separated
  double sample_rate_hz;
  uint32_t channel_count;
};
struct StateRow {
  int topic;
  msgs::MuscleState state;
  int64_t receive_ns;
};
/// One JointState_, its strings and sequence copied out.
struct JointRow {
  struct Muscle {
    std::string name;
    double force_n, force_x_n, force_y_n, force_z_n, torque_n_m, moment_arm_m;
  };
  int topic;
  uint64_t seq;
  int64_t sim_time_ns, source_time_ns;
  std::string joint;
  double angle_rad, angular_velocity_rad_s, net_torque_n_m, co_contraction;
  bool step_ok, at_limit;
  std::vector<Muscle> muscles;
  int64_t receive_ns;
};
struct SurfaceRow {
  int topic;
  uint32_t mesh_version;
  uint64_t seq;
  int64_t sim_time_ns;
  std::vector<uint8_t> positions, strain;
  int64_t receive_ns;
};
struct TopologyRow {
  int topic;
  uint32_t mesh_version;
  std::vector<uint8_t> rest_positions, triangles, triangle_region;
  std::string region_names;  ///< comma-separated
  int64_t receive_ns;
};
struct StatusRow {
  int topic;
  msgs::ServerStatus status;  ///< its strings left null: `last_error` holds its one we keep
  std::string last_error;
  int64_t receive_ns;
};
struct MusclesRow {
  int topic;
  std::string daemon, version, muscles;  ///< muscles: "name:stream,..."
  int64_t receive_ns;
};
using Row = std::variant<TopicRow, EmgRow, MotionRow, StreamInfoRow, StateRow, JointRow, SurfaceRow,
                         TopologyRow, StatusRow, MusclesRow>;
}  // namespace recording

/// What a recording holds of one topic so far: the samples, the seq numbers never received,
/// and the new publishers seen (the seq went back).
struct TopicCount {
  uint64_t samples = 0, lost = 0, restarts = 0;
};

class RecordingWriter {
 public:
  /// Creates the recording at `path` (a new file: remove an old one first), WAL mode, with the
  /// schema and meta (schema_version, writer = `writer_name`). @throws std::runtime_error.
  RecordingWriter(const std::string& path, const std::string& writer_name);
  ~RecordingWriter();

  /// Writes `rows` in one transaction, in order (a topic's TopicRow before its samples), and
  /// counts each topic's samples and sequence breaks (noted in the gap table). If any fails,
  /// or the commit does, the transaction is rolled back: the file and the counts stay as the
  /// last write left them, and the error is thrown.
  void write(const std::vector<recording::Row>& rows);

  /// Per topic name, what the file holds.
  const std::map<std::string, TopicCount>& counts() const { return counts_; }

 private:
  struct SeqSeen {
    uint64_t seq;
    int64_t receive_ns;
  };
  // Which sequence breaks go into the gap table: a new publisher always; lost samples only
  // where the QoS is reliable (best-effort, keep-last mesh frames and latched status skip by
  // design).
  enum class Losses { kNoted, kExpected };
  void count(int topic, uint64_t seq, int64_t receive_ns, Losses losses);
  void note_gap(int topic, const char* kind, SeqSeen before, uint64_t seq, int64_t receive_ns,
                uint64_t lost);
  Statement& statement(const char* sql);
  void insert(const recording::TopicRow& r);
  void insert(const recording::EmgRow& r);
  void insert(const recording::MotionRow& r);
  void insert(const recording::StreamInfoRow& r);
  void insert(const recording::StateRow& r);
  void insert(const recording::JointRow& r);
  void insert(const recording::SurfaceRow& r);
  void insert(const recording::TopologyRow& r);
  void insert(const recording::StatusRow& r);
  void insert(const recording::MusclesRow& r);

  Database db_;
  std::map<int, std::string> names_;  // topic id -> name, from the topic rows written
  std::map<std::string, TopicCount> counts_;
  std::map<int, SeqSeen> last_seq_;
  std::map<std::string, std::unique_ptr<Statement>> statements_;
};

}  // namespace myofem::clients
