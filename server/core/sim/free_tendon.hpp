#pragma once
// A muscle's free tendon: the belly's end (an attachment's nodes, free in the FEM) tied to a
// point on a bone by a bundle of tension-only strands, one per node. The tendon the segmented
// belly lacks (a real arm's biceps ends at its musculotendinous junction, its distal tendon runs
// on to the radial tuberosity): the tendon's line, not the belly's, then sets the moment arm,
// and a joint that shortens the muscle-tendon unit slackens the tendon instead of crushing the
// belly. The point moves with its bone (MuscleSimulator drives it).
//
// Strand i runs from node i to its end e_i = p + (X_i - C), p the anchor (where it inserts) and X_i
// - C the node's rest offset from the end's centroid C: the strands are parallel at rest and keep
// that orientation as p moves (a bundle with no bending stiffness, inserting over a footprint the
// size of the belly's end; the footprint takes the strands' forces where they act, so the bone's
// torque is theirs, couple included). Strands converging on p instead give the real elbow's
// biceps the same moment arms within 0.3 mm at 1.5 times the step's cost (the CG iterations of
// their transverse stiffness T_i / l_i), and pinch a soft end: with a 10 MPa aponeurosis both
// forms inverted a tet at the biceps' tip under a full contraction. Each strand,
// of stiffness k / n (N/m: the n in parallel are the tendon's k) and slack length its rest
// length, pulls its node toward e_i with T_i = (k / n) max(l_i - L_i, 0), l_i = |e_i - x_i|. Its
// tangent K_i = -df_i/dx_i = (k / n) u u^T + (T_i / l_i)(I - u u^T), u = (e_i - x_i) / l_i, is a
// 3 x 3 block on node i's diagonal: the tendon adds nothing to the system's pattern.

#include <vector>

#include <Eigen/Core>

#include "fem/model/fem_model.hpp"
#include "fem/model/force_field.hpp"

namespace myofem {

class FreeTendon final : public ForceField {
 public:
  /// Ties `nodes` of `model` (each free) to `anchor` (m, at rest: where it inserts), the whole
  /// tendon of `stiffness` (N/m). @throws std::invalid_argument for a fixed or out-of-range node,
  /// no node, a stiffness not > 0 and finite, or an anchor not finite or leaving a strand no
  /// length.
  FreeTendon(const FemModel& model, std::vector<int> nodes, const Eigen::Vector3d& anchor,
             double stiffness);

  /// Where the tendon inserts (m) for the next contribute() (the bone's pose at the step's end).
  void set_anchor(const Eigen::Vector3d& p) { anchor_ = p; }
  const Eigen::Vector3d& anchor() const { return anchor_; }
  const Eigen::Vector3d& rest_anchor() const { return rest_anchor_; }
  double stiffness() const { return stiffness_; }

  /// The tendon's force on the muscle at positions `x` (3 x nodes, m): the strands' sum (N). Its
  /// opposite acts on the bone, at the strands' ends. Does not allocate.
  Eigen::Vector3d force_on_muscle(const Eigen::Matrix3Xd& x) const;
  /// The strands' torque on the bone about the axis `axis` (unit) through `centre` (m): the sum
  /// of ((e_i - centre) x -f_i) . axis (N m). Does not allocate.
  double torque_on_bone(const Eigen::Matrix3Xd& x, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& axis) const;

  void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, const ForceScales& scales,
                  Eigen::Matrix3Xd* forces, BlockSparseMatrix* matrix) override;

 private:
  /// Strand i's pull on its node at positions x (N), zero when slack.
  Eigen::Vector3d pull(size_t i, const Eigen::Matrix3Xd& x) const;

  std::vector<int> nodes_;
  std::vector<int> diagonal_block_;      // per node, its diagonal block in the model's pattern
  std::vector<Eigen::Vector3d> offset_;  // per node, X_i - C (m)
  std::vector<double> slack_;            // per node, L_i (m)
  Eigen::Vector3d rest_anchor_, anchor_;
  double stiffness_, each_;  // N/m: the tendon's, and each strand's
};

}  // namespace myofem
