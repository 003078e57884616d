#include "fiber/fiber_tracer.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mesh/surface_extraction.hpp"

namespace myofem {
namespace {

// Bisections locating a line's exit from the contractile tets: 2^-30 of a step.
constexpr int kExitBisections = 30;
// A line longer than this many bounding-box diagonals circles: it never reaches the end.
constexpr double kMaxLengthOverDiagonal = 4.0;
// A line whose potential moves by less than kStallPotential over kStallSteps steps has stalled
// (the field turns it into the surface and back).
constexpr int kStallSteps = 40;
constexpr double kStallPotential = 1e-6;
// Sliding along the outer surface: the least tangential part of the field's direction that
// still counts as running along it (unitless), how far toward the tet's centre the line is
// pulled back in (a fraction of the way), and the shortest step tried (a fraction of one).
constexpr double kSlideMinTangent = 0.05;
constexpr double kSlideInset = 1e-3;
constexpr double kSlideMinStep = 1.0 / 16;
// A line has reached its attachment once it is this close to the attachment's surface (a
// fraction of the RK4 step: well inside the element the step would cross next).
constexpr double kArrivalOverStep = 0.5;
// Steps at most from there to the surface (a line at 10 degrees to it needs 3).
constexpr int kFinalSteps = 8;

// Distance (m) from x to the triangle (a, b, c): to its closest point (Ericson, Real-Time
// Collision Detection, 5.1.5).
double distance_to_triangle(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = x - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = x - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (x - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = x - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (x - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (x - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (x - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// An attachment's part of the mesh surface: the surface triangles all of whose nodes are its.
using Triangles = std::vector<std::array<Eigen::Vector3d, 3>>;
Triangles attachment_surface(const TetMesh& mesh, const Surface& surface,
                             const std::vector<int>& nodes) {
  std::vector<char> in(mesh.node_count(), 0);
  for (int n : nodes) in[n] = 1;
  Triangles out;
  for (const auto& t : surface.triangles) {
    const int a = surface.node_of_vertex[t[0]], b = surface.node_of_vertex[t[1]],
              c = surface.node_of_vertex[t[2]];
    if (in[a] && in[b] && in[c])
      out.push_back({mesh.rest.col(a), mesh.rest.col(b), mesh.rest.col(c)});
  }
  return out;
}

double distance_to(const Triangles& triangles, const Eigen::Vector3d& x) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& t : triangles) d = std::min(d, distance_to_triangle(x, t[0], t[1], t[2]));
  return d;
}

class Streamline {
 public:
  Streamline(const FiberTraceDomain& d, double sign) : d_(d), sign_(sign) {}

  // The field's direction at x (times sign), or false outside the contractile tets.
  bool direction(const Eigen::Vector3d& x, Eigen::Vector3d* dir) const {
    const TetLocator::Hit hit = d_.locator->locate(x);
    if (hit.tet < 0 || !(*d_.contractile_tet)[hit.tet]) return false;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    const Tet& t = d_.mesh->tets[hit.tet];
    for (int k = 0; k < 4; ++k) v += hit.weights[k] * d_.field->node_direction.col(t[k]);
    if (!(v.norm() > 0)) v = d_.field->tet_direction.col(hit.tet);
    *dir = sign_ * v.normalized();
    return true;
  }
  bool inside(const Eigen::Vector3d& x) const {
    Eigen::Vector3d unused;
    return direction(x, &unused);
  }
  // Where a line that left through the outer surface at `exit` (heading for `beyond`) goes on:
  // along the surface, its direction with the outward part removed, from just inside. False
  // when that leads out as well (a corner, or the field points straight out).
  bool slide(const Eigen::Vector3d& exit, const Eigen::Vector3d& beyond, double h,
             Eigen::Vector3d* next) const {
    const TetLocator::Hit hit = d_.locator->locate(exit, 1e-9);
    if (hit.tet < 0) return false;
    const Tet& t = d_.mesh->tets[hit.tet];
    const Eigen::Vector4d w = barycentric_coordinates(d_.mesh->rest, t, beyond);
    int face = 0;  // the face crossed: opposite the node whose coordinate went negative
    for (int k = 1; k < 4; ++k)
      if (w[k] < w[face]) face = k;
    // Inward normal of that face: the gradient of its opposite node's coordinate.
    Eigen::Matrix3d D;
    for (int k = 0; k < 3; ++k) D.col(k) = d_.mesh->rest.col(t[k + 1]) - d_.mesh->rest.col(t[0]);
    const Eigen::Matrix3d Dinv = D.inverse();
    const Eigen::Vector3d g = face == 0 ? Eigen::Vector3d(-Dinv.colwise().sum().transpose())
                                        : Eigen::Vector3d(Dinv.row(face - 1).transpose());
    const Eigen::Vector3d n = g.normalized();
    Eigen::Vector3d dir;
    if (!direction(exit - 1e-6 * h * beyond_direction(exit, beyond), &dir)) return false;
    const Eigen::Vector3d tangent = dir - std::min(0.0, dir.dot(n)) * n;
    if (!(tangent.norm() > kSlideMinTangent)) return false;
    // Shorter steps, pulled further toward the tet's centre, until one lands inside (an edge
    // or corner of the surface turns the line back in).
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) centre += 0.25 * d_.mesh->rest.col(t[k]);
    for (double s = h; s > kSlideMinStep * h; s *= 0.5)
      for (double inset : {kSlideInset, 10 * kSlideInset, 100 * kSlideInset}) {
        *next = exit + s * tangent.normalized() + inset * (centre - exit);
        if (inside(*next)) return true;
      }
    return false;
  }
  static Eigen::Vector3d beyond_direction(const Eigen::Vector3d& exit,
                                          const Eigen::Vector3d& beyond) {
    const Eigen::Vector3d d = beyond - exit;
    return d.norm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::Zero();
  }

  // Whether x (just outside the contractile tets) lies in another region of the mesh.
  bool in_other_region(const Eigen::Vector3d& x) const {
    const TetLocator::Hit hit = d_.locator->locate(x);
    return hit.tet >= 0 && !(*d_.contractile_tet)[hit.tet];
  }

  // One RK4 step of length h from x; false (with *exit on the boundary, *beyond just past it)
  // when the line leaves the contractile tets within the step.
  bool step(const Eigen::Vector3d& x, double h, Eigen::Vector3d* next, Eigen::Vector3d* exit,
            Eigen::Vector3d* beyond) const {
    Eigen::Vector3d k1, k2, k3, k4;
    if (!direction(x, &k1)) {  // on the boundary already (a seed or exit point's rounding)
      *exit = *beyond = x;
      return false;
    }
    if (direction(x + 0.5 * h * k1, &k2) && direction(x + 0.5 * h * k2, &k3) &&
        direction(x + h * k3, &k4)) {
      *next = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (inside(*next)) return true;
    }
    // Leaving: bisect along the first stage's direction for the boundary.
    double lo = 0, hi = h;
    for (int i = 0; i < kExitBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (inside(x + mid * k1) ? lo : hi) = mid;
    }
    *exit = x + lo * k1;
    *beyond = x + hi * k1 + 1e-3 * h * k1;
    return false;
  }

 private:
  const FiberTraceDomain& d_;
  double sign_;
};

double distance_to(const TetMesh& mesh, const std::vector<int>& nodes, const Eigen::Vector3d& x) {
  double d = std::numeric_limits<double>::infinity();
  for (int n : nodes) d = std::min(d, (mesh.rest.col(n) - x).norm());
  return d;
}

double potential_at(const FiberTraceDomain& d, const Eigen::Vector3d& x) {
  const TetLocator::Hit hit = d.locator->locate(x, 1e-6);
  if (hit.tet < 0) return std::numeric_limits<double>::quiet_NaN();
  double u = 0;
  for (int k = 0; k < 4; ++k) u += hit.weights[k] * d.field->potential[d.mesh->tets[hit.tet][k]];
  return u;
}

std::string where(const Eigen::Vector3d& x) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << x[0] << ", " << x[1] << ", " << x[2] << ") m";
  return s.str();
}

// The half-line from `seed` along sign * direction, seed first, ending on the boundary: where it
// reaches the surface of the attachment it heads for (`ends`), leaves the contractile tets
// into another region, or leaves them through the outer surface near that attachment.
std::vector<Eigen::Vector3d> trace_half(const FiberTraceDomain& d, const FiberTraceOptions& o,
                                        const std::vector<int>& interface, const Triangles& ends,
                                        int fiber, const Eigen::Vector3d& seed, double sign) {
  const Streamline line(d, sign);
  const TetMesh& mesh = *d.mesh;
  const double h = o.step_fraction * d.locator->typical_edge();
  const double diagonal = (mesh.rest.rowwise().maxCoeff() - mesh.rest.rowwise().minCoeff()).norm();
  // Where a line may end: its attachment, or where the contractile tets meet another region.
  std::vector<int> target = sign > 0 ? *d.insertion : *d.origin;
  target.insert(target.end(), interface.begin(), interface.end());
  const char* target_name = sign > 0 ? "insertion" : "origin";
  std::vector<Eigen::Vector3d> pts{seed};
  double length = 0;
  Eigen::Vector3d next, exit, beyond;
  const double reach_limit = o.attachment_reach * d.locator->typical_edge();
  bool into_other_region = false;
  double reach = 0;
  // Arrived: at the attachment's surface. Not at a potential: the flux condition does not hold
  // an attachment at one, and an aponeurosis spans a range of them along its length, within
  // which a fibre that has only begun already lies.
  const double arrival = kArrivalOverStep * h;
  const auto arrived = [&](const Eigen::Vector3d& x) {
    return !ends.empty() && distance_to(ends, x) <= arrival;
  };
  std::vector<double> potential{potential_at(d, seed)};
  for (;;) {
    if (arrived(pts.back())) {
      // Within half a step of the attachment: on to where the line crosses its surface, while
      // it nears it (a line that runs along the surface ends here).
      double gap = distance_to(ends, pts.back());
      for (int i = 0; i < kFinalSteps; ++i) {
        if (!line.step(pts.back(), h, &next, &exit, &beyond)) {
          if (arrived(exit) && (exit - pts.back()).norm() > 0) pts.push_back(exit);
          break;
        }
        const double g = distance_to(ends, next);
        if (!(g < gap)) break;
        pts.push_back(next);
        gap = g;
      }
      reach = 0;
      break;
    }
    if (potential.size() > kStallSteps &&
        std::abs(potential.back() - potential[potential.size() - 1 - kStallSteps]) <
            kStallPotential)
      throw std::invalid_argument("fiber " + std::to_string(fiber) + " (seed " + where(seed) +
                                  ") stalls at " + where(pts.back()) + " (potential " +
                                  std::to_string(potential.back()) + ") short of the " +
                                  target_name + ": the fiber field turns it into the surface");
    if (line.step(pts.back(), h, &next, &exit, &beyond)) {
      pts.push_back(next);
    } else {
      if ((exit - pts.back()).norm() > 0) pts.push_back(exit);
      into_other_region = line.in_other_region(beyond);
      reach = distance_to(mesh, target, exit);
      // Through the attachment's surface, or into a tendon: an end. The outer surface: slide
      // along it while it leads on; where it does not, the line ends well only near its
      // attachment.
      if (arrived(exit)) {
        reach = 0;
        break;
      }
      if (into_other_region || !line.slide(exit, beyond, h, &next)) break;
      pts.push_back(next);
    }
    length += h;
    potential.push_back(potential_at(d, pts.back()));
    if (length > kMaxLengthOverDiagonal * diagonal)
      throw std::invalid_argument("fiber " + std::to_string(fiber) + " (seed " + where(seed) +
                                  ") never reaches the " + target_name + ": it runs on for " +
                                  std::to_string(length) + " m");
  }
  if (!into_other_region && reach > reach_limit)
    throw std::invalid_argument(
        "fiber " + std::to_string(fiber) + " (seed " + where(seed) + ") leaves the mesh at " +
        where(exit) + ", " + std::to_string(reach * 1e3) + " mm from the " + target_name +
        ", before reaching it (potential " + std::to_string(potential_at(d, exit)) + ")");
  return pts;
}

}  // namespace

std::vector<Eigen::Vector3d> resample_polyline(const std::vector<Eigen::Vector3d>& line,
                                               int points) {
  std::vector<double> s(line.size(), 0.0);
  for (size_t i = 1; i < line.size(); ++i) s[i] = s[i - 1] + (line[i] - line[i - 1]).norm();
  std::vector<Eigen::Vector3d> out;
  out.reserve(points);
  size_t seg = 0;
  for (int k = 0; k < points; ++k) {
    if (k == points - 1) {
      out.push_back(line.back());
      break;
    }
    const double target = s.back() * k / (points - 1);
    while (seg + 2 < line.size() && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0 ? std::clamp((target - s[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back(line[seg] + t * (line[seg + 1] - line[seg]));
  }
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> trace_fibers(const FiberTraceDomain& d,
                                                       const std::vector<Eigen::Vector3d>& seeds,
                                                       const FiberTraceOptions& o) {
  if (o.elements < 1) throw std::invalid_argument("fiber.elements must be >= 1");
  // Nodes shared by contractile and other tets: the muscle's boundary with its tendons.
  std::vector<char> in_muscle(d.mesh->node_count(), 0), in_other(d.mesh->node_count(), 0);
  for (int e = 0; e < d.mesh->tet_count(); ++e)
    for (int n : d.mesh->tets[e]) ((*d.contractile_tet)[e] ? in_muscle : in_other)[n] = 1;
  std::vector<int> interface;
  for (int n = 0; n < d.mesh->node_count(); ++n)
    if (in_muscle[n] && in_other[n]) interface.push_back(n);
  const Surface surface = extract_surface(*d.mesh);
  const Triangles origin = attachment_surface(*d.mesh, surface, *d.origin),
                  insertion = attachment_surface(*d.mesh, surface, *d.insertion);
  std::vector<std::vector<Eigen::Vector3d>> out;
  out.reserve(seeds.size());
  for (size_t f = 0; f < seeds.size(); ++f) {
    const int id = static_cast<int>(f);
    std::vector<Eigen::Vector3d> back = trace_half(d, o, interface, origin, id, seeds[f], -1.0);
    const std::vector<Eigen::Vector3d> fwd =
        trace_half(d, o, interface, insertion, id, seeds[f], +1.0);
    std::reverse(back.begin(), back.end());
    back.insert(back.end(), fwd.begin() + 1, fwd.end());
    out.push_back(resample_polyline(back, o.elements + 1));
  }
  return out;
}

}  // namespace myofem
