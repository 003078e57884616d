#pragma once
// The element pass four tetrahedra at a time: the same corotational force and stiffness as
// CorotationalElement, with the rest data stored structure-of-arrays so that each 3x3 operation
// runs on four elements in one AVX2 register. Scatter into the node forces and the matrix
// blocks stays scalar (lanes may share nodes). It is most of an implicit step's time.

#include <vector>

#include <Eigen/Core>

#include "fem/fem_model.hpp"

namespace myofem {

class BatchedElementPass {
 public:
  explicit BatchedElementPass(const FemModel& model);

  /// Adds force_scale * f_e(F + c L, R) of every element into `forces` (3 x nodes) and, when
  /// `values` is given, stiffness_scale * K_e(R) [+ K_sigma when `geometric`] into the matrix
  /// block values (the model's pattern). Returns the number of elements with det F <= 0.
  int run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c, double force_scale,
          double stiffness_scale, bool geometric, Eigen::Matrix3Xd* forces, double* values) const;

 private:
  const FemModel& model_;
  int batches_ = 0;
  // Per batch of 4 lanes, 4 doubles each: dm_inv (9, row-major), rest frame^T (9, row-major),
  // V lambda, V mu.
  static constexpr int kFields = 20;
  std::vector<double> rest_;
  std::vector<int> nodes_;  // per batch: 4 nodes x 4 lanes, lane-minor; -1 pads the last batch
  std::vector<int> slots_;  // per batch: 10 slots x 4 lanes, as FemModel::block_slot
};

}  // namespace myofem
