#pragma once
// Reads a myofem recording (recording_schema.hpp, docs/recording-format.md): opens it read-only,
// refuses a file that is not one or is of a schema version this program does not read, and
// gives its rows typed and in time order. Every program that reads recordings reads them here.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clients/common/sqlite_db.hpp"

namespace myofem::clients {

/// Rows as a reader sees them: times in ns, arrays decoded from their little-endian blobs.
namespace recorded {
struct Topic {
  int id;
  std::string name, type;  ///< rt/myofem/..., the IDL type (MuscleState_, ...)
};
struct EmgFrame {
  uint64_t seq;
  int64_t t0_ns;
  double sample_rate_hz;
  uint32_t channel_count;
  std::vector<float> samples;  ///< V, channel-interleaved
};
struct MotionFrame {
  std::string topic;  ///< rt/myofem/<muscle>/motion
  uint64_t seq;
  int64_t t0_ns;
  double sample_rate_hz;
  std::vector<float> values;  ///< m of muscle-tendon length or rad of joint angle
};
struct SurfaceTopology {
  int64_t mesh_version;
  std::vector<float> rest_positions;     ///< xyz per vertex (m)
  std::vector<uint32_t> triangles;       ///< three vertex indices each
  std::vector<uint8_t> triangle_region;  ///< one per triangle
};
struct SurfaceFrame {
  int64_t mesh_version, sim_time_ns;
  std::vector<float> positions;  ///< xyz per vertex (m)
  std::vector<float> strain;     ///< contractile strain per vertex
};
struct StateSample {
  int64_t sim_time_ns;
  double activation, force_n;
};
struct JointMoment {
  int64_t sim_time_ns;
  std::string joint;  ///< the hinge's name
  double net_torque_n_m;
};
}  // namespace recorded

class RecordingReader {
 public:
  /// @throws std::runtime_error "PATH: no such file", "PATH: not a myofem recording (no
  ///   meta.schema_version)" or "PATH: schema version V, this program reads 1 to N".
  explicit RecordingReader(const std::string& path);

  const std::string& path() const { return db_.path(); }
  int schema_version() const { return version_; }

  /// Every recorded topic, by name.
  std::vector<recorded::Topic> topics();
  /// Those of IDL type `type` (e.g. "EmgFrame_"), by name.
  std::vector<recorded::Topic> topics_of_type(const std::string& type);

  /// The EMG frames of `topic_id`, in time order (t0, then seq); false from `f` stops.
  void emg_frames(int topic_id, const std::function<bool(const recorded::EmgFrame&)>& f);
  /// The channel labels of EMG topic `topic_id` from its stream's info topic (the last one
  /// received); empty when none was recorded.
  std::vector<std::string> channel_labels(int topic_id);
  /// The motion frames of `topic_id`, or of every topic with 0, in time order; none in a
  /// recording before schema 3.
  void motion_frames(int topic_id, const std::function<bool(const recorded::MotionFrame&)>& f);
  /// The topologies of `topology_topic` (rt/myofem/<muscle>/mesh_topology), as received.
  std::vector<recorded::SurfaceTopology> surface_topologies(const std::string& topology_topic);
  /// The surface frames of `topic_id`, in simulation-time order.
  void surface_frames(int topic_id, const std::function<bool(const recorded::SurfaceFrame&)>& f);
  /// The activation and force of state topic `topic_id`, in simulation-time order.
  std::vector<recorded::StateSample> states(int topic_id);
  /// The net torque of joint topic `topic_id` (rt/myofem/<limb>/joint), in simulation-time
  /// order; none in a recording before schema 5.
  std::vector<recorded::JointMoment> joint_moments(int topic_id);

  /// The file, for a query of its own (a table's columns as they are, e.g.).
  Database& database() { return db_; }

 private:
  bool has_table(const std::string& table);

  Database db_;
  int version_;
};

}  // namespace myofem::clients
