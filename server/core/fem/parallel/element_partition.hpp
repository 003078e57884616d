#pragma once
// A fixed split of a mesh's elements for a two-thread element pass: two halves that share no
// node (so their force and matrix scatters never touch the same memory) and the separator
// layer of elements with nodes on both sides, done after both. It depends on the mesh alone,
// so the pass sums every node's and block's contributions in one order whatever the threads.

#include <array>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem {

struct ElementPartition {
  /// Elements of the two halves and of the separator, each in increasing index order.
  std::array<std::vector<int>, 2> halves;
  std::vector<int> separator;
};

/// Splits at the median of the element centroids along the axis of the nodes' largest extent
/// (a muscle's length): a node lies on the low side if its coordinate is below the median;
/// an element whose four nodes lie on one side belongs to that half, any other to the separator.
/// For a spindle or a biceps the separator is one cross-section's layer of elements.
ElementPartition partition_elements(const TetMesh& mesh);

}  // namespace myofem
