#include "formats/gmsh_mesh.hpp"

#include "formats/file_limits.hpp"
#include "mesh/surface_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace myofem::io {
namespace {

// Line-oriented reader that remembers where it is, for error messages.
class LineReader {
 public:
  explicit LineReader(const std::string& path)
      : path_(path), file_bytes_(checked_file_size(path, kMaxMeshFileBytes, "mesh")), in_(path) {
    if (!in_) throw std::runtime_error(path + ": cannot open for reading");
  }
  bool next() {
    while (std::getline(in_, text_)) {
      ++line_;
      if (!text_.empty() && text_.back() == '\r') text_.pop_back();
      if (text_.find_first_not_of(" \t") != std::string::npos) return true;
    }
    return false;
  }
  // The next non-blank line; end of file is an error naming what was expected.
  std::istringstream expect(const char* what) {
    if (!next()) fail(std::string("unexpected end of file, expected ") + what);
    return std::istringstream(text_);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": " + what);
  }
  const std::string& text() const { return text_; }
  int line() const { return line_; }
  std::uintmax_t file_bytes() const { return file_bytes_; }
  std::string where() const { return path_ + ":" + std::to_string(line_); }

 private:
  std::string path_;
  std::uintmax_t file_bytes_;
  std::ifstream in_;
  std::string text_;
  int line_ = 0;
};

template <typename T>
T read_field(std::istringstream& s, const LineReader& r, const char* what) {
  T v{};
  if constexpr (std::is_floating_point_v<T>) {
    // strtod, unlike operator>>, reads "nan" and "inf": they are reported as non-finite.
    std::string token;
    char* end = nullptr;
    if (s >> token) v = std::strtod(token.c_str(), &end);
    if (token.empty() || end != token.c_str() + token.size())
      r.fail(std::string("expected ") + what + " in '" + r.text() + "'");
  } else if (!(s >> v)) {
    r.fail(std::string("expected ") + what + " in '" + r.text() + "'");
  }
  return v;
}

// Shortest lines of each entry a count counts, in bytes with the newline: what bounds a count
// by the file's size before the count sizes a loop or an allocation.
constexpr int kMinNodeLineBytes = 8;          // "1 0 0 0\n" (v2); v4: "1\n" + "0 0 0\n"
constexpr int kMinElementLineBytes = 4;       // "1 1\n": a tag and one node tag at least
constexpr int kMinPhysicalNameLineBytes = 6;  // "2 1 a\n"
constexpr int kMinEntityLineBytes = 10;       // "1 0 0 0 0\n": a point entity
constexpr int kMinBlockLineBytes = 8;         // "0 1 0 0\n"

// The line `s` reads must hold nothing after its `count` numbers (a node line of 10 000 numbers
// is not a node).
void expect_line_end(std::istringstream& s, const LineReader& r, const char* what, int count) {
  std::string extra;
  if (s >> extra)
    r.fail(std::string(what) + " holds more than its " + std::to_string(count) +
           " numbers (from '" + extra.substr(0, 32) + "' on)");
}

// A count read from `s`, refused unless the file's bytes could hold that many entries.
long read_count(std::istringstream& s, const LineReader& r, const char* what, int min_entry_bytes) {
  const long n = read_field<long>(s, r, what);
  check_count_fits(n, what, r.file_bytes(), min_entry_bytes, r.where());
  return n;
}

void skip_section(LineReader& r, const std::string& name) {
  const std::string end = "$End" + name.substr(1);
  while (r.next()) {
    if (r.text().rfind(end, 0) == 0) return;
  }
  r.fail("section " + name + " has no " + end);
}

// Element types that bound volumes (ignored) and the tetrahedron (read).
bool is_lower_dimensional(int type) {
  switch (type) {
    case 1:
    case 2:
    case 3:
    case 8:
    case 9:
    case 10:
    case 15:
    case 16:
    case 20:
    case 21:
      return true;
    default:
      return false;
  }
}
constexpr int kTet4 = 4;

constexpr int kTriangle3 = 2;

