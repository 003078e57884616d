#include "formats/vtu_mesh.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "formats/file_limits.hpp"

namespace myofem::io {
namespace {

// Shortest text each counted entry takes: a point's three numbers "0 0 0 ", a cell's offset,
// type and four node indices.
constexpr int kMinPointBytes = 6;
constexpr int kMinCellBytes = 12;

constexpr int kVtkTetra = 10;
// Cells that bound volumes or mark points: skipped (vertex, poly-vertex, line, poly-line,
// triangle, triangle strip, polygon, pixel, quad).
bool is_lower_dimensional(long type) { return type >= 1 && type <= 9; }

class VtuText {
 public:
  explicit VtuText(const std::string& path) : path_(path) {
    checked_file_size(path, kMaxMeshFileBytes, "mesh");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open for reading");
    std::stringstream s;
    s << in.rdbuf();
    text_ = s.str();
  }
  [[noreturn]] void fail(size_t at, const std::string& what) const {
    throw std::runtime_error(where(at) + ": " + what);
  }
  // "FILE:LINE" of the byte at `at`.
  std::string where(size_t at) const {
    const long line =
        1 + std::count(text_.begin(), text_.begin() + std::min(at, text_.size()), '\n');
    return path_ + ":" + std::to_string(line);
  }
  // The value of attribute `name` in the tag starting at `tag`, or "".
  std::string attribute(size_t tag, const std::string& name) const {
    const size_t end = text_.find('>', tag);
    const std::string key = " " + name + "=\"";
    const size_t a = text_.find(key, tag);
    if (a == std::string::npos || a > end) return "";
    const size_t b = text_.find('"', a + key.size());
    return text_.substr(a + key.size(), b - a - key.size());
  }
  // Position of the next `<tag` at or after `from` (before `limit`), or npos.
  size_t find_tag(const std::string& tag, size_t from, size_t limit = std::string::npos) const {
    const size_t p = text_.find("<" + tag, from);
    return p < limit ? p : std::string::npos;
  }
  // The numbers of the DataArray starting at `tag` (ASCII only).
  std::vector<double> numbers(size_t tag) const {
    if (attribute(tag, "format") != "ascii")
      fail(tag, "DataArray '" + attribute(tag, "Name") + "' has format '" +
                    attribute(tag, "format") +
                    "': only ASCII .vtu is read (save with ascii data in ParaView)");
    const size_t begin = text_.find('>', tag) + 1, close = text_.find("</DataArray>", begin);
    if (close == std::string::npos) fail(tag, "DataArray without </DataArray>");
    // The values are the text before any child element: VTK's own writer puts an
    // <InformationKey> (the array's range) after them, inside the DataArray.
    const size_t end = std::min(close, text_.find('<', begin));
    std::vector<double> v;
    const char* p = text_.c_str() + begin;
    const char* const stop = text_.c_str() + end;
    while (p < stop) {
      while (p < stop && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p >= stop) break;
      char* after = nullptr;
      const double x = std::strtod(p, &after);
      if (after == p || after > stop)
        fail(static_cast<size_t>(p - text_.c_str()),
             "a value of DataArray '" + attribute(tag, "Name") + "' is not a number");
      if (!std::isfinite(x))
        fail(static_cast<size_t>(p - text_.c_str()),
             "a value of DataArray '" + attribute(tag, "Name") + "' is not finite");
      v.push_back(x);
      p = after;
    }
    return v;
  }
  // The DataArray named `name` inside [from, limit), or npos.
  size_t named_array(const std::string& name, size_t from, size_t limit) const {
    for (size_t p = find_tag("DataArray", from, limit); p != std::string::npos;
         p = find_tag("DataArray", p + 1, limit))
      if (attribute(p, "Name") == name) return p;
    return std::string::npos;
  }
  const std::string& text() const { return text_; }

 private:
  std::string path_;
  std::string text_;
};

// A count attribute of <Piece>, refused unless the file could hold that many entries of at
// least `min_entry_bytes` each.
long count_attribute(const VtuText& f, size_t piece, const char* name, int min_entry_bytes) {
  const std::string v = f.attribute(piece, name);
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < 0)
    f.fail(piece, std::string("<Piece> ") + name + " = '" + v + "': a count is required");
  check_count_fits(n, ("<Piece> " + std::string(name) + " =").c_str(), f.text().size(),
                   min_entry_bytes, f.where(piece));
  return n;
}

}  // namespace

