#pragma once
// A muscle's free tendon: the belly's end (an attachment's nodes, free in the FEM) tied to one
// point on a bone by a fan of tension-only springs, one per node, that meet at the point. The
// tendon the segmented belly lacks (a real arm's biceps ends at its musculotendinous junction,
// its distal tendon runs on to the radial tuberosity): the tendon's line, not the belly's, then
// sets the moment arm, and a joint that shortens the muscle-tendon unit slackens the tendon
// instead of crushing the belly. The point moves with its bone (MuscleSimulator drives it);
// each spring's slack length is its rest length, so the tendon is slack at rest and carries the
// belly's pull when stretched.
//
// Node i's spring, of stiffness k / n (N/m: the n springs in parallel are the tendon's k), at
// length l_i = |p - x_i| from the anchor p, pulls it toward p with T_i = (k / n) max(l_i - L_i,
// 0). Its tangent K_i = -df_i/dx_i = (k / n) u u^T + (T_i / l_i)(I - u u^T), u = (p - x_i) / l_i,
// is a 3 x 3 block on node i's diagonal: the fan adds nothing to the system's pattern.

#include <vector>

#include <Eigen/Core>

#include "fem/model/fem_model.hpp"
#include "fem/model/force_field.hpp"

namespace myofem {

class TendonFan final : public ForceField {
 public:
  /// Ties `nodes` of `model` (each free) to `anchor` (m, at rest), the whole tendon of
  /// `stiffness` (N/m). @throws std::invalid_argument for a fixed or out-of-range node, no node,
  /// a stiffness not > 0 and finite, or an anchor not finite or on a node (no direction).
  TendonFan(const FemModel& model, std::vector<int> nodes, const Eigen::Vector3d& anchor,
            double stiffness);

  /// Where the tendon inserts (m) for the next contribute() (the bone's pose at the step's end).
  void set_anchor(const Eigen::Vector3d& p) { anchor_ = p; }
  const Eigen::Vector3d& anchor() const { return anchor_; }
  const Eigen::Vector3d& rest_anchor() const { return rest_anchor_; }
  double stiffness() const { return stiffness_; }

  /// The tendon's force on the muscle at positions `x` (3 x nodes, m): the springs' sum (N). Its
  /// opposite acts on the bone at anchor(). Does not allocate.
  Eigen::Vector3d force_on_muscle(const Eigen::Matrix3Xd& x) const;

  void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, const ForceScales& scales,
                  Eigen::Matrix3Xd* forces, BlockSparseMatrix* matrix) override;

 private:
  std::vector<int> nodes_;
  std::vector<int> diagonal_block_;  // per node, its diagonal block in the model's pattern
  std::vector<double> slack_;        // per node, L_i (m)
  Eigen::Vector3d rest_anchor_, anchor_;
  double stiffness_, each_;  // N/m: the tendon's, and each spring's
};

/// Two fields as one (the fibers and a tendon into one implicit step).
class ForceFieldPair final : public ForceField {
 public:
  ForceFieldPair(ForceField& first, ForceField& second) : first_(first), second_(second) {}
  void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, const ForceScales& scales,
                  Eigen::Matrix3Xd* forces, BlockSparseMatrix* matrix) override {
    first_.contribute(x, v, scales, forces, matrix);
    second_.contribute(x, v, scales, forces, matrix);
  }

 private:
  ForceField& first_;
  ForceField& second_;
};

}  // namespace myofem
