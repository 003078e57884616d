#include "formats/vtk_writer.hpp"

#include <fstream>
#include <stdexcept>

namespace myofem::io {
namespace {

std::ofstream open(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.precision(9);
  return out;
}

void finish(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_points(std::ofstream& out, const Eigen::Matrix3Xd& x, const std::vector<int>* nodes) {
  out << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  const int n = nodes ? static_cast<int>(nodes->size()) : static_cast<int>(x.cols());
  for (int i = 0; i < n; ++i) {
    const int c = nodes ? (*nodes)[i] : i;
    out << x(0, c) << ' ' << x(1, c) << ' ' << x(2, c) << '\n';
  }
  out << "</DataArray></Points>\n";
}

}  // namespace

void write_vtu_volume(const std::string& path, const TetMesh& mesh, const Eigen::Matrix3Xd& x) {
  auto out = open(path);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << mesh.node_count() << "\" NumberOfCells=\"" << mesh.tet_count() << "\">\n";
  write_points(out, x, nullptr);
  out << "<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Tet& t : mesh.tets) out << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int e = 0; e < mesh.tet_count(); ++e) out << 4 * (e + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int e = 0; e < mesh.tet_count(); ++e) out << "10\n";  // VTK_TETRA
  out << "</DataArray>\n</Cells>\n<CellData Scalars=\"region\">\n"
         "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (Region r : mesh.region) out << static_cast<int>(r) << '\n';
  out << "</DataArray>\n</CellData>\n<PointData Vectors=\"displacement\">\n"
         "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (int i = 0; i < mesh.node_count(); ++i) {
    const Eigen::Vector3d d = x.col(i) - mesh.rest.col(i);
    out << d[0] << ' ' << d[1] << ' ' << d[2] << '\n';
  }
  out << "</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  finish(out, path);
}

void write_vtu_surface(const std::string& path, const Surface& surface, const Eigen::Matrix3Xd& x,
                       const std::string& scalar_name, const std::vector<double>& scalar) {
  auto out = open(path);
  const size_t nv = surface.node_of_vertex.size(), nt = surface.triangles.size();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << nv << "\" NumberOfCells=\"" << nt << "\">\n";
  write_points(out, x, &surface.node_of_vertex);
  out << "<Cells>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : surface.triangles) out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t e = 0; e < nt; ++e) out << 3 * (e + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t e = 0; e < nt; ++e) out << "5\n";  // VTK_TRIANGLE
  out << "</DataArray>\n</Cells>\n<CellData Scalars=\"region\">\n"
         "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (Region r : surface.region_of_triangle) out << static_cast<int>(r) << '\n';
  out << "</DataArray>\n</CellData>\n";
  if (!scalar_name.empty() && scalar.size() == nv) {
    out << "<PointData Scalars=\"" << scalar_name << "\">\n<DataArray type=\"Float64\" Name=\""
        << scalar_name << "\" format=\"ascii\">\n";
    for (double s : scalar) out << s << '\n';
    out << "</DataArray>\n</PointData>\n";
  }
  out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  finish(out, path);
}

void PvdSeries::add(double time, const std::string& file) {
  frames_.emplace_back(time, file);
  auto out = open(path_);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : frames_)
    out << "<DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
  out << "</Collection>\n</VTKFile>\n";
  finish(out, path_);
}

}  // namespace myofem::io