struct RawTet {
  std::array<long, 4> node_tags;
  int physical;
  int line;
};

struct RawTriangle {
  std::array<long, 3> node_tags;
  std::vector<int> physicals;
  int line;
};

struct Parsed {
  std::unordered_map<long, int> node_index;  // tag -> index into coords
  std::vector<Eigen::Vector3d> coords;
  std::vector<RawTet> tets;
  std::vector<RawTriangle> triangles;         // those in a physical surface group
  std::map<int, std::string> physical_names;  // 3D groups: tag -> name
  std::map<int, std::string> surface_names;   // 2D groups: tag -> name
};

void add_node(Parsed& p, LineReader& r, long tag, const Eigen::Vector3d& x) {
  if (tag < 1) r.fail("node tag " + std::to_string(tag) + ": Gmsh's tags are 1 or more");
  if (!x.allFinite()) r.fail("node " + std::to_string(tag) + " has a non-finite coordinate");
  if (!p.node_index.emplace(tag, static_cast<int>(p.coords.size())).second)
    r.fail("node " + std::to_string(tag) + " defined twice");
  p.coords.push_back(x);
}

void read_physical_names(LineReader& r, Parsed& p) {
  auto s = r.expect("the number of physical names");
  const long n = read_count(s, r, "the number of physical names", kMinPhysicalNameLineBytes);
  for (long i = 0; i < n; ++i) {
    auto l = r.expect("a physical name");
    const int dim = read_field<int>(l, r, "a dimension");
    const int tag = read_field<int>(l, r, "a physical tag");
    std::string name;
    std::getline(l, name);
    const auto a = name.find('"'), b = name.rfind('"');
    name = (a != std::string::npos && b > a) ? name.substr(a + 1, b - a - 1) : name;
    if (dim == 3) p.physical_names[tag] = name;
    if (dim == 2) p.surface_names[tag] = name;
  }
  skip_section(r, "$PhysicalNames");
}

void read_v2(LineReader& r, Parsed& p) {
  while (r.next()) {
    const std::string head = r.text().substr(0, r.text().find_first_of(" \t"));
    if (head == "$PhysicalNames") {
      read_physical_names(r, p);
    } else if (head == "$Nodes") {
      auto s = r.expect("the node count");
      const long n = read_count(s, r, "the node count", kMinNodeLineBytes);
      for (long i = 0; i < n; ++i) {
        auto l = r.expect("a node");
        const long tag = read_field<long>(l, r, "a node tag");
        Eigen::Vector3d x;
        for (int k = 0; k < 3; ++k) x[k] = read_field<double>(l, r, "a coordinate");
        expect_line_end(l, r, "a node line", 4);
        add_node(p, r, tag, x);
      }
      skip_section(r, "$Nodes");
    } else if (head == "$Elements") {
      auto s = r.expect("the element count");
      const long n = read_count(s, r, "the element count", kMinElementLineBytes);
      for (long i = 0; i < n; ++i) {
        auto l = r.expect("an element");
        const long tag = read_field<long>(l, r, "an element tag");
        const int type = read_field<int>(l, r, "an element type");
        const int ntags = read_field<int>(l, r, "a tag count");
        int physical = 0;
        for (int k = 0; k < ntags; ++k) {
          const int t = read_field<int>(l, r, "a tag");
          if (k == 0) physical = t;
        }
        if (type == kTriangle3 && physical != 0) {
          RawTriangle tri{{}, {physical}, r.line()};
          for (int k = 0; k < 3; ++k) tri.node_tags[k] = read_field<long>(l, r, "a node tag");
          expect_line_end(l, r, "a triangle line", 3 + 3 + ntags);
          p.triangles.push_back(tri);
          continue;
        }
        if (is_lower_dimensional(type)) continue;
        if (type != kTet4)
          r.fail("element " + std::to_string(tag) + " has type " + std::to_string(type) +
                 ": only 4-node tetrahedra (type 4) are supported, with points, lines and "
                 "triangles ignored");
        RawTet t{{}, physical, r.line()};
        for (int k = 0; k < 4; ++k) t.node_tags[k] = read_field<long>(l, r, "a node tag");
        expect_line_end(l, r, "a tetrahedron line", 3 + 4 + ntags);
        p.tets.push_back(t);
      }
      skip_section(r, "$Elements");
    } else if (head.rfind("$", 0) == 0 && head.rfind("$End", 0) != 0) {
      skip_section(r, head);
    }
  }
}

