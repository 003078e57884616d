#include "fem/supernodal_solve.hpp"

#include <cholmod.h>

#include <algorithm>

namespace myofem {

bool SupernodalSolve::load(const cholmod_factor* L) {
  n_ = 0;
  if (L == nullptr || !L->is_super || !L->is_ll || L->xtype != CHOLMOD_REAL) return false;
  const int ns = static_cast<int>(L->nsuper);
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* px = static_cast<const int*>(L->px);
  super_.assign(super, super + ns + 1);
  pi_.assign(pi, pi + ns + 1);
  px_.assign(px, px + ns + 1);
  rows_.assign(static_cast<const int*>(L->s), static_cast<const int*>(L->s) + pi[ns]);
  perm_.assign(static_cast<const int*>(L->Perm), static_cast<const int*>(L->Perm) + L->n);
  const double* x = static_cast<const double*>(L->x);
  values_.assign(x, x + px[ns]);
  int max_rows = 0;
  for (int s = 0; s < ns; ++s) max_rows = std::max(max_rows, pi[s + 1] - pi[s]);
  y_.assign(L->n, 0.0f);
  work_.assign(max_rows, 0.0f);
  n_ = static_cast<int>(L->n);
  return true;
}

void SupernodalSolve::solve(const double* b, double* x) const {
  float* __restrict y = y_.data();
  float* __restrict t = work_.data();
  for (int k = 0; k < n_; ++k) y[k] = static_cast<float>(b[perm_[k]]);
  const int ns = static_cast<int>(super_.size()) - 1;

  // Forward: L y = P b, one supernode (a dense column block) at a time.
  for (int s = 0; s < ns; ++s) {
    const int k1 = super_[s], nc = super_[s + 1] - k1;
    const int nr = pi_[s + 1] - pi_[s];
    const int* rows = rows_.data() + pi_[s];
    const float* X = values_.data() + px_[s];  // column-major, leading dimension nr
    float* ys = y + k1;
    // Dense lower-triangular block, then the rows below it into t.
    for (int j = 0; j < nc; ++j) {
      const float* col = X + j * nr;
      const float yj = ys[j] / col[j];
      ys[j] = yj;
#pragma omp simd
      for (int i = j + 1; i < nc; ++i) ys[i] -= col[i] * yj;
    }
    const int below = nr - nc;
    if (below == 0) continue;
    std::fill(t, t + below, 0.0f);
    // t += X_below * ys, four columns per pass over t (a quarter of the loads and stores of t).
    int j = 0;
    for (; j + 4 <= nc; j += 4) {
      const float* __restrict c0 = X + j * nr + nc;
      const float* __restrict c1 = c0 + nr;
      const float* __restrict c2 = c1 + nr;
      const float* __restrict c3 = c2 + nr;
      const float y0 = ys[j], y1 = ys[j + 1], y2 = ys[j + 2], y3 = ys[j + 3];
#pragma omp simd
      for (int i = 0; i < below; ++i) t[i] += c0[i] * y0 + c1[i] * y1 + c2[i] * y2 + c3[i] * y3;
    }
    for (; j < nc; ++j) {
      const float* __restrict col = X + j * nr + nc;
      const float yj = ys[j];
#pragma omp simd
      for (int i = 0; i < below; ++i) t[i] += col[i] * yj;
    }
    for (int i = 0; i < below; ++i) y[rows[nc + i]] -= t[i];
  }

  // Backward: L^T z = y, supernodes in reverse.
  for (int s = ns - 1; s >= 0; --s) {
    const int k1 = super_[s], nc = super_[s + 1] - k1;
    const int nr = pi_[s + 1] - pi_[s];
    const int* rows = rows_.data() + pi_[s];
    const float* X = values_.data() + px_[s];
    float* ys = y + k1;
    const int below = nr - nc;
    for (int i = 0; i < below; ++i) t[i] = y[rows[nc + i]];
    // ys -= X_below^T t, four dot products per pass over t (independent accumulators).
    int j = 0;
    for (; j + 4 <= nc; j += 4) {
      const float* __restrict c0 = X + j * nr + nc;
      const float* __restrict c1 = c0 + nr;
      const float* __restrict c2 = c1 + nr;
      const float* __restrict c3 = c2 + nr;
      float d0 = 0.0f, d1 = 0.0f, d2 = 0.0f, d3 = 0.0f;
#pragma omp simd reduction(+ : d0, d1, d2, d3)
      for (int i = 0; i < below; ++i) {
        d0 += c0[i] * t[i];
        d1 += c1[i] * t[i];
        d2 += c2[i] * t[i];
        d3 += c3[i] * t[i];
      }
      ys[j] -= d0;
      ys[j + 1] -= d1;
      ys[j + 2] -= d2;
      ys[j + 3] -= d3;
    }
    for (; j < nc; ++j) {
      const float* __restrict col = X + j * nr + nc;
      float dot = 0.0f;
#pragma omp simd reduction(+ : dot)
      for (int i = 0; i < below; ++i) dot += col[i] * t[i];
      ys[j] -= dot;
    }
    for (int j = nc - 1; j >= 0; --j) {
      const float* __restrict col = X + j * nr;
      float dot = 0.0f;
#pragma omp simd reduction(+ : dot)
      for (int i = j + 1; i < nc; ++i) dot += col[i] * ys[i];
      ys[j] = (ys[j] - dot) / col[j];
    }
  }
  for (int k = 0; k < n_; ++k) x[perm_[k]] = y[k];
}

}  // namespace myofem
