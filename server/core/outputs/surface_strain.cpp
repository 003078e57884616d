#include "outputs/surface_strain.hpp"

#include <limits>
#include <stdexcept>

namespace myofem {

SurfaceStrainMap::SurfaceStrainMap(const TetMesh& mesh, const Surface& surface,
                                   const EmbeddedFibers& fibers) {
  const int ne = fibers.element_count();
  if (ne == 0) throw std::invalid_argument("SurfaceStrainMap: the fibers have no element");
  Eigen::Matrix3Xd mid(3, ne);
  for (int k = 0; k < ne; ++k) mid.col(k) = fibers.element_rest_midpoint(mesh, k);
  element_of_vertex_.resize(surface.node_of_vertex.size());
  for (size_t v = 0; v < surface.node_of_vertex.size(); ++v) {
    const Eigen::Vector3d p = mesh.rest.col(surface.node_of_vertex[v]);
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < ne; ++k) {
      const double d = (mid.col(k) - p).squaredNorm();
      if (d < best) {
        best = d;
        element_of_vertex_[v] = k;
      }
    }
  }
}

void SurfaceStrainMap::fill(const EmbeddedFibers& fibers, float* out) const {
  const std::vector<double>& eps = fibers.element_strains();
  for (size_t v = 0; v < element_of_vertex_.size(); ++v)
    out[v] = static_cast<float>(eps[element_of_vertex_[v]]);
}

}  // namespace myofem
