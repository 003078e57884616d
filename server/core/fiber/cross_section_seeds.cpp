#include "fiber/cross_section_seeds.hpp"

#include <Eigen/Geometry>

#include <limits>
#include <stdexcept>
#include <string>

namespace myofem {
namespace {

constexpr int kLloydIterations = 50;
// The section's triangles are split until each seed's share holds about this many, so that a
// coarse mesh (a few facets per seed) still divides the section into near-equal parts.
constexpr int kFacetsPerSeed = 16;

struct Facet {
  Eigen::Vector3d centroid;
  double area;
};

struct Triangle {
  Eigen::Vector3d a, b, c;
  double area() const { return 0.5 * (b - a).cross(c - a).norm(); }
};

// The level set's facets in one tet (marching tetrahedra): one triangle when one node lies on
// the other side, a quad split in two when two do.
void cut_tet(const Eigen::Matrix3Xd& x, const Tet& t, const Eigen::Vector4d& u, double level,
             std::vector<Triangle>* out) {
  int above[4], below[4], na = 0, nb = 0;
  for (int k = 0; k < 4; ++k) (u[k] > level ? above[na++] : below[nb++]) = k;
  if (na == 0 || nb == 0) return;
  auto cut = [&](int i, int j) {
    const double s = (level - u[i]) / (u[j] - u[i]);
    return Eigen::Vector3d(x.col(t[i]) + s * (x.col(t[j]) - x.col(t[i])));
  };
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Triangle tri{a, b, c};
    if (tri.area() > 0) out->push_back(tri);
  };
  if (na == 1 || nb == 1) {
    const int lone = na == 1 ? above[0] : below[0];
    const int* others = na == 1 ? below : above;
    add(cut(lone, others[0]), cut(lone, others[1]), cut(lone, others[2]));
  } else {
    const int a = above[0], b = above[1], c = below[0], d = below[1];
    const Eigen::Vector3d p = cut(a, c), q = cut(a, d), r = cut(b, d), s = cut(b, c);
    add(p, q, r);
    add(p, r, s);
  }
}

int nearest(const std::vector<Eigen::Vector3d>& seeds, const Eigen::Vector3d& x) {
  int best = 0;
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < seeds.size(); ++i) {
    const double di = (seeds[i] - x).squaredNorm();
    if (di < d) {
      d = di;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<Triangle> cut(const TetMesh& mesh, const Eigen::VectorXd& potential,
                          const std::vector<char>& contractile_tet, double level) {
  std::vector<Triangle> tris;
  for (int e = 0; e < mesh.tet_count(); ++e) {
    if (!contractile_tet[e]) continue;
    const Tet& t = mesh.tets[e];
    cut_tet(mesh.rest, t,
            Eigen::Vector4d(potential[t[0]], potential[t[1]], potential[t[2]], potential[t[3]]),
            level, &tris);
  }
  return tris;
}

// Facets of at most `max_area` (m^2): each triangle split into four at its edges' midpoints
// until small enough (each piece stays inside the tet its triangle cuts).
void split_into(const Triangle& t, double max_area, std::vector<Facet>* out) {
  if (t.area() <= max_area) {
    out->push_back({(t.a + t.b + t.c) / 3.0, t.area()});
    return;
  }
  const Eigen::Vector3d ab = 0.5 * (t.a + t.b), bc = 0.5 * (t.b + t.c), ca = 0.5 * (t.c + t.a);
  for (const Triangle& s :
       {Triangle{t.a, ab, ca}, Triangle{ab, t.b, bc}, Triangle{ca, bc, t.c}, Triangle{ab, bc, ca}})
    split_into(s, max_area, out);
}

}  // namespace

double cross_section_area(const TetMesh& mesh, const Eigen::VectorXd& potential,
                          const std::vector<char>& contractile_tet, double level) {
  double area = 0;
  for (const Triangle& t : cut(mesh, potential, contractile_tet, level)) area += t.area();
  return area;
}

double widest_cross_section_level(const TetMesh& mesh, const Eigen::VectorXd& potential,
                                  const std::vector<char>& contractile_tet, int levels) {
  double best_level = 0.5, best_area = -1;
  for (int k = 1; k < levels; ++k) {
    const double level = static_cast<double>(k) / levels;
    const double area = cross_section_area(mesh, potential, contractile_tet, level);
    if (area > best_area) {
      best_area = area;
      best_level = level;
    }
  }
  return best_level;
}

CrossSectionSeeds seed_cross_section(const TetMesh& mesh, const Eigen::VectorXd& potential,
                                     const std::vector<char>& contractile_tet, double level,
                                     int count) {
  if (count < 1) throw std::invalid_argument("fiber.count must be >= 1");
  const std::vector<Triangle> tris = cut(mesh, potential, contractile_tet, level);
  double section = 0;
  for (const Triangle& t : tris) section += t.area();
  if (!(section > 0))
    throw std::invalid_argument("the fiber potential's level " + std::to_string(level) +
                                " does not cross the contractile regions");
  std::vector<Facet> facets;
  for (const Triangle& t : tris) split_into(t, section / (kFacetsPerSeed * count), &facets);
  CrossSectionSeeds out;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Facet& f : facets) {
    mean += f.area * f.centroid;
    out.total_area += f.area;
  }
  mean /= out.total_area;

  // Farthest-point sampling from the facet nearest the section's centroid.
  std::vector<Eigen::Vector3d> seeds;
  std::vector<double> gap(facets.size(), std::numeric_limits<double>::infinity());
  int next = 0;
  for (size_t i = 0; i < facets.size(); ++i)
    if ((facets[i].centroid - mean).squaredNorm() < (facets[next].centroid - mean).squaredNorm())
      next = static_cast<int>(i);
  while (static_cast<int>(seeds.size()) < count) {
    seeds.push_back(facets[next].centroid);
    int far = 0;
    for (size_t i = 0; i < facets.size(); ++i) {
      gap[i] = std::min(gap[i], (facets[i].centroid - seeds.back()).squaredNorm());
      if (gap[i] > gap[far]) far = static_cast<int>(i);
    }
    next = far;
  }
  // Lloyd: each seed to the area-weighted centroid of the facets nearest to it.
  std::vector<int> owner(facets.size());
  for (int it = 0; it < kLloydIterations; ++it) {
    std::vector<Eigen::Vector3d> sum(count, Eigen::Vector3d::Zero());
    std::vector<double> area(count, 0.0);
    for (size_t i = 0; i < facets.size(); ++i) {
      owner[i] = nearest(seeds, facets[i].centroid);
      sum[owner[i]] += facets[i].area * facets[i].centroid;
      area[owner[i]] += facets[i].area;
    }
    for (int s = 0; s < count; ++s)
      if (area[s] > 0) seeds[s] = sum[s] / area[s];
  }
  // Snap each seed onto its nearest own facet (a point inside the mesh, on the level set), then
  // give every facet to its nearest snapped seed.
  for (int s = 0; s < count; ++s) {
    double d = std::numeric_limits<double>::infinity();
    Eigen::Vector3d snapped = seeds[s];
    for (size_t i = 0; i < facets.size(); ++i) {
      const double di = (facets[i].centroid - seeds[s]).squaredNorm();
      if (owner[i] == s && di < d) {
        d = di;
        snapped = facets[i].centroid;
      }
    }
    seeds[s] = snapped;
  }
  out.area.assign(count, 0.0);
  for (const Facet& f : facets) out.area[nearest(seeds, f.centroid)] += f.area;
  out.points = std::move(seeds);
  return out;
}

}  // namespace myofem
