#include "msgs/topics.hpp"

namespace myofem::msgs {

std::string emg_topic(std::string_view s) { return "rt/myofem/emg/" + std::string(s); }
std::string emg_info_topic(std::string_view s) { return emg_topic(s) + "/info"; }
std::string state_topic(std::string_view m) { return "rt/myofem/" + std::string(m) + "/state"; }
std::string topology_topic(std::string_view m) {
  return "rt/myofem/" + std::string(m) + "/mesh_topology";
}
std::string mesh_topic(std::string_view m) { return "rt/myofem/" + std::string(m) + "/mesh"; }
std::string status_topic(std::string_view m) { return "rt/myofem/" + std::string(m) + "/status"; }
std::string command_topic(std::string_view m) { return "rt/myofem/" + std::string(m) + "/command"; }
std::string reply_topic(std::string_view m) {
  return "rt/myofem/" + std::string(m) + "/command_reply";
}

std::string motion_topic(std::string_view m) { return "rt/myofem/" + std::string(m) + "/motion"; }
std::string joint_topic(std::string_view l) { return "rt/myofem/" + std::string(l) + "/joint"; }

uint64_t rejected_total(const RejectCounts& r) {
  return r.non_finite + r.channel_count + r.sample_rate + r.too_large + r.empty +
         r.seq_not_increasing + r.time_not_increasing + r.queue_full + r.out_of_range;
}

const char* run_state_name(myofem_msg_dds__RunState_ s) {
  switch (s) {
    case myofem_msg_dds__RUNNING:
      return "running";
    case myofem_msg_dds__EMG_STALE:
      return "emg-stale";
    case myofem_msg_dds__PAUSED:
      return "paused";
    case myofem_msg_dds__FAULT:
      return "fault";
  }
  return "unknown";
}

}  // namespace myofem::msgs
