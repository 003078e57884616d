#include "fem/parallel/element_partition.hpp"

#include <algorithm>

namespace myofem {

ElementPartition partition_elements(const TetMesh& mesh) {
  ElementPartition p;
  if (mesh.tet_count() == 0) return p;
  const Eigen::Vector3d extent = mesh.rest.rowwise().maxCoeff() - mesh.rest.rowwise().minCoeff();
  int axis = 0;
  extent.maxCoeff(&axis);
  std::vector<double> centroid(mesh.tet_count());
  for (int e = 0; e < mesh.tet_count(); ++e) {
    double c = 0;
    for (int n : mesh.tets[e]) c += mesh.rest(axis, n);
    centroid[e] = c / 4.0;
  }
  std::vector<double> sorted = centroid;
  const auto middle = sorted.begin() + static_cast<long>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  const double cut = *middle;
  for (int e = 0; e < mesh.tet_count(); ++e) {
    int low = 0;
    for (int n : mesh.tets[e]) low += mesh.rest(axis, n) < cut ? 1 : 0;
    if (low == 4)
      p.halves[0].push_back(e);
    else if (low == 0)
      p.halves[1].push_back(e);
    else
      p.separator.push_back(e);
  }
  return p;
}

}  // namespace myofem
