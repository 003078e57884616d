#include "fiber/fiber_field.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCore>

#include <cmath>
#include <stdexcept>
#include <string>

namespace myofem {
namespace {

// Gradients (1/m) of the four barycentric shape functions of tet t, as columns.
Eigen::Matrix<double, 3, 4> shape_gradients(const Eigen::Matrix3Xd& x, const Tet& t) {
  Eigen::Matrix3d D;
  for (int k = 0; k < 3; ++k) D.col(k) = x.col(t[k + 1]) - x.col(t[0]);
  const Eigen::Matrix3d Dinv_t = D.inverse().transpose();
  Eigen::Matrix<double, 3, 4> g;
  g.rightCols<3>() = Dinv_t;
  g.col(0) = -Dinv_t.rowwise().sum();
  return g;
}

// Each surface triangle wholly inside `member` adds area / 3 of `flux_per_area` to its nodes.
double add_flux(const TetMesh& mesh, const Surface& surface, const std::vector<char>& member,
                double flux_per_area, Eigen::VectorXd* rhs) {
  double area = 0;
  for (const auto& tri : surface.triangles) {
    const int a = surface.node_of_vertex[tri[0]], b = surface.node_of_vertex[tri[1]],
              c = surface.node_of_vertex[tri[2]];
    if (!(member[a] && member[b] && member[c])) continue;
    const double A =
        0.5 *
        (mesh.rest.col(b) - mesh.rest.col(a)).cross(mesh.rest.col(c) - mesh.rest.col(a)).norm();
    area += A;
    if (rhs) {
      for (int n : {a, b, c}) (*rhs)[n] += flux_per_area * A / 3.0;
    }
  }
  return area;
}

std::vector<char> membership(int nodes, const std::vector<int>& set) {
  std::vector<char> m(nodes, 0);
  for (int n : set) m[n] = 1;
  return m;
}

// Tet and node directions from a nodal potential.
void set_directions(const TetMesh& mesh, FiberField* f) {
  const int n = mesh.node_count();
  f->tet_direction.resize(3, mesh.tet_count());
  f->node_direction = Eigen::Matrix3Xd::Zero(3, n);
  for (int e = 0; e < mesh.tet_count(); ++e) {
    const Tet& t = mesh.tets[e];
    const Eigen::Matrix<double, 3, 4> g = shape_gradients(mesh.rest, t);
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) grad += f->potential[t[k]] * g.col(k);
    const double norm = grad.norm();
    const Eigen::Vector3d dir = norm > 0 ? Eigen::Vector3d(grad / norm) : Eigen::Vector3d::Zero();
    f->tet_direction.col(e) = dir;
    const double volume = signed_volume(mesh.rest, t);
    for (int k = 0; k < 4; ++k) f->node_direction.col(t[k]) += volume * dir;
  }
  for (int i = 0; i < n; ++i) {
    const double norm = f->node_direction.col(i).norm();
    if (norm > 0) f->node_direction.col(i) /= norm;
  }
}

// The flux condition holds grad u . n = 0 on the surface between the attachments; the
// discrete gradients near it, averaged to the nodes, keep an error across it that would steer
// fibers into the wall. Remove the normal part at those nodes (area-weighted vertex normals).
void tangent_on_the_side(const TetMesh& mesh, const Surface& surface,
                         const std::vector<char>& in_origin, const std::vector<char>& in_insertion,
                         FiberField* f) {
  Eigen::Matrix3Xd normal = Eigen::Matrix3Xd::Zero(3, mesh.node_count());
  for (const auto& tri : surface.triangles) {
    const int a = surface.node_of_vertex[tri[0]], b = surface.node_of_vertex[tri[1]],
              c = surface.node_of_vertex[tri[2]];
    const Eigen::Vector3d n =
        (mesh.rest.col(b) - mesh.rest.col(a)).cross(mesh.rest.col(c) - mesh.rest.col(a));
    for (int v : {a, b, c}) normal.col(v) += n;
  }
  for (int node : surface.node_of_vertex) {
    if (in_origin[node] || in_insertion[node] || !(normal.col(node).norm() > 0)) continue;
    const Eigen::Vector3d n = normal.col(node).normalized();
    Eigen::Vector3d d = f->node_direction.col(node);
    d -= d.dot(n) * n;
    if (d.norm() > 0) f->node_direction.col(node) = d.normalized();
  }
}

void rescale_to_unit(Eigen::VectorXd* u) {
  const double lo = u->minCoeff(), hi = u->maxCoeff();
  if (!(hi > lo)) throw std::invalid_argument("the fiber potential has no spread");
  *u = (u->array() - lo) / (hi - lo);
}

}  // namespace

