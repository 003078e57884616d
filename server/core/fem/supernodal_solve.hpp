#pragma once
// Triangular solves with a copy of a CHOLMOD supernodal factor held in single precision.
//
// As a preconditioner the factor needs no more than float accuracy, and the solve is bound by
// reading the factor: half the bytes and 8-wide AVX2 lanes make it several times faster than
// CHOLMOD's double solve, which for this size spends much of its time in per-supernode BLAS
// calls. Solves into persistent buffers: no allocation.

#include <vector>

struct cholmod_factor_struct;

namespace myofem {

class SupernodalSolve {
 public:
  /// Copies the numeric factor L (L L^T = P A P^T) of a supernodal CHOLMOD factor.
  /// Returns false (and keeps nothing) if the factor is not supernodal LL^T.
  bool load(const cholmod_factor_struct* L);
  /// x = A^-1 b through the float factor (b, x of size n, may not alias).
  void solve(const double* b, double* x) const;
  bool loaded() const { return n_ > 0; }

 private:
  int n_ = 0;
  std::vector<int> super_, pi_, px_, rows_, perm_;
  std::vector<float> values_;
  mutable std::vector<float> y_, work_;
};

}  // namespace myofem