void read_v4(LineReader& r, Parsed& p) {
  std::unordered_map<int, int> volume_physical;                 // volume entity tag -> physical tag
  std::unordered_map<int, std::vector<int>> surface_physicals;  // surface entity -> groups
  while (r.next()) {
    const std::string head = r.text().substr(0, r.text().find_first_of(" \t"));
    if (head == "$PhysicalNames") {
      read_physical_names(r, p);
    } else if (head == "$Entities") {
      auto s = r.expect("entity counts");
      long counts[4];
      for (long& c : counts) c = read_count(s, r, "an entity count", kMinEntityLineBytes);
      for (int dim = 0; dim < 4; ++dim) {
        for (long i = 0; i < counts[dim]; ++i) {
          auto l = r.expect("an entity");
          const int tag = read_field<int>(l, r, "an entity tag");
          const int nbox = dim == 0 ? 3 : 6;
          for (int k = 0; k < nbox; ++k) read_field<double>(l, r, "a bounding-box coordinate");
          const int nphys = read_field<int>(l, r, "a physical tag count");
          int physical = 0;
          std::vector<int> all;
          for (int k = 0; k < nphys; ++k) {
            const int t = read_field<int>(l, r, "a physical tag");
            if (k == 0) physical = t;
            all.push_back(t);
          }
          if (dim == 3) volume_physical[tag] = physical;
          if (dim == 2 && !all.empty()) surface_physicals[tag] = all;
        }
      }
      skip_section(r, "$Entities");
    } else if (head == "$Nodes") {
      auto s = r.expect("the node header");
      const int header_line = r.line();
      const long blocks = read_count(s, r, "the entity block count", kMinBlockLineBytes);
      const long total = read_count(s, r, "the node count", kMinNodeLineBytes);
      long counted = 0;
      for (long b = 0; b < blocks; ++b) {
        auto l = r.expect("a node block header");
        read_field<int>(l, r, "an entity dimension");
        read_field<int>(l, r, "an entity tag");
        const int parametric = read_field<int>(l, r, "the parametric flag");
        const long n = read_count(l, r, "the block's node count", kMinNodeLineBytes);
        counted += n;
        if (counted > total)
          r.fail("the node blocks hold more than the " + std::to_string(total) +
                 " nodes the $Nodes header (line " + std::to_string(header_line) + ") says");
        std::vector<long> tags(n);
        for (long i = 0; i < n; ++i) {
          auto t = r.expect("a node tag");
          tags[i] = read_field<long>(t, r, "a node tag");
          expect_line_end(t, r, "a node tag line", 1);
        }
        for (long i = 0; i < n; ++i) {
          auto c = r.expect("node coordinates");
          Eigen::Vector3d x;
          for (int k = 0; k < 3; ++k) x[k] = read_field<double>(c, r, "a coordinate");
          // A parametric node's u (, v) follow on its line; not needed, but no more than those.
          for (int k = 0; k < parametric * 2; ++k) {
            double u;
            if (!(c >> u)) break;
          }
          expect_line_end(c, r, "a node's coordinate line", parametric ? 5 : 3);
          add_node(p, r, tags[i], x);
        }
      }
      if (counted != total)
        r.fail("the node blocks hold " + std::to_string(counted) +
               " nodes, the $Nodes header (line " + std::to_string(header_line) + ") says " +
               std::to_string(total));
      skip_section(r, "$Nodes");
    } else if (head == "$Elements") {
      auto s = r.expect("the element header");
      const int header_line = r.line();
      const long blocks = read_count(s, r, "the entity block count", kMinBlockLineBytes);
      const long total = read_count(s, r, "the element count", kMinElementLineBytes);
      long counted = 0;
      for (long b = 0; b < blocks; ++b) {
        auto l = r.expect("an element block header");
        const int dim = read_field<int>(l, r, "an entity dimension");
        const int entity = read_field<int>(l, r, "an entity tag");
        const int type = read_field<int>(l, r, "an element type");
        const long n = read_count(l, r, "the block's element count", kMinElementLineBytes);
        counted += n;
        if (counted > total)
          r.fail("the element blocks hold more than the " + std::to_string(total) +
                 " elements the $Elements header (line " + std::to_string(header_line) + ") says");
        const bool skip = is_lower_dimensional(type);
        if (!skip && type != kTet4)
          r.fail("element block of type " + std::to_string(type) +
                 ": only 4-node tetrahedra (type 4) are supported, with points, lines and "
                 "triangles ignored");
        const auto vp = volume_physical.find(entity);
        const int physical = (dim == 3 && vp != volume_physical.end()) ? vp->second : 0;
        const auto sp = surface_physicals.find(entity);
        const bool grouped_triangles =
            type == kTriangle3 && dim == 2 && sp != surface_physicals.end();
        for (long i = 0; i < n; ++i) {
          auto e = r.expect("an element");
          if (grouped_triangles) {
            read_field<long>(e, r, "an element tag");
            RawTriangle tri{{}, sp->second, r.line()};
            for (int k = 0; k < 3; ++k) tri.node_tags[k] = read_field<long>(e, r, "a node tag");
            expect_line_end(e, r, "a triangle line", 4);
            p.triangles.push_back(tri);
            continue;
          }
          if (skip) continue;
          read_field<long>(e, r, "an element tag");
          RawTet t{{}, physical, r.line()};
          for (int k = 0; k < 4; ++k) t.node_tags[k] = read_field<long>(e, r, "a node tag");
          expect_line_end(e, r, "a tetrahedron line", 5);
          p.tets.push_back(t);
        }
      }
      if (counted != total)
        r.fail("the element blocks hold " + std::to_string(counted) +
               " elements, the $Elements header (line " + std::to_string(header_line) + ") says " +
               std::to_string(total));
      skip_section(r, "$Elements");
    } else if (head.rfind("$", 0) == 0 && head.rfind("$End", 0) != 0) {
      skip_section(r, head);
    }
  }
}

