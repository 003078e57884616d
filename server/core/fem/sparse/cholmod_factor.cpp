#include "fem/sparse/cholmod_factor.hpp"

#include "fem/sparse/recycling_allocator.hpp"

#include <cholmod.h>

#include <cstring>

#include <stdexcept>
#include "fem/sparse/two_way_ordering.hpp"

// OpenBLAS's own threads only contend with the step loop for this size of factor (measured:
// 34 ms wall for 21 ms of CPU per factorisation with them); use one when OpenBLAS is the BLAS.
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace myofem {

CholmodFactor::CholmodFactor() : common_((install_recycling_allocator(), new cholmod_common)) {
  cholmod_start(common_);
  common_->print = 0;
  common_->error_handler = nullptr;
  // Let CHOLMOD choose supernodal or simplicial by its flop heuristic. One ordering method at
  // a time: analyze() tries several itself (see there).
  common_->supernodal = CHOLMOD_AUTO;
  common_->nmethods = 1;
  if (openblas_set_num_threads != nullptr) openblas_set_num_threads(1);
}

CholmodFactor::~CholmodFactor() {
  cholmod_free_dense(&work_e_, common_);
  cholmod_free_dense(&work_y_, common_);
  cholmod_free_dense(&sol_, common_);
  cholmod_free_dense(&rhs_, common_);
  cholmod_free_factor(&factor_, common_);
  cholmod_free_sparse(&matrix_, common_);
  cholmod_finish(common_);
  delete common_;
}

void CholmodFactor::analyze(const BlockSparseMatrix& A) {
  // Lower triangle in CSC (stype -1): column 3I+i holds rows 3J+j >= 3I+i, which are the entries
  // (i, j) of the stored upper blocks (I, J) of row I. Rows come out sorted.
  const int n = A.rows();
  const auto& rs = A.row_start();
  const auto& cols = A.columns();
  std::vector<int> colptr(n + 1, 0), rowind;
  value_of_entry_.clear();
  for (int I = 0; I < A.block_rows(); ++I) {
    for (int i = 0; i < 3; ++i) {
      for (int k = rs[I]; k < rs[I + 1]; ++k) {
        const int J = cols[k];
        for (int j = (J == I ? i : 0); j < 3; ++j) {
          rowind.push_back(3 * J + j);
          value_of_entry_.push_back(9 * k + 3 * i + j);
        }
      }
      colptr[3 * I + i + 1] = static_cast<int>(rowind.size());
    }
  }
  cholmod_free_sparse(&matrix_, common_);
  matrix_ = cholmod_allocate_sparse(n, n, rowind.size(), /*sorted=*/1, /*packed=*/1,
                                    /*stype=*/-1, CHOLMOD_REAL, common_);
  if (!matrix_) throw std::runtime_error("cholmod_allocate_sparse failed");
  std::memcpy(matrix_->p, colptr.data(), colptr.size() * sizeof(int));
  std::memcpy(matrix_->i, rowind.data(), rowind.size() * sizeof(int));
  std::memset(matrix_->x, 0, rowind.size() * sizeof(double));
  cholmod_free_factor(&factor_, common_);
  single_analysed_ = false;
  factor_ = analyze_two_way(level_set_parts(A));
  if (!factor_) throw std::runtime_error("cholmod_analyze failed");
  for (auto* d : {&rhs_, &sol_, &work_y_, &work_e_}) cholmod_free_dense(d, common_);
  rhs_ = cholmod_zeros(n, 1, CHOLMOD_REAL, common_);
  sol_ = cholmod_zeros(n, 1, CHOLMOD_REAL, common_);
}

cholmod_factor* CholmodFactor::analyze_two_way(const std::vector<int>& block_parts) {
  // Each candidate ordering (natural: the mesh's own, often banded along a muscle; AMD;
  // METIS), made two-way by moving the separator last and each half's unknowns together, then
  // the one with the fewest factor entries. On the paper mesh: natural, 0.87M entries against
  // 0.85M for the best unconstrained ordering (also natural, a chain no thread can split).
  cholmod_factor* best = nullptr;
  double best_entries = 0;
  for (const int ordering : {CHOLMOD_NATURAL, CHOLMOD_AMD, CHOLMOD_METIS}) {
    common_->method[0].ordering = ordering;
    cholmod_factor* unconstrained = cholmod_analyze(matrix_, common_);
    if (!unconstrained) continue;  // METIS missing from this CHOLMOD build
    const int* p = static_cast<const int*>(unconstrained->Perm);
    std::vector<int> perm = order_by_parts(std::vector<int>(p, p + unconstrained->n), block_parts);
    cholmod_free_factor(&unconstrained, common_);
    common_->method[0].ordering = CHOLMOD_GIVEN;
    cholmod_factor* candidate = cholmod_analyze_p(matrix_, perm.data(), nullptr, 0, common_);
    if (!candidate) continue;
    if (!best || common_->lnz < best_entries) {
      cholmod_free_factor(&best, common_);
      best = candidate;
      best_entries = common_->lnz;
    } else {
      cholmod_free_factor(&candidate, common_);
    }
  }
  common_->method[0].ordering = CHOLMOD_NATURAL;
  return best;
}

bool CholmodFactor::factorize(const BlockSparseMatrix& A) {
  double* x = static_cast<double*>(matrix_->x);
  const double* v = A.values().data();
  const int nz = static_cast<int>(value_of_entry_.size());
  for (int k = 0; k < nz; ++k) x[k] = v[value_of_entry_[k]];
  cholmod_factorize(matrix_, factor_, common_);
  single_current_ = false;
  return common_->status == CHOLMOD_OK;
}

void CholmodFactor::solve(const double* b, double* x) {
  std::memcpy(rhs_->x, b, rhs_->nrow * sizeof(double));
  // solve2 reuses sol_, work_y_ and work_e_ once they have the right size: no allocation.
  cholmod_solve2(CHOLMOD_A, factor_, rhs_, nullptr, &sol_, nullptr, &work_y_, &work_e_, common_);
  std::memcpy(x, sol_->x, rhs_->nrow * sizeof(double));
}

void CholmodFactor::solve_single(const double* b, double* x, ParallelTasks& tasks) {
  if (!single_current_) {
    // Once per factorisation; the structure and its split once per analysis.
    if (single_analysed_) {
      single_.load_values(factor_);
    } else {
      single_.load(factor_);
      single_analysed_ = single_.loaded();
    }
    single_current_ = true;
  }
  if (!single_.loaded()) {
    solve(b, x);
    return;
  }
  single_.solve(b, x, tasks);
}

double CholmodFactor::factor_nonzeros() const {
  if (!factor_) return 0;
  if (factor_->is_super) return static_cast<double>(factor_->xsize);
  return static_cast<double>(factor_->nzmax);
}

}  // namespace myofem
