#include "mesh/mesh_quality.hpp"

#include "mesh/surface_extraction.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace myofem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Union-find root with path halving.
int root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

double tet_aspect_ratio(const Eigen::Matrix3Xd& x, const Tet& t) {
  // Inradius r = 3 V / (sum of face areas).
  double longest = 0, area = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) longest = std::max(longest, (x.col(t[a]) - x.col(t[b])).norm());
  for (int f = 0; f < 4; ++f) {
    const int i = t[kTetFaces[f][0]], j = t[kTetFaces[f][1]], k = t[kTetFaces[f][2]];
    area += 0.5 * (x.col(j) - x.col(i)).cross(x.col(k) - x.col(i)).norm();
  }
  const double inradius = 3.0 * std::abs(signed_volume(x, t)) / area;
  return longest / (2.0 * std::sqrt(6.0) * inradius);
}

double tet_min_dihedral_deg(const Eigen::Matrix3Xd& x, const Tet& t) {
  // Outward face normals; the dihedral angle at the edge two faces share is pi minus the angle
  // between their normals.
  Eigen::Vector3d n[4];
  for (int f = 0; f < 4; ++f) {
    const int i = t[kTetFaces[f][0]], j = t[kTetFaces[f][1]], k = t[kTetFaces[f][2]];
    n[f] = (x.col(j) - x.col(i)).cross(x.col(k) - x.col(i)).normalized();
  }
  double smallest = kPi;
  for (int f = 0; f < 4; ++f)
    for (int g = f + 1; g < 4; ++g)
      smallest = std::min(smallest, kPi - std::acos(std::clamp(n[f].dot(n[g]), -1.0, 1.0)));
  return smallest * 180.0 / kPi;
}

MeshQuality mesh_quality(const TetMesh& mesh) {
  MeshQuality q;
  for (int e = 0; e < mesh.tet_count(); ++e) {
    const double ar = tet_aspect_ratio(mesh.rest, mesh.tets[e]);
    if (ar > q.worst_aspect_ratio || q.worst_aspect_tet < 0) {
      q.worst_aspect_ratio = ar;
      q.worst_aspect_tet = e;
    }
    const double dihedral = tet_min_dihedral_deg(mesh.rest, mesh.tets[e]);
    if (dihedral < q.min_dihedral_deg) {
      q.min_dihedral_deg = dihedral;
      q.min_dihedral_tet = e;
    }
  }
  return q;
}

int connected_pieces(const TetMesh& mesh, std::vector<int>* piece_of_tet) {
  std::vector<int> parent(mesh.node_count());
  std::iota(parent.begin(), parent.end(), 0);
  for (const Tet& t : mesh.tets)
    for (int k = 1; k < 4; ++k) {
      const int a = root(parent, t[0]), b = root(parent, t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> piece_of_root(mesh.node_count(), -1);
  int pieces = 0;
  if (piece_of_tet) piece_of_tet->resize(mesh.tets.size());
  for (int e = 0; e < mesh.tet_count(); ++e) {
    int& p = piece_of_root[root(parent, mesh.tets[e][0])];
    if (p < 0) p = pieces++;
    if (piece_of_tet) (*piece_of_tet)[e] = p;
  }
  return pieces;
}

void validate_one_piece(const TetMesh& mesh, const std::string& name) {
  std::vector<int> piece;
  const int pieces = connected_pieces(mesh, &piece);
  if (pieces == 1) return;
  int first_other = 0;
  while (piece[first_other] == 0) ++first_other;
  throw std::invalid_argument(name + ": the mesh is in " + std::to_string(pieces) +
                              " pieces (tetrahedron " + std::to_string(first_other) +
                              " is not connected to tetrahedron 0); a muscle must be one piece");
}

}  // namespace myofem
