#include "mesh/fusiform_muscle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace myofem {
namespace {

void require_positive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(std::string("fusiform.") + name + " = " + std::to_string(v) +
                                ": must be a positive finite length (m)");
  }
}

void require_at_least(int v, int lo, const char* name) {
  if (v < lo) {
    throw std::invalid_argument(std::string("fusiform.") + name + " = " + std::to_string(v) +
                                ": must be at least " + std::to_string(lo));
  }
}

// Triangles of one cross-section, in section-local point indices: a fan around the centre,
// then each annulus of quads split in two.
std::vector<std::array<int, 3>> section_triangles(int rings, int sectors) {
  std::vector<std::array<int, 3>> tris;
  auto pt = [&](int ring, int j) { return 1 + (ring - 1) * sectors + (j % sectors); };
  for (int j = 0; j < sectors; ++j) tris.push_back({0, pt(1, j), pt(1, j + 1)});
  for (int r = 1; r < rings; ++r) {
    for (int j = 0; j < sectors; ++j) {
      tris.push_back({pt(r, j), pt(r + 1, j), pt(r + 1, j + 1)});
      tris.push_back({pt(r, j), pt(r + 1, j + 1), pt(r, j + 1)});
    }
  }
  return tris;
}

}  // namespace

FusiformParams FusiformParams::refined(int k) const {
  require_at_least(k, 1, "refine");
  FusiformParams p = *this;
  p.rings *= k;
  p.sectors *= k;
  p.belly_segments *= k;
  p.tendon_segments *= k;
  return p;
}

double belly_radius_at(const FusiformParams& p, double t) {
  return p.junction_radius + (p.belly_radius - p.junction_radius) * std::sin(std::numbers::pi * t);
}

std::vector<int> FusiformMuscle::section_nodes(int s) const {
  std::vector<int> nodes(points_per_section);
  for (int p = 0; p < points_per_section; ++p) nodes[p] = node(s, p);
  return nodes;
}

FusiformMuscle make_fusiform_muscle(const FusiformParams& prm) {
  require_positive(prm.belly_length, "belly_length");
  require_positive(prm.tendon_length, "tendon_length");
  require_positive(prm.belly_radius, "belly_radius");
  require_positive(prm.junction_radius, "junction_radius");
  require_positive(prm.tendon_radius, "tendon_radius");
  require_at_least(prm.rings, 1, "rings");
  require_at_least(prm.sectors, 3, "sectors");
  require_at_least(prm.belly_segments, 1, "belly_segments");
  require_at_least(prm.tendon_segments, 1, "tendon_segments");

  FusiformMuscle m;
  m.params = prm;
  m.points_per_section = 1 + prm.rings * prm.sectors;
  m.section_count = 2 * prm.tendon_segments + prm.belly_segments + 1;
  m.first_belly_section = prm.tendon_segments;
  m.last_belly_section = prm.tendon_segments + prm.belly_segments;
  const int P = m.points_per_section;

  // Section s: its axial position (m) and outer radius (m).
  auto section_z = [&](int s) {
    if (s <= m.first_belly_section) return prm.tendon_length * s / prm.tendon_segments;
    if (s <= m.last_belly_section) {
      return prm.tendon_length +
             prm.belly_length * (s - m.first_belly_section) / prm.belly_segments;
    }
    return prm.tendon_length + prm.belly_length +
           prm.tendon_length * (s - m.last_belly_section) / prm.tendon_segments;
  };
  auto section_radius = [&](int s) {
    if (s < m.first_belly_section || s > m.last_belly_section) return prm.tendon_radius;
    const double t = double(s - m.first_belly_section) / prm.belly_segments;
    return belly_radius_at(prm, t);
  };

  TetMesh& mesh = m.mesh;
  mesh.rest.resize(3, m.section_count * P);
  for (int s = 0; s < m.section_count; ++s) {
    const double z = section_z(s), R = section_radius(s);
    mesh.rest.col(m.node(s, 0)) << 0.0, 0.0, z;
    for (int r = 1; r <= prm.rings; ++r) {
      for (int j = 0; j < prm.sectors; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / prm.sectors;
        const double rad = R * r / prm.rings;
        mesh.rest.col(m.node(s, 1 + (r - 1) * prm.sectors + j)) << rad * std::cos(phi),
            rad * std::sin(phi), z;
      }
    }
  }

  // Each prism (triangle a<b<c of section s, primed in section s+1) splits into
  // (a b c a') (b c a' b') (c a' b' c'): every quad face gets the diagonal from its larger bottom
  // index to its smaller top index, which both prisms sharing the face agree on (conforming).
  const auto tris = section_triangles(prm.rings, prm.sectors);
  mesh.tets.reserve(3 * tris.size() * (m.section_count - 1));
  for (int s = 0; s + 1 < m.section_count; ++s) {
    const Region region = (s >= m.first_belly_section && s < m.last_belly_section)
                              ? Region::kMuscle
                              : Region::kTendon;
    for (auto tri : tris) {
      std::sort(tri.begin(), tri.end());
      const int a = m.node(s, tri[0]), b = m.node(s, tri[1]), c = m.node(s, tri[2]);
      const int a1 = m.node(s + 1, tri[0]), b1 = m.node(s + 1, tri[1]), c1 = m.node(s + 1, tri[2]);
      for (Tet t : {Tet{a, b, c, a1}, Tet{b, c, a1, b1}, Tet{c, a1, b1, c1}}) {
        if (signed_volume(mesh.rest, t) < 0) std::swap(t[2], t[3]);
        mesh.tets.push_back(t);
        mesh.region.push_back(region);
      }
    }
  }
  validate_mesh(mesh, "fusiform muscle");
  return m;
}

}  // namespace myofem
