#pragma once
// The YAML configuration of a limb (config/limb-paper.yaml): its bodies, its hinge, how the
// joint runs (isometric, driven by an angle, free), and its muscles, each a simulation config
// as a lone muscle has (config/paper.yaml), the EMG channel that drives it and the body of each
// of its attachments. Strict as every config: unknown keys, wrong types and values out of range
// are errors naming the file, the line and the key.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "limb/joint_dynamics.hpp"
#include "limb/limb_definition.hpp"
#include "setup/simulation_config.hpp"

namespace myofem::io {

enum class JointMode {
  kIsometric,  ///< the joint held at its rest pose: what a dynamometer measures
  kDriven,     ///< the joint angle from a file or a topic: kinematics in, torques out
  kFree,       ///< the joint turns under the muscles, gravity and an external torque
};

struct LimbMuscleConfig {
  std::string name;
  RunConfig run;                                     ///< its simulation config
  std::string channel;                               ///< the EMG recording's channel label
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< m: its mesh moved by this
  std::map<std::string, std::string> body_of;        ///< attachment name -> body
};

struct LimbConfig {
  std::string path;  ///< the file it was read from
  std::string name = "limb";
  std::vector<std::string> bodies;
  Hinge hinge;  ///< range in rad (the file's range_deg converted)
  JointMode mode = JointMode::kIsometric;
  BodyInertia child;  ///< mode free: the hinge's child's mass properties
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< m/s^2, mode free
  double external_torque = 0;  ///< N m about the axis on the child, mode free
  std::vector<LimbMuscleConfig> muscles;
  std::map<std::string, int> lines;  ///< key path -> line, for messages
};

/// Whether `path` is a limb's config (it has a top-level `limb` section) rather than a
/// muscle's. @throws std::runtime_error as load_yaml_map.
bool is_limb_config(const std::string& path);

/// Reads and validates a limb's config and every muscle's simulation config it names
/// (relative to it). @throws std::runtime_error "FILE:LINE: ..." naming the key: unknown keys,
/// a zero axis, a range without the rest pose, an unknown body, an attachment without a body,
/// a body with no inertia in the free mode, and any error of a muscle's config (naming that file
/// and the key that brought it in).
LimbConfig load_limb_config(const std::string& path);

/// Builds the limb: every muscle loaded (load_muscle) and moved by its offset, each attachment
/// on its body, each muscle on the channel of `channels` (the recording's labels) its config
/// names. @throws std::runtime_error "FILE:LINE: ..." for a channel the recording lacks and
/// what validate_limb refuses (muscles on different clocks, one that does not cross the joint).
LimbDefinition load_limb(const LimbConfig& config, const std::vector<std::string>& channels);

}  // namespace myofem::io
