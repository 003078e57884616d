// alpha_wrap: a watertight, 2-manifold, orientable surface around a defective triangle soup
// (CGAL's 3D Alpha Wrapping, Portaneri et al. 2022), for a segmented muscle surface whose raw
// STL has edges shared by three and more triangles and so bounds no volume gmsh can mesh.
//
//   alpha_wrap IN.stl OUT.stl ALPHA OFFSET
//
// ALPHA (file units): the largest gap the wrap does not enter (smaller: closer to the input,
// more triangles); OFFSET (file units): how far outside the input the wrap lies. The output is
// deterministic for one CGAL version and input.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: alpha_wrap IN.stl OUT.stl ALPHA OFFSET\n");
    return 2;
  }
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> faces;
  if (!CGAL::IO::read_polygon_soup(argv[1], points, faces) || faces.empty()) {
    std::fprintf(stderr, "alpha_wrap: %s: not a triangle soup CGAL reads\n", argv[1]);
    return 1;
  }
  const double alpha = std::atof(argv[3]), offset = std::atof(argv[4]);
  if (!(alpha > 0) || !(offset > 0)) {
    std::fprintf(stderr, "alpha_wrap: ALPHA and OFFSET must be > 0\n");
    return 2;
  }
  Mesh wrap;
  CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  const bool closed = CGAL::is_closed(wrap);
  const double volume = CGAL::Polygon_mesh_processing::volume(wrap);
  if (!CGAL::IO::write_polygon_mesh(argv[2], wrap, CGAL::parameters::stream_precision(10))) {
    std::fprintf(stderr, "alpha_wrap: %s: cannot write\n", argv[2]);
    return 1;
  }
  std::printf("%s: %zu input triangles -> %zu triangles, %zu vertices, %s, volume %.6g\n", argv[2],
              faces.size(), static_cast<std::size_t>(num_faces(wrap)),
              static_cast<std::size_t>(num_vertices(wrap)), closed ? "closed" : "NOT closed",
              volume);
  return closed ? 0 : 1;
}
