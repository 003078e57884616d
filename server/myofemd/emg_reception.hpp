#pragma once
// A hosted muscle's reception thread: DDS -> EmgFrameCheck -> the EMG queue, and commands ->
// the command queue once validated (a refused one goes to the publisher as a reply).

#include <string>
#include <vector>

#include "command_check.hpp"
#include "frame_intake.hpp"
#include "host_channels.hpp"
#include "io/daemon_config.hpp"
#include "msgs/dds.hpp"

namespace myofem::daemon {

class EmgReception {
 public:
  /// Creates the readers and their waitset. @throws msgs::DdsError.
  EmgReception(const io::MuscleHostConfig& muscle, const io::DaemonConfig& daemon,
               const msgs::Participant& participant, HostChannels& channels);

  /// The thread's body: until channels.stop, then returns.
  void run();
  /// Makes run() see the stop now (thread-safe).
  void wake() { waitset_.wake(); }

 private:
  void receive_frames();
  void receive_commands();
  void receive_stream_info();
  void refuse(const msgs::Command& c, const std::string& why);

  const io::MuscleHostConfig& cfg_;
  HostChannels& ch_;
  FrameIntake intake_;
  CommandScope scope_;  // its labels: from the stream's info
  msgs::Reader<msgs::EmgFrame> emg_reader_;
  msgs::Reader<msgs::EmgStreamInfo> info_reader_;
  msgs::Reader<msgs::Command> cmd_reader_;
  msgs::WaitSet waitset_;
};

}  // namespace myofem::daemon
