#pragma once
// VTK XML output for ParaView: .vtu unstructured grids and a .pvd time series.

#include <string>
#include <utility>
#include <vector>

#include "mesh/tet_mesh.hpp"

namespace myofem::io {

/// Writes the tet mesh at positions `x` (3 x nodes, m) with cell data "region" and point data
/// "displacement" (x - rest, m). @throws std::runtime_error if the file cannot be written.
void write_vtu_volume(const std::string& path, const TetMesh& mesh, const Eigen::Matrix3Xd& x);

/// Writes the surface at node positions `x` (3 x mesh nodes, m) with cell data "region" and, if
/// given, one point scalar per surface vertex named `scalar_name`.
void write_vtu_surface(const std::string& path, const Surface& surface, const Eigen::Matrix3Xd& x,
                       const std::string& scalar_name = {}, const std::vector<double>& scalar = {});

/// A ParaView .pvd collection, rewritten after every added frame so that an interrupted run
/// still leaves a readable series.
class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  /// Records `file` (relative to the .pvd's folder) at `time` (s) and rewrites the .pvd.
  void add(double time, const std::string& file);

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace myofem::io
