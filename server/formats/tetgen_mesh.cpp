#include "formats/tetgen_mesh.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "formats/file_limits.hpp"

namespace myofem::io {
namespace {

// Shortest data lines, with the newline: "0 0 0 0\n" (index, x, y, z), "0 0 1 2 3\n".
constexpr int kMinNodeLineBytes = 8;
constexpr int kMinTetLineBytes = 10;

// Data lines of a TetGen file: '#' starts a comment, blank lines are skipped.
class TetgenFile {
 public:
  explicit TetgenFile(std::string path)
      : path_(std::move(path)),
        file_bytes_(checked_file_size(path_, kMaxMeshFileBytes, "mesh")),
        in_(path_) {
    if (!in_) throw std::runtime_error(path_ + ": cannot open for reading");
  }
  std::istringstream next() {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      const auto hash = text.find('#');
      if (hash != std::string::npos) text.resize(hash);
      if (text.find_first_not_of(" \t\r") != std::string::npos) return std::istringstream(text);
    }
    fail("unexpected end of file");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": " + what);
  }
  template <typename T>
  T field(std::istringstream& s, const char* what) {
    T v{};
    if (!(s >> v)) fail(std::string("expected ") + what);
    return v;
  }
  int line() const { return line_; }
  // A count from the header, refused unless the file's bytes could hold that many lines.
  void check_count(long count, const char* what, int min_line_bytes) const {
    check_count_fits(count, what, file_bytes_, min_line_bytes, path_ + ":" + std::to_string(line_));
  }

 private:
  std::string path_;
  std::uintmax_t file_bytes_;
  std::ifstream in_;
  int line_ = 0;
};

}  // namespace

TetMesh read_tetgen(const std::string& base) {
  TetMesh mesh;
  TetgenFile nodes(base + ".node");
  auto h = nodes.next();
  const int n = nodes.field<int>(h, "the node count");
  const int dim = nodes.field<int>(h, "the dimension");
  if (dim != 3) nodes.fail("dimension " + std::to_string(dim) + ": only 3 is supported");
  if (n < 1) nodes.fail("no nodes");
  nodes.check_count(n, "the node count", kMinNodeLineBytes);
  mesh.rest.resize(3, n);
  int first = 0;
  for (int i = 0; i < n; ++i) {
    auto s = nodes.next();
    const int id = nodes.field<int>(s, "a node index");
    if (i == 0) {
      if (id != 0 && id != 1) nodes.fail("the first node must be numbered 0 or 1");
      first = id;
    }
    if (id != first + i) nodes.fail("node " + std::to_string(id) + " out of order");
    for (int k = 0; k < 3; ++k) mesh.rest(k, i) = nodes.field<double>(s, "a coordinate");
    if (!mesh.rest.col(i).allFinite()) nodes.fail("node " + std::to_string(id) + " is not finite");
  }

  TetgenFile ele(base + ".ele");
  auto eh = ele.next();
  const int m = ele.field<int>(eh, "the tetrahedron count");
  const int per = ele.field<int>(eh, "the nodes per tetrahedron");
  const int attrs = ele.field<int>(eh, "the attribute count");
  if (per != 4 && per != 10) ele.fail("nodes per tetrahedron must be 4 or 10");
  ele.check_count(m, "the tetrahedron count", kMinTetLineBytes);
  std::vector<int> line_of(m);
  for (int e = 0; e < m; ++e) {
    auto s = ele.next();
    ele.field<int>(s, "a tetrahedron index");
    Tet t;
    for (int k = 0; k < per; ++k) {
      const int id = ele.field<int>(s, "a node index") - first;
      if (k >= 4) continue;
      if (id < 0 || id >= n)
        ele.fail("node " + std::to_string(id + first) + " is not defined in " + base + ".node");
      t[k] = id;
    }
    Region region = Region::kMuscle;
    if (attrs > 0) {
      const double a = ele.field<double>(s, "a region attribute");
      if (a == 2) {
        region = Region::kTendon;
      } else if (a != 0 && a != 1) {
        ele.fail("region attribute " + std::to_string(a) + ": accepted are 1 (muscle), 2 (tendon)");
      }
    }
    mesh.tets.push_back(t);
    mesh.region.push_back(region);
    line_of[e] = ele.line();
  }
  try {
    validate_mesh(mesh, base + ".ele");
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    const auto pos = msg.find("tetrahedron ");
    if (pos != std::string::npos) {
      const int idx = std::atoi(msg.c_str() + pos + 12);
      const std::string ctx = base + ".ele";
      if (idx >= 0 && idx < m)
        msg = ctx + ":" + std::to_string(line_of[idx]) + ": " + msg.substr(ctx.size() + 2);
    }
    throw std::runtime_error(msg);
  }
  return mesh;
}

}  // namespace myofem::io
