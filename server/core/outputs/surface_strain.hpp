#pragma once
// Contractile strain on the surface, for viewers that colour the muscle by it: each surface
// vertex shows the strain of the contractile element nearest to it at rest (the belly's
// elements lie on the section points, so a vertex of the belly shows its own fiber; tendon
// vertices show the fiber end nearest to them).

#include <vector>

#include "fiber/embedded_fibers.hpp"
#include "mesh/tet_mesh.hpp"

namespace myofem {

class SurfaceStrainMap {
 public:
  /// Nearest element (rest midpoints) of every surface vertex. O(vertices x elements), once.
  /// @pre fibers has at least one element.
  SurfaceStrainMap(const TetMesh& mesh, const Surface& surface, const EmbeddedFibers& fibers);

  /// out[v] = strain of vertex v's element at the fibers' last contribute() (unitless).
  /// @pre out holds vertex_count() floats. Does not allocate.
  void fill(const EmbeddedFibers& fibers, float* out) const;

  int vertex_count() const { return static_cast<int>(element_of_vertex_.size()); }

 private:
  std::vector<int> element_of_vertex_;
};

}  // namespace myofem
