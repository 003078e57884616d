#include "fem/sparse/two_way_ordering.hpp"

#include <algorithm>

namespace myofem {
namespace {

// Breadth-first levels from `start` (-1 for nodes it does not reach); returns the last node
// reached.
int bfs_levels(const std::vector<std::vector<int>>& adjacency, int start, std::vector<int>* level) {
  level->assign(adjacency.size(), -1);
  std::vector<int> queue{start};
  (*level)[start] = 0;
  for (size_t head = 0; head < queue.size(); ++head) {
    const int I = queue[head];
    for (int J : adjacency[I])
      if ((*level)[J] < 0) {
        (*level)[J] = (*level)[I] + 1;
        queue.push_back(J);
      }
  }
  return queue.back();
}

}  // namespace

std::vector<int> level_set_parts(const BlockSparseMatrix& A) {
  const int n = A.block_rows();
  std::vector<int> parts(n, 0);
  if (n < 3) return parts;
  std::vector<std::vector<int>> adjacency(n);
  const auto& rs = A.row_start();
  const auto& cols = A.columns();
  for (int I = 0; I < n; ++I)
    for (int k = rs[I]; k < rs[I + 1]; ++k)
      if (cols[k] != I) {
        adjacency[I].push_back(cols[k]);
        adjacency[cols[k]].push_back(I);
      }
  // Twice: the last node reached from node 0 is far from it, and the levels from that node
  // run along the body's length.
  std::vector<int> level;
  const int far = bfs_levels(adjacency, bfs_levels(adjacency, 0, &level), &level);
  const int depth = level[far];
  std::vector<int> count(depth + 1, 0);
  int reached = 0;
  for (int l : level)
    if (l >= 0) ++count[l], ++reached;
  // The middle level: the first at which half the reached nodes lie at or below it.
  int middle = 0;
  for (int sum = 0; middle < depth; ++middle)
    if ((sum += count[middle]) >= reached / 2) break;
  for (int I = 0; I < n; ++I)
    parts[I] = level[I] < 0 ? 1 : (level[I] < middle ? 0 : (level[I] == middle ? 2 : 1));
  return parts;
}

std::vector<int> order_by_parts(const std::vector<int>& perm, const std::vector<int>& block_parts) {
  std::vector<int> out = perm;
  std::stable_sort(out.begin(), out.end(),
                   [&](int a, int b) { return block_parts[a / 3] < block_parts[b / 3]; });
  return out;
}

}  // namespace myofem
