#include "formats/fiber_vtk_writer.hpp"

#include <fstream>
#include <stdexcept>

namespace myofem::io {
namespace {

constexpr int kVtkPolyLine = 4;
constexpr int kVtkTetra = 10;

std::ofstream open_vtu(const std::string& path, size_t points, size_t cells) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.precision(9);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << points << "\" NumberOfCells=\"" << cells << "\">\n";
  return out;
}

void close_vtu(std::ofstream& out, const std::string& path) {
  out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

void write_vtu_fibers(const std::string& path, const FiberLayout& fibers) {
  size_t points = 0;
  for (const auto& l : fibers.lines) points += l.size();
  auto out = open_vtu(path, points, fibers.lines.size());
  out << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& l : fibers.lines)
    for (const Eigen::Vector3d& x : l) out << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
  out << "</DataArray></Points>\n<Cells>\n"
         "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  size_t next = 0;
  for (const auto& l : fibers.lines) {
    for (size_t i = 0; i < l.size(); ++i) out << next++ << (i + 1 < l.size() ? ' ' : '\n');
  }
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  next = 0;
  for (const auto& l : fibers.lines) out << (next += l.size()) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t f = 0; f < fibers.lines.size(); ++f) out << kVtkPolyLine << '\n';
  out << "</DataArray>\n</Cells>\n<CellData Scalars=\"fiber\">\n"
         "<DataArray type=\"Int32\" Name=\"fiber\" format=\"ascii\">\n";
  for (size_t f = 0; f < fibers.lines.size(); ++f) out << f << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"force_share\" format=\"ascii\">\n";
  const double equal = 1.0 / static_cast<double>(fibers.lines.size());
  for (size_t f = 0; f < fibers.lines.size(); ++f)
    out << (fibers.force_share.empty() ? equal : fibers.force_share[f]) << '\n';
  out << "</DataArray>\n</CellData>\n";
  close_vtu(out, path);
}

void write_vtu_fiber_field(const std::string& path, const TetMesh& mesh,
                           const std::vector<int>& material_region,
                           const Eigen::VectorXd& potential,
                           const Eigen::Matrix3Xd& tet_direction) {
  auto out = open_vtu(path, mesh.node_count(), mesh.tet_count());
  out << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int i = 0; i < mesh.node_count(); ++i)
    out << mesh.rest(0, i) << ' ' << mesh.rest(1, i) << ' ' << mesh.rest(2, i) << '\n';
  out << "</DataArray></Points>\n<Cells>\n"
         "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Tet& t : mesh.tets) out << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int e = 0; e < mesh.tet_count(); ++e) out << 4 * (e + 1) << '\n';
  out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int e = 0; e < mesh.tet_count(); ++e) out << kVtkTetra << '\n';
  out << "</DataArray>\n</Cells>\n<CellData Scalars=\"region\" Vectors=\"fiber_direction\">\n"
         "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (Region r : mesh.region) out << static_cast<int>(r) << '\n';
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"material_region\" format=\"ascii\">\n";
  for (int r : material_region) out << r << '\n';
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"fiber_direction\" "
         "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int e = 0; e < mesh.tet_count(); ++e)
    out << tet_direction(0, e) << ' ' << tet_direction(1, e) << ' ' << tet_direction(2, e) << '\n';
  out << "</DataArray>\n</CellData>\n<PointData Scalars=\"potential\">\n"
         "<DataArray type=\"Float64\" Name=\"potential\" format=\"ascii\">\n";
  for (int i = 0; i < mesh.node_count(); ++i) out << potential[i] << '\n';
  out << "</DataArray>\n</PointData>\n";
  close_vtu(out, path);
}

}  // namespace myofem::io
