#pragma once
// A fill-reducing ordering that lets a factor's triangular solves run on two threads: the
// system's nodes split into two halves joined only through a separator, and the separator
// ordered last. The elimination tree then has the separator at its top and the halves as
// independent subtrees below it (SupernodalSolve's two groups).

#include <vector>

#include "fem/sparse/block_sparse_matrix.hpp"

namespace myofem {

/// Part of each block row (node) of `A`'s graph: 0 or 1 for the halves, 2 for the separator.
/// The separator is the middle level of a breadth-first level structure from a far node (a
/// pseudo-peripheral one): level sets are separators, and for an elongated body such as a
/// muscle they are its cross-sections. Deterministic for a pattern.
std::vector<int> level_set_parts(const BlockSparseMatrix& A);

/// Reorders `perm` (a permutation of the scalar unknowns, 3 per block row) stably so that the
/// unknowns of part 0 come first, then part 1, then the separator (2).
std::vector<int> order_by_parts(const std::vector<int>& perm, const std::vector<int>& block_parts);

}  // namespace myofem