double attachment_area(const TetMesh& mesh, const Surface& surface, const std::vector<int>& nodes) {
  return add_flux(mesh, surface, membership(mesh.node_count(), nodes), 0.0, nullptr);
}

FiberField solve_laplace_fiber_field(const TetMesh& mesh, const Surface& surface,
                                     const std::vector<int>& origin,
                                     const std::vector<int>& insertion,
                                     const std::string& origin_name,
                                     const std::string& insertion_name) {
  const int n = mesh.node_count();
  const std::vector<char> in_origin = membership(n, origin),
                          in_insertion = membership(n, insertion);
  const double area_o = add_flux(mesh, surface, in_origin, 0, nullptr);
  const double area_i = add_flux(mesh, surface, in_insertion, 0, nullptr);
  for (const auto& [area, name] : {std::pair{area_o, &origin_name}, {area_i, &insertion_name}})
    if (!(area > 0))
      throw std::invalid_argument("attachments." + *name +
                                  ": holds no whole surface triangle, so no area for the fiber "
                                  "field's flux (select a patch of the surface, not single nodes)");
  // Flux in at the origin, out at the insertion: totals -1 and +1 balance (compatible Neumann
  // data), so u is defined up to a constant, removed by pinning node `pinned` at 0.
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  add_flux(mesh, surface, in_origin, -1.0 / area_o, &rhs);
  add_flux(mesh, surface, in_insertion, 1.0 / area_i, &rhs);
  const int pinned = origin.front();
  auto reduced = [pinned](int i) { return i < pinned ? i : i - 1; };

  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(16 * mesh.tets.size());
  for (const Tet& t : mesh.tets) {
    const Eigen::Matrix<double, 3, 4> g = shape_gradients(mesh.rest, t);
    const double volume = signed_volume(mesh.rest, t);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        if (t[a] == pinned || t[b] == pinned || t[a] < t[b]) continue;  // lower triangle
        entries.emplace_back(reduced(t[a]), reduced(t[b]), volume * g.col(a).dot(g.col(b)));
      }
  }
  Eigen::SparseMatrix<double> K(n - 1, n - 1);
  K.setFromTriplets(entries.begin(), entries.end());
  Eigen::VectorXd b(n - 1);
  for (int i = 0; i < n; ++i)
    if (i != pinned) b[reduced(i)] = rhs[i];
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver(K);
  if (solver.info() != Eigen::Success)
    throw std::invalid_argument(
        "the fiber field's Laplace system is singular: is the mesh one "
        "piece?");
  const Eigen::VectorXd x = solver.solve(b);
  FiberField f;
  f.potential.resize(n);
  for (int i = 0; i < n; ++i) f.potential[i] = i == pinned ? 0.0 : x[reduced(i)];
  rescale_to_unit(&f.potential);
  set_directions(mesh, &f);
  tangent_on_the_side(mesh, surface, in_origin, in_insertion, &f);
  return f;
}

FiberField constant_fiber_field(const TetMesh& mesh, const Eigen::Vector3d& direction) {
  if (!(direction.allFinite() && direction.norm() > 0))
    throw std::invalid_argument("fiber.direction must be a finite, non-zero vector");
  const Eigen::Vector3d d = direction.normalized();
  FiberField f;
  f.potential = mesh.rest.transpose() * d;
  rescale_to_unit(&f.potential);
  f.tet_direction = d.replicate(1, mesh.tet_count());
  f.node_direction = d.replicate(1, mesh.node_count());
  return f;
}

}  // namespace myofem