LabelledMesh read_vtu(const std::string& path) {
  const VtuText f(path);
  const size_t grid = f.find_tag("VTKFile", 0);
  if (grid == std::string::npos || f.attribute(grid, "type") != "UnstructuredGrid")
    f.fail(0, "not a VTK unstructured grid (<VTKFile type=\"UnstructuredGrid\">)");
  const size_t piece = f.find_tag("Piece", grid);
  if (piece == std::string::npos) f.fail(grid, "no <Piece>");
  if (f.find_tag("Piece", piece + 1) != std::string::npos)
    f.fail(f.find_tag("Piece", piece + 1), "more than one <Piece>: save one block");
  const long points = count_attribute(f, piece, "NumberOfPoints", kMinPointBytes);
  const long cells = count_attribute(f, piece, "NumberOfCells", kMinCellBytes);

  const size_t pts = f.find_tag("Points", piece);
  if (pts == std::string::npos) f.fail(piece, "no <Points>");
  const size_t pts_array = f.find_tag("DataArray", pts);
  const std::vector<double> xyz = f.numbers(pts_array);
  if (static_cast<long>(xyz.size()) != 3 * points)
    f.fail(pts_array, std::to_string(xyz.size()) + " point coordinates for NumberOfPoints = " +
                          std::to_string(points) + " (3 each)");

  const size_t cells_tag = f.find_tag("Cells", piece);
  if (cells_tag == std::string::npos) f.fail(piece, "no <Cells>");
  const size_t cells_end = f.text().find("</Cells>", cells_tag);
  const size_t conn_at = f.named_array("connectivity", cells_tag, cells_end);
  const size_t off_at = f.named_array("offsets", cells_tag, cells_end);
  const size_t type_at = f.named_array("types", cells_tag, cells_end);
  if (conn_at == std::string::npos || off_at == std::string::npos || type_at == std::string::npos)
    f.fail(cells_tag, "<Cells> needs DataArrays connectivity, offsets and types");
  const std::vector<double> conn = f.numbers(conn_at), off = f.numbers(off_at),
                            types = f.numbers(type_at);
  if (static_cast<long>(off.size()) != cells || static_cast<long>(types.size()) != cells)
    f.fail(off_at, std::to_string(off.size()) + " offsets and " + std::to_string(types.size()) +
                       " types for NumberOfCells = " + std::to_string(cells));

  // Cell data: the region array, if any.
  std::vector<double> region;
  const size_t cell_data = f.find_tag("CellData", piece);
  if (cell_data != std::string::npos) {
    const size_t end = f.text().find("</CellData>", cell_data);
    size_t at = f.named_array("region", cell_data, end);
    if (at == std::string::npos) at = f.named_array("gmsh:physical", cell_data, end);
    if (at != std::string::npos) {
      region = f.numbers(at);
      if (static_cast<long>(region.size()) != cells)
        f.fail(at, std::to_string(region.size()) +
                       " region values for NumberOfCells = " + std::to_string(cells));
    }
  }

  LabelledMesh l;
  std::vector<int> used(points, -1);
  std::vector<std::array<long, 4>> raw;
  std::vector<long> raw_region;
  long previous = 0;
  for (long c = 0; c < cells; ++c) {
    const long type = std::lround(types[c]);
    const long end = std::lround(off[c]);
    if (end < previous || end > static_cast<long>(conn.size()))
      f.fail(off_at, "offset " + std::to_string(end) + " of cell " + std::to_string(c) +
                         " is outside the connectivity's " + std::to_string(conn.size()) +
                         " entries or decreasing");
    if (type == kVtkTetra) {
      if (end - previous != 4)
        f.fail(off_at, "tetrahedron " + std::to_string(c) + " has " +
                           std::to_string(end - previous) + " nodes (4)");
      std::array<long, 4> t{};
      for (int k = 0; k < 4; ++k) {
        t[k] = std::lround(conn[previous + k]);
        if (t[k] < 0 || t[k] >= points)
          f.fail(conn_at, "cell " + std::to_string(c) + " refers to point " + std::to_string(t[k]) +
                              ", outside [0, " + std::to_string(points - 1) + "]");
        used[t[k]] = 0;
      }
      raw.push_back(t);
      raw_region.push_back(region.empty() ? 0 : std::lround(region[c]));
    } else if (!is_lower_dimensional(type)) {
      f.fail(type_at, "cell " + std::to_string(c) + " has VTK type " + std::to_string(type) +
                          ": only tetrahedra (10) are read, with vertices, lines, triangles "
                          "and quads skipped");
    }
    previous = end;
  }
  int count = 0;
  for (int& u : used) u = u == 0 ? count++ : -1;
  l.mesh.rest.resize(3, count);
  for (long i = 0; i < points; ++i)
    if (used[i] >= 0)
      l.mesh.rest.col(used[i]) = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  std::map<long, int> group_of_value;
  for (long v : raw_region)
    if (v != 0) group_of_value.emplace(v, 0);
  for (auto& [value, group] : group_of_value) {
    group = static_cast<int>(l.volume_groups.size());
    l.volume_groups.push_back(value == 1   ? "muscle"
                              : value == 2 ? "tendon"
                                           : std::to_string(value));
  }
  for (size_t e = 0; e < raw.size(); ++e) {
    l.mesh.tets.push_back({used[raw[e][0]], used[raw[e][1]], used[raw[e][2]], used[raw[e][3]]});
    const int g = raw_region[e] == 0 ? -1 : group_of_value.at(raw_region[e]);
    l.group_of_tet.push_back(g);
    l.mesh.region.push_back(g >= 0 && l.volume_groups[g] == "tendon" ? Region::kTendon
                                                                     : Region::kMuscle);
  }
  try {
    validate_mesh(l.mesh, path);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return l;
}

}  // namespace myofem::io
