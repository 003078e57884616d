// The Laplace fiber field, its cross-section seeds and traced fibers on meshes whose answer is
// known.

#include "fiber/fiber_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fiber/cross_section_seeds.hpp"
#include "fiber/fiber_tracer.hpp"
#include "mesh/fusiform_muscle.hpp"
#include "mesh/surface_extraction.hpp"
#include "mesh/tet_locator.hpp"

namespace myofem {
namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

// The fusiform generator with every radius equal: a straight cylinder, belly between tendons.
FusiformMuscle cylinder() {
  FusiformParams p;
  p.belly_radius = p.junction_radius = p.tendon_radius = 0.01;
  return make_fusiform_muscle(p);
}

std::vector<std::vector<Eigen::Vector3d>> trace(const FusiformMuscle& m, const FiberField& f,
                                                int count, std::vector<double>* area = nullptr) {
  std::vector<char> contractile(m.mesh.tets.size());
  for (size_t e = 0; e < contractile.size(); ++e)
    contractile[e] = m.mesh.region[e] == Region::kMuscle;
  const CrossSectionSeeds seeds = seed_cross_section(m.mesh, f.potential, contractile, 0.5, count);
  if (area) *area = seeds.area;
  const TetLocator locator(m.mesh);
  const std::vector<int> origin = m.section_nodes(0),
                         insertion = m.section_nodes(m.section_count - 1);
  return trace_fibers({.mesh = &m.mesh,
                       .locator = &locator,
                       .field = &f,
                       .contractile_tet = &contractile,
                       .origin = &origin,
                       .insertion = &insertion},
                      seeds.points, {.elements = 10});
}

TEST(FiberField, OnAStraightCylinderThePotentialIsLinearAndTheFibersAxial) {
  const FusiformMuscle m = cylinder();
  const FiberField f = solve_laplace_fiber_field(
      m.mesh, extract_surface(m.mesh), m.section_nodes(0), m.section_nodes(m.section_count - 1));
  // Uniform flux through both ends of a prism: u = z / length exactly (linear tets reproduce it).
  const double length = m.mesh.rest.row(2).maxCoeff();
  for (int i = 0; i < m.mesh.node_count(); ++i)
    ASSERT_NEAR(f.potential[i], m.mesh.rest(2, i) / length, 1e-9) << "node " << i;
  const auto fibers = trace(m, f, 24);
  ASSERT_EQ(fibers.size(), 24u);
  for (size_t k = 0; k < fibers.size(); ++k) {
    ASSERT_EQ(fibers[k].size(), 11u);
    for (size_t i = 1; i < fibers[k].size(); ++i) {
      const Eigen::Vector3d d = (fibers[k][i] - fibers[k][i - 1]).normalized();
      EXPECT_LT(std::acos(std::min(1.0, d.z())) * kDegreesPerRadian, 0.1)
          << "fiber " << k << " segment " << i;
    }
    // From the belly's first junction to its last: the whole belly.
    EXPECT_NEAR(fibers[k].front().z(), m.params.tendon_length, 1e-9);
    EXPECT_NEAR(fibers[k].back().z(), m.params.tendon_length + m.params.belly_length, 1e-9);
  }
}

TEST(FiberField, SeedsShareTheCrossSectionByArea) {
  const FusiformMuscle m = cylinder();
  const FiberField f = solve_laplace_fiber_field(
      m.mesh, extract_surface(m.mesh), m.section_nodes(0), m.section_nodes(m.section_count - 1));
  std::vector<double> area;
  trace(m, f, 12, &area);
  double total = 0;
  for (double a : area) {
    EXPECT_GT(a, 0);
    total += a;
  }
  // The polygonal section of the generator: 12 sectors of a 10 mm circle (inscribed).
  const double polygon = 0.5 * 12 * 0.01 * 0.01 * std::sin(2 * 3.14159265358979323846 / 12);
  EXPECT_NEAR(total, polygon, 1e-9 * polygon + 1e-12);
}

TEST(FiberField, OnTheSpindleThePotentialRisesAlongTheAxisAndFibersFollowTheBelly) {
  const FusiformMuscle m = make_fusiform_muscle();
  const FiberField f = solve_laplace_fiber_field(
      m.mesh, extract_surface(m.mesh), m.section_nodes(0), m.section_nodes(m.section_count - 1));
  for (int s = 1; s < m.section_count; ++s)
    EXPECT_GT(f.potential[m.node(s, 0)], f.potential[m.node(s - 1, 0)]) << "section " << s;
  // The spindle is symmetric, its tetrahedra not quite (each prism is split the same way at
  // both ends): the belly's middle is at 0.5 to within 1e-3. A fiber seeded off the axis bulges
  // out with the spindle and comes back to the junctions.
  const int mid = (m.first_belly_section + m.last_belly_section) / 2;
  EXPECT_NEAR(f.potential[m.node(mid, 0)], 0.5, 1e-3);
  const auto fibers = trace(m, f, 30);
  for (const auto& line : fibers) {
    const double r_mid = line[5].head<2>().norm(), r_end = line.front().head<2>().norm();
    EXPECT_LE(r_end, m.params.junction_radius + 1e-9);
    EXPECT_GE(r_mid, r_end);
  }
}

TEST(FiberField, AnAttachmentWithoutAreaIsRefused) {
  const FusiformMuscle m = cylinder();
  try {
    solve_laplace_fiber_field(m.mesh, extract_surface(m.mesh), {m.node(0, 0)},
                              m.section_nodes(m.section_count - 1), "origin", "insertion");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("attachments.origin: holds no whole surface triangle"),
              std::string::npos)
        << e.what();
  }
}

TEST(FiberTracer, ResamplingKeepsTheEndsAndSpacesEqually) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {0, 0, 1}, {0, 0, 3}};
  const auto r = resample_polyline(line, 4);
  ASSERT_EQ(r.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r[k].z(), k * 1.0, 1e-12);
}

}  // namespace
}  // namespace myofem
