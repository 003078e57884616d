#include "mesh/tet_mesh.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>
#include <stdexcept>

namespace myofem {

double signed_volume(const Eigen::Ref<const Eigen::Matrix3Xd>& x, const Tet& t) {
  const Eigen::Vector3d a = x.col(t[1]) - x.col(t[0]);
  const Eigen::Vector3d b = x.col(t[2]) - x.col(t[0]);
  const Eigen::Vector3d c = x.col(t[3]) - x.col(t[0]);
  return a.cross(b).dot(c) / 6.0;
}

double mesh_volume(const TetMesh& mesh, const Eigen::Ref<const Eigen::Matrix3Xd>& x) {
  double v = 0.0;
  for (const Tet& t : mesh.tets) v += signed_volume(x, t);
  return v;
}

void validate_mesh(const TetMesh& mesh, const std::string& ctx, double min_volume) {
  auto fail = [&](const std::string& msg) { throw std::invalid_argument(ctx + ": " + msg); };
  if (mesh.tets.empty()) fail("the mesh has no tetrahedra (at least one is required)");
  if (mesh.region.size() != mesh.tets.size()) {
    std::ostringstream s;
    s << mesh.region.size() << " regions for " << mesh.tets.size() << " tetrahedra";
    fail(s.str());
  }
  const int n = mesh.node_count();
  for (int i = 0; i < n; ++i) {
    if (!mesh.rest.col(i).allFinite()) {
      std::ostringstream s;
      s << "node " << i << " has a non-finite coordinate (" << mesh.rest(0, i) << ", "
        << mesh.rest(1, i) << ", " << mesh.rest(2, i) << ")";
      fail(s.str());
    }
  }
  for (int e = 0; e < mesh.tet_count(); ++e) {
    const Tet& t = mesh.tets[e];
    for (int k = 0; k < 4; ++k) {
      if (t[k] < 0 || t[k] >= n) {
        std::ostringstream s;
        s << "tetrahedron " << e << " refers to node " << t[k] << ", outside [0, " << n - 1 << "]";
        fail(s.str());
      }
      for (int j = 0; j < k; ++j) {
        if (t[j] == t[k]) {
          std::ostringstream s;
          s << "tetrahedron " << e << " repeats node " << t[k] << " (degenerate)";
          fail(s.str());
        }
      }
    }
    const double v = signed_volume(mesh.rest, t);
    if (!(v > min_volume)) {
      std::ostringstream s;
      s << "tetrahedron " << e << " (nodes " << t[0] << " " << t[1] << " " << t[2] << " " << t[3]
        << ") has volume " << v << " m^3: " << (v < 0 ? "inverted" : "degenerate")
        << " (a positive volume is required)";
      fail(s.str());
    }
  }
}

}  // namespace myofem
