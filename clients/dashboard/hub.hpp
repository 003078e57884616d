#pragma once
// The dashboard bridge's one shared object: the latest of everything the DDS side saw, per
// muscle, and for each browser a cursor of what it has been sent. The DDS thread writes, the
// WebSocket thread reads, under one mutex held only to copy.
//
// Why cursors, not queues: a browser that reads slowly must get the newest mesh frame and the
// most recent states, never a backlog. Each connection owns a Cursor (a few counters per
// muscle); next() compares it with the hub and produces the one message it is missing most,
// so what a slow client costs is bounded by the hub's own storage, whatever its speed.

#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace myofem::dashboard {

/// One MuscleState_ as the page plots it.
struct StatePoint {
  uint64_t seq = 0;
  double sim_time_s = 0;     // s
  double excitation = 0;     // [0, 1]
  double activation = 0;     // [0, 1]
  double force_n = 0;        // N, tendon force
  double ce_strain = 0;      // mean contractile strain
  double mtu_length_m = 0;   // m, muscle-tendon length (moves with driven attachments)
  int64_t published_ns = 0;  // wall clock (ns since the epoch) when the daemon wrote it
};

/// One JointState_ as the page plots it (a hosted limb's step).
struct JointPoint {
  uint64_t seq = 0;
  double sim_time_s = 0;      // s
  double angle_rad = 0;       // rad from the rest pose
  double net_torque_n_m = 0;  // N m, the muscles' torques summed
  double co_contraction = 0;  // [0, 1]
  /// Per muscle of the limb, in its order: torque about the axis (N m), moment arm (m).
  std::vector<double> torque_n_m, moment_arm_m;
};

/// A hosted limb (from its JointState_: the hinge's and the muscles' names).
struct LimbDescription {
  std::string name, joint;
  std::vector<std::string> muscles;
  std::array<double, 3> axis{}, centre{};  // the hinge's, in the meshes' frame (m)
};

/// What the DDS side knows of a hosted muscle (from rt/myofem/muscles).
struct MuscleDescription {
  std::string name, daemon, emg_stream;
  std::string limb;  // the limb it is a muscle of; empty: a lone muscle
  uint32_t tetrahedra = 0, surface_vertices = 0, surface_triangles = 0;
  double step_s = 0;  // s
};

/// Binary mesh messages: a 32-byte little-endian header, then float32 xyz per vertex, then
/// (frames only) float32 contractile strain per vertex. Offsets keep Float32Array alignment.
struct MeshHeader {
  uint32_t kind;          // kRestPositions or kFrame
  uint32_t muscle_id;     // the id in the "muscles" message
  uint32_t mesh_version;  // the topology it belongs to
  uint32_t vertices;
  uint64_t seq;
  int64_t sim_time_ns;
};
static_assert(sizeof(MeshHeader) == 32);
inline constexpr uint32_t kRestPositions = 1;
inline constexpr uint32_t kFrame = 2;

/// A message for one browser: text (JSON) or binary.
struct Message {
  bool binary = false;
  std::string text;
  std::vector<uint8_t> bytes;
};

class Hub {
 public:
  /// States kept per muscle (at 2 ms steps, 4 s): what a client that fell behind can still get.
  explicit Hub(size_t state_capacity = 2048);

  /// Per-connection record of what was sent. Default-constructed: nothing yet.
  struct Cursor {
    uint64_t muscles_version = 0;
    struct PerMuscle {
      uint64_t topology_version = 0, mesh_count = 0, state_count = 0, status_version = 0;
      bool rest_pending = false;  // the topology's JSON went, its rest positions not yet
    };
    std::vector<PerMuscle> muscles;
    uint64_t limbs_version = 0;
    std::vector<uint64_t> joint_count;  // per limb: joint states sent
    size_t rotate = 0;                  // fairness across muscles
    uint64_t states_skipped = 0;        // states this client never got (it fell behind the ring)
    uint64_t mesh_frames_skipped = 0;
  };

  // --- DDS side -----------------------------------------------------------------------------
  /// The id of `m.name`, adding it when new (ids are stable for the hub's life).
  uint32_t add_muscle(const MuscleDescription& m);
  /// Replaces the topology: `json` is the whole "topology" message, `rest` the kRestPositions
  /// binary message. Clients get both again, then frames of this version.
  void set_topology(uint32_t id, uint32_t mesh_version, std::string json,
                    std::vector<uint8_t> rest);
  /// Replaces the latest mesh frame (a kFrame binary message).
  void set_mesh_frame(uint32_t id, uint32_t mesh_version, const std::vector<uint8_t>& frame);
  void push_state(uint32_t id, const StatePoint& s);
  /// Replaces the status (`json`: the whole "status" message).
  void set_status(uint32_t id, std::string json);
  /// The id of limb `l.name`, adding it when new or announcing it again when its hinge or
  /// muscles changed (ids are stable for the hub's life).
  uint32_t add_limb(const LimbDescription& l);
  /// `p`'s per-muscle vectors hold one value per muscle of the limb (else the point is dropped).
  void push_joint(uint32_t id, const JointPoint& p);

  // --- WebSocket side -----------------------------------------------------------------------
  /// Fills `out` with the next message `c` lacks and advances `c`; false when it has it all.
  /// Order: the muscle list, the limb list, then per muscle (rotating) topology + rest
  /// positions, status, states since the cursor (one batch, at most the ring), the latest mesh
  /// frame, and per limb its joint states since the cursor (one batch, at most the ring).
  bool next(Cursor& c, Message& out);

  size_t muscle_count() const;

 private:
  struct Feed {
    MuscleDescription desc;
    uint64_t topology_version = 0;
    uint32_t mesh_version = 0;
    std::string topology_json;
    std::vector<uint8_t> rest;
    uint64_t mesh_count = 0;
    std::vector<uint8_t> mesh;  // latest frame
    std::vector<StatePoint> ring;
    uint64_t state_count = 0;  // states pushed in all; ring[i % capacity]
    uint64_t status_version = 0;
    std::string status_json;
  };
  struct JointFeed {
    LimbDescription desc;
    std::vector<JointPoint> ring;
    uint64_t count = 0;  // points pushed in all; ring[i % capacity]
  };
  bool next_for(uint32_t id, Cursor& c, Message& out);
  bool next_joint(uint32_t id, Cursor& c, Message& out);
  std::string muscles_json() const;
  std::string limbs_json() const;
  std::string joints_json(const JointFeed& f, uint32_t id, uint64_t from, uint64_t to) const;
  std::string states_json(const Feed& f, uint32_t id, uint64_t from, uint64_t to) const;

  mutable std::mutex mu_;
  size_t capacity_;
  uint64_t muscles_version_ = 0, limbs_version_ = 0;
  std::vector<Feed> feeds_;
  std::vector<JointFeed> joints_;
};

}  // namespace myofem::dashboard
