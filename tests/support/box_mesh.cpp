#include "support/box_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace myofem::test {

TetMesh make_box_mesh(double lx, double ly, double lz, int nx, int ny, int nz) {
  TetMesh m;
  auto id = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  m.rest.resize(3, (nx + 1) * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.rest.col(id(i, j, k)) << lx * i / nx, ly * j / ny, lz * k / nz;
  std::array<int, 3> perm = {0, 1, 2};
  std::vector<std::array<int, 3>> perms;
  do perms.push_back(perm);
  while (std::next_permutation(perm.begin(), perm.end()));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms) {
          std::array<int, 3> c = {i, j, k};
          Tet t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          if (signed_volume(m.rest, t) < 0) std::swap(t[2], t[3]);
          m.tets.push_back(t);
          m.region.push_back(Region::kMuscle);
        }
  return m;
}

std::vector<int> nodes_where(const TetMesh& mesh, int axis, double value) {
  std::vector<int> out;
  for (int n = 0; n < mesh.node_count(); ++n)
    if (std::abs(mesh.rest(axis, n) - value) < 1e-12) out.push_back(n);
  return out;
}

}  // namespace myofem::test
