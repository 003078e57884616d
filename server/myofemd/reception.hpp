#pragma once
// A host's reception thread: DDS -> EmgFrameCheck -> the EMG queue (and, for a driven muscle or
// limb, its motion stream -> the motion queue, by the same rules), and commands -> the command
// queue once validated (a refused one goes to the publisher as a reply).

#include <string>
#include <vector>

#include "msgs/dds.hpp"
#include "myofemd/command_check.hpp"
#include "myofemd/frame_intake.hpp"
#include "myofemd/host_channels.hpp"
#include "setup/daemon_config.hpp"

namespace myofem::daemon {

/// What a host takes off the wire: a muscle's one channel, or a limb's stream whole.
struct HostInputs {
  std::string name;        ///< rt/myofem/<name>/command and .../motion
  std::string emg_stream;  ///< rt/myofem/emg/<emg_stream>
  int channel_count = 1;   ///< channels its frames must carry
  double sample_rate_hz = 2000;
  std::vector<int> channels;  ///< those queued for the step loop, in this order
  /// Each muscle's name and channel, in the host's order: SET_MVC names one by its channel.
  std::vector<std::pair<std::string, int>> muscles;
  bool motion = false;  ///< a motion stream drives it (driven attachments, a driven joint)
  double motion_rate_hz = 100;
};

/// A lone muscle's inputs (its channel; motion when `driven`).
HostInputs muscle_inputs(const io::MuscleHostConfig& muscle, bool driven);

class Reception {
 public:
  /// Creates the readers and their waitset; the motion reader when `in.motion`.
  /// @throws msgs::DdsError.
  Reception(HostInputs in, const io::DaemonConfig& daemon, const msgs::Participant& participant,
            HostChannels& channels);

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

  HostInputs in_;
  HostChannels& ch_;
  FrameIntake intake_, motion_intake_;
  std::vector<CommandScope> scopes_;  // per muscle; their labels: from the stream's info
  msgs::Reader<msgs::EmgFrame> emg_reader_;
  msgs::Reader<msgs::MotionFrame> motion_reader_;  // empty unless driven
  msgs::Reader<msgs::EmgStreamInfo> info_reader_;
  msgs::Reader<msgs::Command> cmd_reader_;
  msgs::WaitSet waitset_;
};

}  // namespace myofem::daemon
