#pragma once
// A hosted muscle's reception thread: DDS -> EmgFrameCheck -> the EMG queue (and, for a driven
// muscle, its motion stream -> the motion queue, by the same rules), and commands -> the command
// queue once validated (a refused one goes to the publisher as a reply).

#include <string>
#include <vector>

#include "msgs/dds.hpp"
#include "myofemd/command_check.hpp"
#include "myofemd/frame_intake.hpp"
#include "myofemd/host_channels.hpp"
#include "setup/daemon_config.hpp"

namespace myofem::daemon {

class Reception {
 public:
  /// Creates the readers and their waitset; the motion reader when `driven` (the muscle has
  /// driven attachments). @throws msgs::DdsError.
  Reception(const io::MuscleHostConfig& muscle, const io::DaemonConfig& daemon,
            const msgs::Participant& participant, HostChannels& channels, bool driven);

  /// The thread's body: until channels.stop, then returns.
  void run();
  /// Makes run() see the stop now (thread-safe).
  void wake() { waitset_.wake(); }

 private:
  void receive_frames();
  void receive_motion();
  void receive_commands();
  void receive_stream_info();
  void refuse(const msgs::Command& c, const std::string& why);

  const io::MuscleHostConfig& cfg_;
  HostChannels& ch_;
  FrameIntake intake_, motion_intake_;
  bool driven_;
  CommandScope scope_;  // its labels: from the stream's info
  msgs::Reader<msgs::EmgFrame> emg_reader_;
  msgs::Reader<msgs::MotionFrame> motion_reader_;  // empty unless driven
  msgs::Reader<msgs::EmgStreamInfo> info_reader_;
  msgs::Reader<msgs::Command> cmd_reader_;
  msgs::WaitSet waitset_;
};

}  // namespace myofem::daemon
