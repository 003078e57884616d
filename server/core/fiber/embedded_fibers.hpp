#pragma once
// Contractile fibers embedded in the tet mesh (Berranen et al.): polylines of points held by
// barycentric coordinates in the tets, so their resolution is independent of the mesh. Each
// pair of consecutive points is a Hill contractile element pulling them together with
//   Fce = a fl(eps) fv(eps_dot) F0 / Nf,  eps = (l - l_opt) / l_opt,  eps_dot = dl/dt / l_opt,
// spread to the tets' nodes by the barycentric weights. As a ForceField it also gives its
// Jacobian to the implicit step: per element G = (F / l)(I - u u^T) + max(dF/dl, 0) u u^T and
// max(dF/d eps_dot, 0) / l_opt u u^T (the descending limb's negative slope is left out, which
// keeps the system positive definite; the force itself is exact).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "fem/model/fem_model.hpp"
#include "fem/model/force_field.hpp"
#include "fiber/hill_curves.hpp"
#include "mesh/tet_mesh.hpp"

namespace myofem {

/// Strain statistics of the contractile elements (unitless, 1/s).
struct FiberStats {
  double strain_mean = 0, strain_min = 0, strain_max = 0;
  double strain_rate_mean = 0;
};

class EmbeddedFibers final : public ForceField {
 public:
  /// Embeds `fibers` (each a polyline of >= 2 points, m, in the rest configuration) in `mesh`.
  /// Optimal lengths are `optimal_length_ratio` times the rest lengths of the segments. Fiber f
  /// develops `force_share[f]` of F0 (unitless, summing to 1: the cross-section it stands for),
  /// or F0 / fiber count when `force_share` is empty.
  /// @throws std::invalid_argument naming the fiber and point outside the mesh, a fiber with
  ///   fewer than 2 points or a zero-length segment, a share count that is not the fiber count,
  ///   or invalid Hill parameters.
  EmbeddedFibers(const TetMesh& mesh, const std::vector<std::vector<Eigen::Vector3d>>& fibers,
                 const HillParams& hill, double optimal_length_ratio = 1.0,
                 const std::vector<double>& force_share = {});

  /// Node pairs the fibers couple (for FemModel's pattern).
  std::vector<std::array<int, 2>> couplings() const;
  /// Resolves the matrix slots in `model`'s pattern (built with couplings()). Call once before
  /// contribute() with a matrix.
  void bind(const FemModel& model);

  /// Uniform activation (unitless, [0, 1]) of every element.
  void set_activation(double a) { activation_ = a; }
  double activation() const { return activation_; }
  /// Scales every optimal length by `ratio` of its rest length (> 0).
  void set_optimal_length_ratio(double ratio);

  void contribute(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, const ForceScales& scales,
                  Eigen::Matrix3Xd* forces, BlockSparseMatrix* matrix) override;

  /// Statistics and total fiber force at the state of the last contribute() call.
  const FiberStats& stats() const { return stats_; }
  /// Sum over elements of Fce (N) at the last contribute(), divided by the elements per fiber:
  /// the muscle's contractile force.
  double contractile_force() const { return contractile_force_; }
  /// The fibers' pull on their last points along `axis` (unit vector): sum over fibers of the
  /// last element's force component along it (N). This is what the distal attachment feels from
  /// the fibers; less than contractile_force() where the spindle slants the fibers.
  double axial_force() const { return axial_force_; }
  void set_axis(const Eigen::Vector3d& axis) { axis_ = axis.normalized(); }

  /// Contractile strain (unitless) of every element at the last contribute().
  const std::vector<double>& element_strains() const { return element_strain_; }
  /// Rest midpoint (m) of element k.
  Eigen::Vector3d element_rest_midpoint(const TetMesh& mesh, int k) const;
  int fiber_count() const { return fiber_count_; }
  int element_count() const { return static_cast<int>(elements_.size()); }
  const HillParams& hill() const { return hill_; }
  /// Rest position (m) of every fiber point, fiber by fiber.
  Eigen::Matrix3Xd point_positions(const Eigen::Matrix3Xd& x) const;

 private:
  struct Point {
    std::array<int, 4> node{};
    std::array<double, 4> weight{};
    int count = 0;  // nodes with a non-zero weight
  };
  struct Element {
    int p, q;            // points
    double rest_length;  // m
    double optimal_length;
  };
  struct MatrixEntry {
    int slot;            // 2 * block + transposed (G is symmetric: orientation is irrelevant)
    double coefficient;  // sum of w_p(a) w_q(b) s_pq
  };
  Eigen::Vector3d at(const Point& p, const Eigen::Matrix3Xd& x) const;
  void spread(const Point& p, const Eigen::Vector3d& f, Eigen::Matrix3Xd* forces) const;

  HillParams hill_;
  double activation_ = 0;
  int fiber_count_ = 0, elements_per_fiber_ = 1;
  std::vector<Point> points_;
  std::vector<Element> elements_;
  std::vector<int> entry_start_;
  std::vector<MatrixEntry> entries_;
  std::vector<char> last_of_fiber_;  // per element: the fiber's last
  FiberStats stats_;
  std::vector<double> element_strain_;
  std::vector<double> element_force_;  // N per element: its fiber's share of F0 (empty: equal)
  double contractile_force_ = 0, axial_force_ = 0;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
};

}  // namespace myofem
