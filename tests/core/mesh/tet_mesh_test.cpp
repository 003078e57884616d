#include "mesh/tet_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace myofem {
namespace {

TetMesh unit_tet() {
  TetMesh m;
  m.rest.resize(3, 4);
  m.rest << 0, 1, 0, 0,  //
      0, 0, 1, 0,        //
      0, 0, 0, 1;
  m.tets = {{0, 1, 2, 3}};
  m.region = {Region::kMuscle};
  return m;
}

void expect_rejected(const TetMesh& m, const std::string& fragment) {
  try {
    validate_mesh(m, "test.msh");
    FAIL() << "accepted a mesh that should fail with '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.msh"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(TetMesh, UnitTetHasVolumeOneSixth) {
  const TetMesh m = unit_tet();
  EXPECT_NEAR(signed_volume(m.rest, m.tets[0]), 1.0 / 6.0, 1e-15);
  EXPECT_NO_THROW(validate_mesh(m));
}

TEST(TetMesh, RejectsAnEmptyMesh) {
  TetMesh m = unit_tet();
  m.tets.clear();
  m.region.clear();
  expect_rejected(m, "no tetrahedra");
}

TEST(TetMesh, RejectsAnInvertedTet) {
  TetMesh m = unit_tet();
  std::swap(m.tets[0][1], m.tets[0][2]);
  expect_rejected(m, "tetrahedron 0");
  expect_rejected(m, "inverted");
}

TEST(TetMesh, RejectsADegenerateTet) {
  TetMesh m = unit_tet();
  m.rest.col(3) << 0.5, 0.5, 0.0;  // coplanar with the other three
  expect_rejected(m, "degenerate");
  TetMesh r = unit_tet();
  r.tets[0][3] = 0;
  expect_rejected(r, "repeats node 0");
}

TEST(TetMesh, RejectsNonFiniteCoordinates) {
  TetMesh m = unit_tet();
  m.rest(1, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(m, "node 2 has a non-finite coordinate");
  m.rest(1, 2) = std::numeric_limits<double>::infinity();
  expect_rejected(m, "node 2");
}

TEST(TetMesh, RejectsIndicesOutOfRange) {
  TetMesh m = unit_tet();
  m.tets[0][2] = 7;
  expect_rejected(m, "refers to node 7, outside [0, 3]");
}

}  // namespace
}  // namespace myofem
