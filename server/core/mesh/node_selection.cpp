#include "mesh/node_selection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace myofem {
namespace {

bool holds(const PlaneSelection& s, const Eigen::Vector3d& x) {
  return std::abs(s.normal.normalized().dot(x - s.point)) <= s.distance;
}
bool holds(const BoxSelection& s, const Eigen::Vector3d& x) {
  return (x.array() >= s.min.array()).all() && (x.array() <= s.max.array()).all();
}
bool holds(const SphereSelection& s, const Eigen::Vector3d& x) {
  return (x - s.centre).norm() <= s.radius;
}

}  // namespace

void validate_selection(const NodeSelection& selection, const std::string& name) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(name + ": " + what); };
  if (const auto* p = std::get_if<PlaneSelection>(&selection)) {
    if (!p->point.allFinite() || !p->normal.allFinite()) fail("plane values must be finite");
    if (!(p->normal.norm() > 0)) fail("plane.normal must not be zero");
    if (!(p->distance >= 0 && std::isfinite(p->distance))) fail("plane.distance must be >= 0 (m)");
  } else if (const auto* b = std::get_if<BoxSelection>(&selection)) {
    if (!b->min.allFinite() || !b->max.allFinite()) fail("box corners must be finite");
    if (!(b->min.array() <= b->max.array()).all()) fail("box.min must be <= box.max on every axis");
  } else if (const auto* s = std::get_if<SphereSelection>(&selection)) {
    if (!s->centre.allFinite()) fail("sphere.centre must be finite");
    if (!(s->radius > 0 && std::isfinite(s->radius))) fail("sphere.radius must be > 0 (m)");
  }
}

std::vector<int> select_nodes(const TetMesh& mesh, const std::vector<int>& surface_nodes,
                              const NodeSelection& selection) {
  std::vector<int> out;
  for (int n : surface_nodes) {
    const Eigen::Vector3d x = mesh.rest.col(n);
    if (std::visit([&](const auto& s) { return holds(s, x); }, selection)) out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace myofem
