#pragma once
// The wire contract's topic names and the C types that travel on them (docs/wire-contract.md's
// table).

#include <string>
#include <string_view>

#include "Command.h"
#include "EmgFrame.h"
#include "EmgStreamInfo.h"
#include "JointState.h"
#include "MotionFrame.h"
#include "MuscleInfo.h"
#include "MuscleState.h"
#include "ServerStatus.h"
#include "SurfaceFrame.h"
#include "SurfaceTopology.h"
#include "msgs/dds.hpp"
#include "msgs/names.hpp"

namespace myofem::msgs {

using EmgFrame = myofem_msg_dds__EmgFrame_;
using MotionFrame = myofem_msg_dds__MotionFrame_;
using EmgStreamInfo = myofem_msg_dds__EmgStreamInfo_;
using HostedMuscle = myofem_msg_dds__HostedMuscle_;
using MuscleInfo = myofem_msg_dds__MuscleInfo_;
using MuscleState = myofem_msg_dds__MuscleState_;
using JointState = myofem_msg_dds__JointState_;
using JointMuscle = myofem_msg_dds__JointMuscle_;
using SurfaceTopology = myofem_msg_dds__SurfaceTopology_;
using SurfaceFrame = myofem_msg_dds__SurfaceFrame_;
using ServerStatus = myofem_msg_dds__ServerStatus_;
using RejectCounts = myofem_msg_dds__RejectCounts_;
using Command = myofem_msg_dds__Command_;
using CommandReply = myofem_msg_dds__CommandReply_;

#define MYOFEM_TOPIC_TRAITS(T)                                                                \
  template <>                                                                                 \
  struct TopicTraits<myofem_msg_dds__##T> {                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &myofem_msg_dds__##T##_desc; } \
  };
MYOFEM_TOPIC_TRAITS(EmgFrame_)
MYOFEM_TOPIC_TRAITS(MotionFrame_)
MYOFEM_TOPIC_TRAITS(EmgStreamInfo_)
MYOFEM_TOPIC_TRAITS(MuscleInfo_)
MYOFEM_TOPIC_TRAITS(MuscleState_)
MYOFEM_TOPIC_TRAITS(JointState_)
MYOFEM_TOPIC_TRAITS(SurfaceTopology_)
MYOFEM_TOPIC_TRAITS(SurfaceFrame_)
MYOFEM_TOPIC_TRAITS(ServerStatus_)
MYOFEM_TOPIC_TRAITS(Command_)
MYOFEM_TOPIC_TRAITS(CommandReply_)
#undef MYOFEM_TOPIC_TRAITS

std::string emg_topic(std::string_view stream);       ///< rt/myofem/emg/<stream>
std::string emg_info_topic(std::string_view stream);  ///< rt/myofem/emg/<stream>/info
inline std::string muscles_topic() { return "rt/myofem/muscles"; }
std::string state_topic(std::string_view muscle);     ///< rt/myofem/<muscle>/state
std::string topology_topic(std::string_view muscle);  ///< rt/myofem/<muscle>/mesh_topology
std::string mesh_topic(std::string_view muscle);      ///< rt/myofem/<muscle>/mesh
std::string status_topic(std::string_view muscle);    ///< rt/myofem/<muscle>/status
std::string command_topic(std::string_view muscle);   ///< rt/myofem/<muscle>/command
std::string reply_topic(std::string_view muscle);     ///< rt/myofem/<muscle>/command_reply
std::string motion_topic(std::string_view muscle);    ///< rt/myofem/<muscle>/motion
std::string joint_topic(std::string_view limb);       ///< rt/myofem/<limb>/joint

/// Frames rejected for any reason.
uint64_t rejected_total(const RejectCounts& r);

/// "running", "emg-stale", "paused", "fault".
const char* run_state_name(myofem_msg_dds__RunState_ s);

}  // namespace myofem::msgs