Region region_of(const Parsed& p, int physical, const std::string& path, int line) {
  const auto named = p.physical_names.find(physical);
  if (named != p.physical_names.end()) {
    if (named->second == "muscle") return Region::kMuscle;
    if (named->second == "tendon") return Region::kTendon;
  }
  if (physical == 0 || physical == 1) return Region::kMuscle;
  if (physical == 2) return Region::kTendon;
  throw std::runtime_error(path + ":" + std::to_string(line) + ": physical group " +
                           std::to_string(physical) +
                           " is not a region: accepted are 1 or \"muscle\", 2 or \"tendon\"");
}

Parsed parse_gmsh(const std::string& path) {
  LineReader r(path);
  if (!r.next() || r.text().rfind("$MeshFormat", 0) != 0)
    r.fail("not a Gmsh mesh: the file must start with $MeshFormat");
  auto s = r.expect("the format version");
  const std::string version = read_field<std::string>(s, r, "the format version");
  const int file_type = read_field<int>(s, r, "the file type");
  if (file_type != 0) r.fail("binary .msh files are not supported: save as ASCII");
  skip_section(r, "$MeshFormat");
  Parsed p;
  if (version.rfind("2.", 0) == 0) {
    read_v2(r, p);
  } else if (version == "4.1") {
    read_v4(r, p);
  } else {
    r.fail("format version " + version + " is not supported: accepted are 2.2 and 4.1");
  }
  return p;
}

