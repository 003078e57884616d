#pragma once
// A hosted muscle's publisher thread: the step loop's states, surface frames and replies (and
// the reception's refusals) to their DDS writers, the ServerStatus_ at the status rate and on
// every change of mode, and the logs the step loop may not write.

#include <string>

#include "mesh/tet_mesh.hpp"
#include "msgs/dds.hpp"
#include "myofemd/host_channels.hpp"

namespace myofem::daemon {

class StatePublisher {
 public:
  /// Creates the writers; `deterministic` is the daemon's mode, which the status reports.
  /// @throws msgs::DdsError.
  StatePublisher(std::string muscle, const msgs::Participant& participant, double status_rate_hz,
                 bool deterministic, HostChannels& channels);

  /// Publishes the surface's topology (transient-local: late viewers get it). @throws DdsError.
  void publish_topology(const Surface& surface, const Eigen::Matrix3Xd& rest);
  /// The thread's body: until channels.stop, then one more pass for what the step loop left.
  void run();

 private:
  void publish_queues();
  void publish_reply(const ReplySlot& r);
  void publish_status(int64_t period_ns);
  void log_mode_change(int mode);

  std::string name_;
  HostChannels& ch_;
  int64_t status_period_ns_;
  bool deterministic_;
  msgs::Writer<msgs::MuscleState> state_writer_;
  msgs::Writer<msgs::SurfaceFrame> mesh_writer_;
  msgs::Writer<msgs::SurfaceTopology> topology_writer_;
  msgs::Writer<msgs::ServerStatus> status_writer_;
  msgs::Writer<msgs::CommandReply> reply_writer_;
  uint64_t status_seq_ = 0, last_resets_ = 0, last_late_refreshes_ = 0;
  int64_t last_sim_time_ns_ = 0;
  int last_mode_ = -1;
  bool last_motion_stale_ = false;
};

}  // namespace myofem::daemon
