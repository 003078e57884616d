#pragma once
// The element pass four tetrahedra at a time: the same corotational force and stiffness as
// CorotationalElement, with the rest data stored structure-of-arrays so that each 3x3 operation
// runs on four elements in one AVX2 register. Scatter into the node forces and the matrix
// blocks stays scalar (lanes may share nodes). It is most of an implicit step's time, so it
// runs on two threads: the elements are batched within the parts of a fixed ElementPartition,
// the two halves at once and the separator after them, on one thread or two alike.

#include <vector>

#include <Eigen/Core>

#include "fem/model/fem_model.hpp"
#include "fem/parallel/parallel_tasks.hpp"

namespace myofem {

class BatchedElementPass {
 public:
  explicit BatchedElementPass(const FemModel& model);

  /// Adds force_scale * f_e(F + c L, R) of every element into `forces` (3 x nodes) and, when
  /// `values` is given, stiffness_scale * K_e(R) [+ K_sigma when `geometric`] into the matrix
  /// block values (the model's pattern). Returns the number of elements with det F <= 0.
  /// The two halves run as two `tasks`; every sum is in the same order with one thread or two.
  int run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c, double force_scale,
          double stiffness_scale, bool geometric, Eigen::Matrix3Xd* forces, double* values,
          ParallelTasks& tasks = inline_tasks()) const;

  /// Elements of the separator (run after the two halves, on one thread).
  int separator_elements() const { return separator_elements_; }

 private:
  struct PassInputs {
    const Eigen::Matrix3Xd& x;
    const Eigen::Matrix3Xd* v;
    double c, force_scale, stiffness_scale;
    bool geometric;
    Eigen::Matrix3Xd* forces;
    double* values;
  };
  int run_batches(int first, int last, const PassInputs& in) const;

  // Parts of the ElementPartition: half 0, half 1, separator.
  static constexpr int kParts = 3;
  const FemModel& model_;
  int batches_ = 0, separator_elements_ = 0;
  int part_batches_[kParts + 1] = {};  // first batch of each part
  // Per batch of 4 lanes, 4 doubles each: dm_inv (9, row-major), rest frame^T (9, row-major),
  // V lambda, V mu.
  static constexpr int kFields = 20;
  std::vector<double> rest_;
  std::vector<int> nodes_;  // per batch: 4 nodes x 4 lanes, lane-minor; -(n + 1) pads a part
  std::vector<int> slots_;  // per batch: 10 slots x 4 lanes, as FemModel::block_slot
};

}  // namespace myofem