// The tets of `p` with the nodes they use, numbered in file order (`used`: file node index ->
// mesh node, or -1); regions set by `region_of_tet`.
template <typename RegionOf>
TetMesh build_mesh(const std::string& path, const Parsed& p, std::vector<int>* used_out,
                   RegionOf region_of_tet) {
  TetMesh mesh;
  std::vector<int>& used = *used_out;
  used.assign(p.coords.size(), -1);
  std::vector<std::array<int, 4>> raw(p.tets.size());
  for (size_t e = 0; e < p.tets.size(); ++e) {
    for (int k = 0; k < 4; ++k) {
      const auto it = p.node_index.find(p.tets[e].node_tags[k]);
      if (it == p.node_index.end())
        throw std::runtime_error(path + ":" + std::to_string(p.tets[e].line) +
                                 ": element refers to node " +
                                 std::to_string(p.tets[e].node_tags[k]) + ", which is not defined");
      raw[e][k] = it->second;
      used[it->second] = 0;
    }
  }
  int count = 0;
  for (int& u : used) u = u == 0 ? count++ : -1;
  mesh.rest.resize(3, count);
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i] >= 0) mesh.rest.col(used[i]) = p.coords[i];
  for (size_t e = 0; e < p.tets.size(); ++e) {
    mesh.tets.push_back({used[raw[e][0]], used[raw[e][1]], used[raw[e][2]], used[raw[e][3]]});
    mesh.region.push_back(region_of_tet(p.tets[e]));
  }
  try {
    validate_mesh(mesh, path);
  } catch (const std::invalid_argument& e) {
    // Name the file line of an offending element where there is one.
    std::string msg = e.what();
    const auto pos = msg.find("tetrahedron ");
    if (pos != std::string::npos) {
      const int idx = std::atoi(msg.c_str() + pos + 12);
      if (idx >= 0 && idx < static_cast<int>(p.tets.size()))
        msg = path + ":" + std::to_string(p.tets[idx].line) + ": " + msg.substr(path.size() + 2);
    }
    throw std::runtime_error(msg);
  }
  return mesh;
}

}  // namespace

TetMesh read_gmsh(const std::string& path) {
  const Parsed p = parse_gmsh(path);
  std::vector<int> used;
  return build_mesh(path, p, &used,
                    [&](const RawTet& t) { return region_of(p, t.physical, path, t.line); });
}

LabelledMesh read_gmsh_labelled(const std::string& path) {
  const Parsed p = parse_gmsh(path);
  LabelledMesh l;
  // Volume groups in order of their tags; a tag without a name is named by its number.
  std::map<int, int> group_of_tag;
  for (const RawTet& t : p.tets)
    if (t.physical != 0) group_of_tag.emplace(t.physical, 0);
  for (auto& [tag, group] : group_of_tag) {
    group = static_cast<int>(l.volume_groups.size());
    const auto named = p.physical_names.find(tag);
    l.volume_groups.push_back(named != p.physical_names.end() ? named->second
                                                              : std::to_string(tag));
  }
  std::vector<int> used;
  l.mesh = build_mesh(path, p, &used, [&](const RawTet& t) {
    if (t.physical == 0) return Region::kMuscle;
    return l.volume_groups[group_of_tag.at(t.physical)] == "tendon" ? Region::kTendon
                                                                    : Region::kMuscle;
  });
  for (const RawTet& t : p.tets)
    l.group_of_tet.push_back(t.physical == 0 ? -1 : group_of_tag.at(t.physical));
  for (const RawTriangle& tri : p.triangles) {
    for (int tag : tri.physicals) {
      const auto named = p.surface_names.find(tag);
      const std::string name = named != p.surface_names.end() ? named->second : std::to_string(tag);
      std::vector<int>& nodes = l.surface_groups[name];
      for (long node_tag : tri.node_tags) {
        const auto it = p.node_index.find(node_tag);
        if (it == p.node_index.end() || used[it->second] < 0)
          throw std::runtime_error(path + ":" + std::to_string(tri.line) +
                                   ": a triangle of "
                                   "surface group '" +
                                   name + "' uses node " + std::to_string(node_tag) +
                                   ", which no tetrahedron has");
        nodes.push_back(used[it->second]);
      }
    }
  }
  for (auto& [name, nodes] : l.surface_groups) {
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  }
  return l;
}

