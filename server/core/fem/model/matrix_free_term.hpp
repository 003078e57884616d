#pragma once
// A symmetric term of the system matrix that an iterative solver applies without assembling
// it: the system is A + T, with A assembled on the model's pattern and T (the nearly
// incompressible material's volume tangent) coupling every pair of nodes that share a patch,
// a pattern several times wider. A CG product with T costs a few flops per patch entry where
// the assembled blocks cost 18 per pair; only the preconditioner's factor, refreshed a few
// times a second, needs T's blocks.

namespace myofem {

class MatrixFreeTerm {
 public:
  virtual ~MatrixFreeTerm() = default;
  /// y += T x, on the free degrees of freedom (x, y of the system's size). Does not allocate.
  virtual void multiply_add(const double* x, double* y) const = 0;
  /// Adds T's 3x3 blocks into `values` (9 per block, row-major) of the full pattern: the
  /// model's pattern widened by T's couplings (FemModel::full_pattern()). Does not allocate.
  virtual void add_blocks(double* values) const = 0;
};

}  // namespace myofem
