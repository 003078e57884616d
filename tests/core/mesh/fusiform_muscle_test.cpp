#include "mesh/fusiform_muscle.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include <Eigen/Geometry>

#include "mesh/surface_extraction.hpp"

namespace myofem {
namespace {

int count_region(const TetMesh& m, Region r) {
  int n = 0;
  for (Region x : m.region) n += x == r;
  return n;
}

std::set<int> nodes_of_region(const TetMesh& m, Region r) {
  std::set<int> s;
  for (int e = 0; e < m.tet_count(); ++e)
    if (m.region[e] == r) s.insert(m.tets[e].begin(), m.tets[e].end());
  return s;
}

TEST(FusiformMuscle, PaperMeshHasThePapersCounts) {
  const FusiformMuscle m = make_fusiform_muscle();
  EXPECT_EQ(m.points_per_section, 61);
  EXPECT_EQ(m.mesh.node_count(), 1403);
  EXPECT_EQ(m.mesh.tet_count(), 7128);
  EXPECT_EQ(count_region(m.mesh, Region::kMuscle), 3240);
  EXPECT_EQ(count_region(m.mesh, Region::kTendon), 2 * 1944);
  EXPECT_EQ(nodes_of_region(m.mesh, Region::kMuscle).size(), 671u);
  // Each tendon: 7 sections of 61 points; the two tendons share no node.
  const std::set<int> tendon = nodes_of_region(m.mesh, Region::kTendon);
  EXPECT_EQ(tendon.size(), 2u * 427u);
  // One section triangulates into 108 triangles: 108 prisms x 3 tets per layer.
  EXPECT_EQ(m.mesh.tet_count(), 22 * 108 * 3);
}

TEST(FusiformMuscle, EveryTetIsPositivelyOriented) {
  const FusiformMuscle m = make_fusiform_muscle();
  for (int e = 0; e < m.mesh.tet_count(); ++e)
    ASSERT_GT(signed_volume(m.mesh.rest, m.mesh.tets[e]), 0.0) << "tet " << e;
}

TEST(FusiformMuscle, MeshIsConformingAndItsSurfaceClosed) {
  for (int k : {1, 2}) {
    const FusiformMuscle m = make_fusiform_muscle(FusiformParams{}.refined(k));
    const auto [interior, non_manifold] = count_shared_faces(m.mesh);
    EXPECT_EQ(non_manifold, 0);
    const Surface s = extract_surface(m.mesh);
    // 4 faces per tet = 2 per interior face + 1 per boundary face.
    EXPECT_EQ(4 * m.mesh.tet_count(), 2 * interior + static_cast<int>(s.triangles.size()));
    // Closed, consistently wound: every directed edge appears once, its reverse once.
    std::map<std::pair<int, int>, int> edges;
    for (const auto& t : s.triangles)
      for (int i = 0; i < 3; ++i) ++edges[{t[i], t[(i + 1) % 3]}];
    for (const auto& [e, count] : edges) {
      ASSERT_EQ(count, 1);
      ASSERT_EQ(edges.count({e.second, e.first}), 1u);
    }
    // Euler characteristic of a sphere-like surface: V - E + F = 2.
    const int V = static_cast<int>(s.node_of_vertex.size());
    const int E = static_cast<int>(edges.size()) / 2, F = static_cast<int>(s.triangles.size());
    EXPECT_EQ(V - E + F, 2);
  }
}

TEST(FusiformMuscle, SurfaceNormalsPointOutward) {
  // Divergence theorem: (1/3) sum over outward triangles of x . n dA equals the volume.
  const FusiformMuscle m = make_fusiform_muscle();
  const Surface s = extract_surface(m.mesh);
  double flux = 0;
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d a = m.mesh.rest.col(s.node_of_vertex[t[0]]);
    const Eigen::Vector3d b = m.mesh.rest.col(s.node_of_vertex[t[1]]);
    const Eigen::Vector3d c = m.mesh.rest.col(s.node_of_vertex[t[2]]);
    flux += a.dot((b - a).cross(c - a)) / 6.0;
  }
  const double volume = mesh_volume(m.mesh, m.mesh.rest);
  EXPECT_GT(volume, 0);
  EXPECT_NEAR(flux, volume, 1e-12 * volume);
}

TEST(FusiformMuscle, GeometryFollowsTheSpindleProfile) {
  const FusiformMuscle m = make_fusiform_muscle();
  const int mid = (m.first_belly_section + m.last_belly_section) / 2;
  auto radius = [&](int s) { return m.mesh.rest.col(m.node(s, 1 + 4 * 12)).head<2>().norm(); };
  EXPECT_NEAR(radius(mid), 0.02, 1e-12);
  EXPECT_NEAR(radius(m.first_belly_section), 0.005, 1e-12);
  EXPECT_NEAR(radius(m.last_belly_section), 0.005, 1e-12);
  EXPECT_NEAR(radius(0), 0.005, 1e-12);
  EXPECT_NEAR(m.mesh.rest(2, m.node(m.section_count - 1, 0)), 0.22, 1e-12);
  EXPECT_NEAR(m.mesh.rest(2, m.node(m.first_belly_section, 0)), 0.06, 1e-12);
}

TEST(FusiformMuscle, RefinementMultipliesTetsByAboutKCubed) {
  const int base = make_fusiform_muscle().mesh.tet_count();
  const int r2 = make_fusiform_muscle(FusiformParams{}.refined(2)).mesh.tet_count();
  const int r4 = make_fusiform_muscle(FusiformParams{}.refined(4)).mesh.tet_count();
  EXPECT_NEAR(double(r2) / base, 8.0, 0.8);
  EXPECT_NEAR(double(r4) / base, 64.0, 6.4);
}

TEST(FusiformMuscle, RejectsInvalidParameters) {
  FusiformParams p;
  p.belly_radius = -1;
  EXPECT_THROW(
      {
        try {
          make_fusiform_muscle(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("fusiform.belly_radius"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  FusiformParams q;
  q.sectors = 2;
  EXPECT_THROW(make_fusiform_muscle(q), std::invalid_argument);
  EXPECT_THROW(FusiformParams{}.refined(0), std::invalid_argument);
}

}  // namespace
}  // namespace myofem
