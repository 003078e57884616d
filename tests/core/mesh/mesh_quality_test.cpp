#include "mesh/mesh_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mesh/node_selection.hpp"

namespace myofem {
namespace {

TetMesh regular_tet() {
  TetMesh m;
  m.rest.resize(3, 4);
  m.rest << 1, -1, -1, 1, 1, -1, 1, -1, 1, 1, -1, -1;
  m.tets = {{0, 1, 2, 3}};
  if (signed_volume(m.rest, m.tets[0]) < 0) std::swap(m.tets[0][2], m.tets[0][3]);
  m.region = {Region::kMuscle};
  return m;
}

TEST(MeshQuality, TheRegularTetHasAspectOneAndDihedral70Point5) {
  const MeshQuality q = mesh_quality(regular_tet());
  EXPECT_NEAR(q.worst_aspect_ratio, 1.0, 1e-12);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / 3.0) * 180 / 3.14159265358979323846, 1e-9);
}

TEST(MeshQuality, AFlattenedTetIsTheWorst) {
  TetMesh m = regular_tet();
  m.rest.conservativeResize(3, 8);
  m.rest.rightCols<4>() = m.rest.leftCols<4>();
  m.rest.rightCols<4>().row(0) += Eigen::RowVector4d::Constant(10);
  m.rest.rightCols<4>().row(2) *= 0.01;  // flattened copy
  Tet t = {4, 5, 6, 7};
  if (signed_volume(m.rest, t) < 0) std::swap(t[2], t[3]);
  m.tets.push_back(t);
  m.region.push_back(Region::kMuscle);
  const MeshQuality q = mesh_quality(m);
  EXPECT_EQ(q.worst_aspect_tet, 1);
  EXPECT_EQ(q.min_dihedral_tet, 1);
  EXPECT_GT(q.worst_aspect_ratio, 20);
  EXPECT_LT(q.min_dihedral_deg, 5);
  EXPECT_EQ(connected_pieces(m), 2);
}

TEST(NodeSelection, PlaneBoxAndSphereSelectWhatTheyHold) {
  const TetMesh m = regular_tet();
  const std::vector<int> all = {0, 1, 2, 3};
  EXPECT_EQ(select_nodes(m, all,
                         PlaneSelection{.point = {0, 0, 1}, .normal = {0, 0, 2}, .distance = 1e-9}),
            (std::vector<int>{0, 1}));
  EXPECT_EQ(select_nodes(m, all, BoxSelection{.min = {0, 0, -2}, .max = {2, 2, 2}}),
            (std::vector<int>{0}));
  EXPECT_EQ(select_nodes(m, all, SphereSelection{.centre = {-1, -1, 1}, .radius = 0.1}),
            (std::vector<int>{1}));
  EXPECT_THROW(validate_selection(PlaneSelection{.normal = {0, 0, 0}}, "attachments.origin.plane"),
               std::invalid_argument);
}

}  // namespace
}  // namespace myofem
