#pragma once
// The FEM's state: a copyable value (save it, compare it). A run resumes from the whole
// simulation's state, of which this is a part (MuscleDriver::save, sim/muscle_driver.hpp).

#include <Eigen/Core>

#include "fem/model/fem_model.hpp"

namespace myofem {

struct FemState {
  Eigen::Matrix3Xd x;  ///< node positions (m), 3 x nodes; fixed nodes hold their prescribed place
  /// node velocities (m/s), 3 x nodes; at fixed nodes the prescribed one (zero for a support,
  /// the attachment's for a driven one), with which the step moves them
  Eigen::Matrix3Xd v;

  /// The model's rest configuration, at rest.
  static FemState at_rest(const FemModel& model) {
    return {model.mesh().rest, Eigen::Matrix3Xd::Zero(3, model.node_count())};
  }
  /// Back to the rest configuration in place. Does not allocate (sizes unchanged).
  void set_rest(const FemModel& model) {
    x = model.mesh().rest;
    v.setZero();
  }
};

}  // namespace myofem
