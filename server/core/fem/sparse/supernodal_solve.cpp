#include "fem/sparse/supernodal_solve.hpp"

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
  n_ = static_cast<int>(L->n);
  split_tree();
  int max_rows = 0;
  for (int sn = 0; sn < ns; ++sn) max_rows = std::max(max_rows, pi[sn + 1] - pi[sn]);
  y_.assign(n_, 0.0f);
  for (int g = 0; g < 2; ++g) {
    work_[g].assign(max_rows, 0.0f);
    top_updates_[g].assign(n_ - top_column_, 0.0f);
  }
  return true;
}

void SupernodalSolve::load_values(const cholmod_factor* L) {
  const double* x = static_cast<const double*>(L->x);
  std::copy(x, x + values_.size(), values_.begin());
}

SupernodalSolve::Supernode SupernodalSolve::supernode(int s) const {
  const int first = super_[s];
  return {.first_column = first,
          .columns = super_[s + 1] - first,
          .rows = pi_[s + 1] - pi_[s],
          .row_index = rows_.data() + pi_[s],
          .values = values_.data() + px_[s]};
}

void SupernodalSolve::split_tree() {
  const int ns = static_cast<int>(super_.size()) - 1;
  // Supernodal elimination tree: a supernode's parent holds its first row below the triangle.
  std::vector<int> super_of_column(n_), parent(ns, -1);
  for (int sn = 0; sn < ns; ++sn)
    for (int k = super_[sn]; k < super_[sn + 1]; ++k) super_of_column[k] = sn;
  std::vector<std::vector<int>> children(ns);
  std::vector<int> roots;
  std::vector<double> cost(ns);  // factor entries of each subtree: what a solve reads
  for (int sn = 0; sn < ns; ++sn) {
    const int nc = super_[sn + 1] - super_[sn], nr = pi_[sn + 1] - pi_[sn];
    cost[sn] += static_cast<double>(nc) * nr;
    if (nr > nc) {
      parent[sn] = super_of_column[rows_[pi_[sn] + nc]];
      children[parent[sn]].push_back(sn);
      cost[parent[sn]] += cost[sn];  // parent > sn: its own cost is added when reached
    } else {
      roots.push_back(sn);
    }
  }
  // The top: the chain from a single root down to the first supernode with several children.
  std::vector<int> top, branches = roots;
  if (roots.size() == 1) {
    int sn = roots[0];
    top.push_back(sn);
    while (children[sn].size() == 1) top.push_back(sn = children[sn][0]);
    branches = children[sn];
  }
  // Deal the subtrees below it, largest first, to the lighter group.
  std::sort(branches.begin(), branches.end(),
            [&](int a, int b) { return cost[a] != cost[b] ? cost[a] > cost[b] : a < b; });
  std::vector<int> group(ns, -1);
  double load[2] = {0, 0};
  for (int b : branches) {
    const int g = load[1] < load[0] ? 1 : 0;
    group[b] = g;
    load[g] += cost[b];
  }
  for (int sn = ns - 1; sn >= 0; --sn)
    if (group[sn] < 0 && parent[sn] >= 0) group[sn] = group[parent[sn]];
  // The top's rows are told apart by column (>= top_column_): that needs the top to be the
  // last supernodes, as CHOLMOD's postordered analysis makes it. Otherwise: all serial.
  const int top_size = static_cast<int>(top.size());
  bool top_is_last = true;
  for (int sn : top) top_is_last = top_is_last && sn >= ns - top_size;
  groups_[0].clear();
  groups_[1].clear();
  top_ = 0;
  if (top_is_last && load[1] > 0) {
    top_ = ns - top_size;
    for (int sn = 0; sn < top_; ++sn) groups_[group[sn]].push_back(sn);
  }
  top_column_ = super_[top_];
  below_top_.assign(ns, 0);
  for (int sn = 0; sn < ns; ++sn) {
    const int nc = super_[sn + 1] - super_[sn];
    const int* first = rows_.data() + pi_[sn] + nc;
    const int* last = rows_.data() + pi_[sn + 1];
    below_top_[sn] = static_cast<int>(std::lower_bound(first, last, top_column_) - first);
  }
  double all = 0;
  for (int r : roots) all += cost[r];
  parallel_share_ = top_ > 0 && all > 0 ? (load[0] + load[1]) / all : 0;
  larger_group_share_ = top_ > 0 ? std::max(load[0], load[1]) / (load[0] + load[1]) : 0;
}

void SupernodalSolve::forward(int s, float* __restrict t, float* top_updates) const {
  float* __restrict y = y_.data();
  const Supernode sn = supernode(s);
  const int nc = sn.columns, nr = sn.rows;
  const int* rows = sn.row_index;
  const float* X = sn.values;  // column-major, leading dimension nr
  float* ys = y + sn.first_column;
  // Dense lower-triangular block, then the rows below it into t.
  for (int j = 0; j < nc; ++j) {
    const float* col = X + j * nr;
    const float yj = ys[j] / col[j];
    ys[j] = yj;
#pragma omp simd
    for (int i = j + 1; i < nc; ++i) ys[i] -= col[i] * yj;
  }
  const int below = nr - nc;
  if (below == 0) return;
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
  const int own = top_updates != nullptr ? below_top_[s] : below;
  for (int i = 0; i < own; ++i) y[rows[nc + i]] -= t[i];
  for (int i = own; i < below; ++i) top_updates[rows[nc + i] - top_column_] += t[i];
}

void SupernodalSolve::backward(int s, float* __restrict t) const {
  float* __restrict y = y_.data();
  const Supernode sn = supernode(s);
  const int nc = sn.columns, nr = sn.rows;
  const int* rows = sn.row_index;
  const float* X = sn.values;
  float* ys = y + sn.first_column;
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
  for (int j2 = nc - 1; j2 >= 0; --j2) {
    const float* __restrict col = X + j2 * nr;
    float dot = 0.0f;
#pragma omp simd reduction(+ : dot)
    for (int i = j2 + 1; i < nc; ++i) dot += col[i] * ys[i];
    ys[j2] = (ys[j2] - dot) / col[j2];
  }
}

void SupernodalSolve::solve(const double* b, double* x, ParallelTasks& tasks) const {
  float* __restrict y = y_.data();
  for (int k = 0; k < n_; ++k) y[k] = static_cast<float>(b[perm_[k]]);
  const int ns = static_cast<int>(super_.size()) - 1;

  // Forward: L y = P b, one supernode (a dense column block) at a time; the groups' subtrees
  // first, their updates of the top applied in group order, then the top.
  if (top_ > 0)
    tasks.run(2, [&](int g) {
      float* updates = top_updates_[g].data();
      std::fill(updates, updates + (n_ - top_column_), 0.0f);
      for (int s : groups_[g]) forward(s, work_[g].data(), updates);
    });
  for (int g = 0; g < 2 && top_ > 0; ++g)
    for (int k = top_column_; k < n_; ++k) y[k] -= top_updates_[g][k - top_column_];
  for (int s = top_; s < ns; ++s) forward(s, work_[0].data(), nullptr);

  // Backward: L^T z = y, supernodes in reverse: the top, then both groups (each reads the top
  // and its own subtrees only).
  for (int s = ns - 1; s >= top_; --s) backward(s, work_[0].data());
  if (top_ > 0)
    tasks.run(2, [&](int g) {
      const std::vector<int>& group = groups_[g];
      for (auto it = group.rbegin(); it != group.rend(); ++it) backward(*it, work_[g].data());
    });
  for (int k = 0; k < n_; ++k) x[perm_[k]] = y[k];
}

}  // namespace myofem
