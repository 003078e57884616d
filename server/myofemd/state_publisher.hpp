#pragma once
// A host's publisher thread: the step loop's states (each muscle's, a limb's joint's), surface
// frames and replies (and the reception's refusals) to their DDS writers, the ServerStatus_ at
// the status rate and on every change of mode, and the logs the step loop may not write.

#include <string>
#include <vector>

#include "mesh/tet_mesh.hpp"
#include "msgs/dds.hpp"
#include "myofemd/host_channels.hpp"

namespace myofem::daemon {

/// What a host publishes on: its name (commands' replies, and a limb's joint and status) and its
/// muscles' (their states, surfaces and status).
struct HostOutputs {
  std::string name;
  std::vector<std::string> muscles;  ///< a lone muscle: {name}
  std::string joint;                 ///< a limb's hinge: publishes rt/myofem/<name>/joint; "": none
};

class StatePublisher {
 public:
  /// Creates the writers; `deterministic` is the daemon's mode, which the status reports.
  /// @throws msgs::DdsError.
  StatePublisher(HostOutputs outputs, const msgs::Participant& participant, double status_rate_hz,
                 bool deterministic, HostChannels& channels);

  /// Publishes muscle k's surface topology (transient-local: late viewers get it).
  /// @throws DdsError.
  void publish_topology(size_t k, const Surface& surface, const Eigen::Matrix3Xd& rest);
  /// The thread's body: until channels.stop, then one more pass for what the step loop left.
  void run();

 private:
  void publish_queues();
  void publish_reply(const ReplySlot& r);
  void publish_status(int64_t period_ns);
  void log_mode_change(int mode);

  /// One muscle's writers (and, for a limb's own name, its status alone).
  struct Writers {
    std::string name;
    msgs::Writer<msgs::MuscleState> state;
    msgs::Writer<msgs::SurfaceFrame> mesh;
    msgs::Writer<msgs::SurfaceTopology> topology;
    msgs::Writer<msgs::ServerStatus> status;
  };

  HostOutputs out_;
  const std::string& name_;  // out_.name
  HostChannels& ch_;
  int64_t status_period_ns_;
  bool deterministic_;
  std::vector<Writers> muscles_;
  msgs::Writer<msgs::ServerStatus> host_status_;  // a limb's, on its own name
  msgs::Writer<msgs::JointState> joint_writer_;   // a limb's
  msgs::Writer<msgs::CommandReply> reply_writer_;
  uint64_t status_seq_ = 0, last_resets_ = 0, last_late_refreshes_ = 0;
  int64_t last_sim_time_ns_ = 0;
  int last_mode_ = -1;
  bool last_motion_stale_ = false;
};

}  // namespace myofem::daemon
