#pragma once
// What the muscles of a limb do to its joint: each attachment's load on its body, its torque
// about the hinge axis and its moment arm, from the FEM's reactions at the attachment's nodes
// (the 3D force where it acts, not an assumed line of action), and the joint's net torque and
// co-contraction.

#include <vector>

#include <Eigen/Core>

#include "limb/hinge.hpp"
#include "sim/free_tendon.hpp"

namespace myofem {

/// The load a muscle puts on a body through one attachment.
struct AttachmentLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N, on the body (minus the reactions)
  /// N m about the hinge axis: sum over the nodes of ((x_i - centre) x f_i) . axis, positive
  /// turning the child the way a positive angle does.
  double torque = 0;
  /// m: torque / |force|, the perpendicular distance of the force's line from the axis when
  /// the force is normal to it; 0 without force.
  double moment_arm = 0;
};

/// The load of the attachment whose nodes are `nodes`, from the positions `x` (m, 3 x the
/// mesh's nodes) and the reactions at them (N, the supports' forces on the muscle, column j at
/// nodes[j]) at the end of a step. Does not allocate.
AttachmentLoad attachment_load(const Eigen::Matrix3Xd& x,
                               const Eigen::Ref<const Eigen::Matrix3Xd>& reactions,
                               const std::vector<int>& nodes, const Hinge& hinge);

/// The load a free tendon (sim/free_tendon.hpp) puts on the hinge's child through its strands'
/// ends, from the positions `x` (m) at the end of a step. Does not allocate.
AttachmentLoad tendon_load(const FreeTendon& tendon, const Eigen::Matrix3Xd& x, const Hinge& hinge);

/// The co-contraction index of a joint, from its muscles' torques (N m, signed as
/// AttachmentLoad::torque): 2 min(T+, T-) / (T+ + T-), T+ the sum of the positive torques and
/// T- that of the negative ones' magnitudes (Falconer & Winter 1985's EMG ratio, taken on the
/// torques). 0: one side alone acts; 1: the two sides cancel. 0 when no muscle pulls.
double co_contraction_index(const std::vector<double>& torques);

}  // namespace myofem
