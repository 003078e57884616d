#include "mesh/surface_extraction.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace myofem {
namespace {

struct FaceRecord {
  std::array<int, 3> key;  // sorted node indices
  int tet;
  int face;
};

std::vector<FaceRecord> sorted_faces(const TetMesh& mesh) {
  std::vector<FaceRecord> faces;
  faces.reserve(4 * mesh.tets.size());
  for (int e = 0; e < mesh.tet_count(); ++e) {
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> k = {mesh.tets[e][kTetFaces[f][0]], mesh.tets[e][kTetFaces[f][1]],
                              mesh.tets[e][kTetFaces[f][2]]};
      std::sort(k.begin(), k.end());
      faces.push_back({k, e, f});
    }
  }
  std::sort(faces.begin(), faces.end(), [](const FaceRecord& a, const FaceRecord& b) {
    return a.key != b.key ? a.key < b.key : a.tet < b.tet;
  });
  return faces;
}

}  // namespace

std::pair<int, int> count_shared_faces(const TetMesh& mesh) {
  const auto faces = sorted_faces(mesh);
  int interior = 0, non_manifold = 0;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i == 2) ++interior;
    if (j - i > 2) ++non_manifold;
    i = j;
  }
  return {interior, non_manifold};
}

Surface extract_surface(const TetMesh& mesh) {
  const auto faces = sorted_faces(mesh);
  std::vector<int> vertex_of_node(mesh.node_count(), -1);
  std::vector<std::array<int, 3>> node_tris;
  std::vector<Region> regions;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i > 2) {
      throw std::invalid_argument("mesh face (nodes " + std::to_string(faces[i].key[0]) + " " +
                                  std::to_string(faces[i].key[1]) + " " +
                                  std::to_string(faces[i].key[2]) + ") is shared by " +
                                  std::to_string(j - i) + " tetrahedra (at most 2 allowed)");
    }
    if (j - i == 1) {
      const Tet& t = mesh.tets[faces[i].tet];
      const int* f = kTetFaces[faces[i].face];
      node_tris.push_back({t[f[0]], t[f[1]], t[f[2]]});
      regions.push_back(mesh.region[faces[i].tet]);
      for (int k = 0; k < 3; ++k) vertex_of_node[t[f[k]]] = 0;
    }
    i = j;
  }
  Surface s;
  for (int n = 0; n < mesh.node_count(); ++n) {
    if (vertex_of_node[n] == 0) {
      vertex_of_node[n] = static_cast<int>(s.node_of_vertex.size());
      s.node_of_vertex.push_back(n);
    }
  }
  s.triangles.reserve(node_tris.size());
  for (const auto& t : node_tris) {
    s.triangles.push_back({vertex_of_node[t[0]], vertex_of_node[t[1]], vertex_of_node[t[2]]});
  }
  s.region_of_triangle = std::move(regions);
  return s;
}

}  // namespace myofem