namespace {

// Surface triangles (mesh nodes, outward) whose three nodes are all in `nodes`.
std::vector<std::array<int, 3>> triangles_within(const Surface& s, const std::vector<int>& nodes,
                                                 int node_count) {
  std::vector<char> in(node_count, 0);
  for (int n : nodes) in[n] = 1;
  std::vector<std::array<int, 3>> out;
  for (const auto& t : s.triangles) {
    const std::array<int, 3> m = {s.node_of_vertex[t[0]], s.node_of_vertex[t[1]],
                                  s.node_of_vertex[t[2]]};
    if (in[m[0]] && in[m[1]] && in[m[2]]) out.push_back(m);
  }
  return out;
}

}  // namespace

void write_gmsh_labelled(const std::string& path, const LabelledMesh& l,
                         const Eigen::Matrix3Xd& x) {
  const TetMesh& mesh = l.mesh;
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.precision(17);
  const int volumes = static_cast<int>(l.volume_groups.size());
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  out << "$PhysicalNames\n" << volumes + l.surface_groups.size() << "\n";
  for (int g = 0; g < volumes; ++g) out << "3 " << g + 1 << " \"" << l.volume_groups[g] << "\"\n";
  int tag = volumes;
  for (const auto& [name, nodes] : l.surface_groups)
    out << "2 " << ++tag << " \"" << name << "\"\n";
  out << "$EndPhysicalNames\n$Nodes\n" << mesh.node_count() << "\n";
  for (int i = 0; i < mesh.node_count(); ++i)
    out << i + 1 << ' ' << x(0, i) << ' ' << x(1, i) << ' ' << x(2, i) << '\n';
  const Surface surface = extract_surface(mesh);
  std::vector<std::pair<int, std::array<int, 3>>> tris;  // physical tag, nodes
  tag = volumes;
  for (const auto& [name, nodes] : l.surface_groups) {
    ++tag;
    for (const auto& t : triangles_within(surface, nodes, mesh.node_count()))
      tris.push_back({tag, t});
  }
  out << "$EndNodes\n$Elements\n" << tris.size() + mesh.tets.size() << "\n";
  long id = 0;
  for (const auto& [phys, t] : tris)
    out << ++id << " 2 2 " << phys << ' ' << phys << ' ' << t[0] + 1 << ' ' << t[1] + 1 << ' '
        << t[2] + 1 << '\n';
  for (int e = 0; e < mesh.tet_count(); ++e) {
    const int phys = l.group_of_tet[e] + 1;  // 0: no group
    const Tet& t = mesh.tets[e];
    out << ++id << " 4 2 " << phys << ' ' << phys << ' ' << t[0] + 1 << ' ' << t[1] + 1 << ' '
        << t[2] + 1 << ' ' << t[3] + 1 << '\n';
  }
  out << "$EndElements\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_gmsh(const std::string& path, const TetMesh& mesh, const Eigen::Matrix3Xd& x) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.precision(17);
  out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  out << "$PhysicalNames\n2\n3 1 \"muscle\"\n3 2 \"tendon\"\n$EndPhysicalNames\n";
  out << "$Nodes\n" << mesh.node_count() << "\n";
  for (int i = 0; i < mesh.node_count(); ++i)
    out << i + 1 << ' ' << x(0, i) << ' ' << x(1, i) << ' ' << x(2, i) << '\n';
  out << "$EndNodes\n$Elements\n" << mesh.tet_count() << "\n";
  for (int e = 0; e < mesh.tet_count(); ++e) {
    const int tag = static_cast<int>(mesh.region[e]);
    const Tet& t = mesh.tets[e];
    out << e + 1 << " 4 2 " << tag << ' ' << tag << ' ' << t[0] + 1 << ' ' << t[1] + 1 << ' '
        << t[2] + 1 << ' ' << t[3] + 1 << '\n';
  }
  out << "$EndElements\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace myofem::io
