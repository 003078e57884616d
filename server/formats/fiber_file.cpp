#include "formats/fiber_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "formats/file_limits.hpp"

namespace myofem::io {

FiberLayout read_fiber_csv(const std::string& path, double scale) {
  // A fiber file is a mesh's companion: the mesh's cap bounds it too.
  checked_file_size(path, kMaxMeshFileBytes, "fiber file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  auto fail = [&](int line, const std::string& what) -> void {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  };
  std::string text;
  int line = 1;
  if (!std::getline(in, text)) fail(1, "empty file: expected the header fiber,x,y,z[,share]");
  if (!text.empty() && text.back() == '\r') text.pop_back();
  const bool shares = text == "fiber,x,y,z,share";
  if (!shares && text != "fiber,x,y,z")
    fail(1, "header '" + text + "': expected fiber,x,y,z or fiber,x,y,z,share");
  const size_t cells = shares ? 5 : 4;
  FiberLayout out;
  std::vector<int> first_line;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) continue;
    std::vector<double> v;
    std::stringstream s(text);
    std::string cell;
    while (std::getline(s, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        fail(line, "cell '" + cell + "' is not a number");
      v.push_back(x);
    }
    if (v.size() != cells)
      fail(line, std::to_string(v.size()) + " cells, expected " + std::to_string(cells));
    const double id = v[0];
    const int count = static_cast<int>(out.lines.size());
    if (id == count) {
      out.lines.emplace_back();
      first_line.push_back(line);
      if (shares) {
        if (!(v[4] > 0 && std::isfinite(v[4]))) fail(line, "share must be > 0");
        out.force_share.push_back(v[4]);
      }
    } else if (id != count - 1) {
      char number[32];
      std::snprintf(number, sizeof number, "%.17g", id);
      fail(line, std::string("fiber ") + number +
                     " out of order: fibers are numbered 0, 1, ... with their "
                     "points together");
    }
    const Eigen::Vector3d x(v[1], v[2], v[3]);
    if (!x.allFinite()) fail(line, "a coordinate is not finite");
    out.lines.back().push_back(scale == 1.0 ? x : Eigen::Vector3d(scale * x));
  }
  if (out.lines.empty()) fail(line, "no fiber points");
  for (size_t f = 0; f < out.lines.size(); ++f)
    if (out.lines[f].size() < 2)
      fail(first_line[f], "fiber " + std::to_string(f) + " has one point (at least 2)");
  if (shares) {
    double sum = 0;
    for (double w : out.force_share) sum += w;
    for (double& w : out.force_share) w /= sum;
  }
  return out;
}

void write_fiber_csv(const std::string& path, const FiberLayout& fibers, double scale) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  const bool shares = !fibers.force_share.empty();
  out << (shares ? "fiber,x,y,z,share\n" : "fiber,x,y,z\n");
  char row[160];
  for (size_t f = 0; f < fibers.lines.size(); ++f)
    for (const Eigen::Vector3d& metres : fibers.lines[f]) {
      const Eigen::Vector3d x = scale == 1.0 ? metres : Eigen::Vector3d(metres / scale);
      int n = std::snprintf(row, sizeof row, "%zu,%.17g,%.17g,%.17g", f, x[0], x[1], x[2]);
      if (shares) std::snprintf(row + n, sizeof row - n, ",%.17g", fibers.force_share[f]);
      out << row << '\n';
    }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace myofem::io
