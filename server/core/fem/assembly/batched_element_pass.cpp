#include "fem/assembly/batched_element_pass.hpp"

#include <immintrin.h>

#include <cstring>

#include "fem/parallel/element_partition.hpp"

namespace myofem {
namespace {

// Four doubles, one per element of a batch (GCC vector extension: AVX2 with operators).
typedef double v4 __attribute__((vector_size(32)));

inline v4 load(const double* p) {
  v4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline v4 splat(double a) { return v4{a, a, a, a}; }
inline v4 vsqrt(v4 a) { return (v4)_mm256_sqrt_pd((__m256d)a); }

struct V3 {
  v4 x, y, z;
};
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 scaled(const V3& a, v4 s) { return {a.x * s, a.y * s, a.z * s}; }
inline v4 dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// 3x3 per lane, row-major m[3 * i + j].
struct M3 {
  v4 m[9];
};
inline M3 mul(const M3& a, const M3& b) {
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[3 * i + j] =
          a.m[3 * i] * b.m[j] + a.m[3 * i + 1] * b.m[3 + j] + a.m[3 * i + 2] * b.m[6 + j];
  return r;
}
inline M3 mul_tn(const M3& a, const M3& b) {  // a^T b
  M3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[3 * i + j] = a.m[i] * b.m[j] + a.m[3 + i] * b.m[3 + j] + a.m[6 + i] * b.m[6 + j];
  return r;
}
// Edge matrix [x1-x0 x2-x0 x3-x0] (columns) of positions p[0..3].
inline M3 edges(const V3 p[4]) {
  M3 d;
  for (int k = 0; k < 3; ++k) {
    const V3 e = p[k + 1] - p[0];
    d.m[k] = e.x;
    d.m[3 + k] = e.y;
    d.m[6 + k] = e.z;
  }
  return d;
}
// V sigma = V mu (H + H^T) + V lambda tr(H) I for H = R^T F - I.
inline M3 volume_stress(const M3& R, const M3& F, v4 vl, v4 vm) {
  M3 H = mul_tn(R, F);
  H.m[0] -= 1.0;
  H.m[4] -= 1.0;
  H.m[8] -= 1.0;
  const v4 tr = vl * (H.m[0] + H.m[4] + H.m[8]);
  M3 s;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.m[3 * i + j] = vm * (H.m[3 * i + j] + H.m[3 * j + i]);
  s.m[0] += tr;
  s.m[4] += tr;
  s.m[8] += tr;
  return s;
}

inline v4 determinant(const M3& F) {
  return F.m[0] * (F.m[4] * F.m[8] - F.m[5] * F.m[7]) -
         F.m[1] * (F.m[3] * F.m[8] - F.m[5] * F.m[6]) +
         F.m[2] * (F.m[3] * F.m[7] - F.m[4] * F.m[6]);
}

// Polar factor by 6 scaled Newton steps X <- (g X + (g X)^-T) / 2 (Higham 1986), four lanes at
// once: quadratic convergence takes an element's F to its rotation to round-off well within
// that; the caller checks orthogonality and det F > 0 per lane.
inline M3 polar_newton(const M3& F) {
  M3 X = F;
  for (int it = 0; it < 6; ++it) {
    // (X^-1)^T = cofactor(X) / det X.
    M3 C;
    C.m[0] = X.m[4] * X.m[8] - X.m[5] * X.m[7];
    C.m[1] = X.m[5] * X.m[6] - X.m[3] * X.m[8];
    C.m[2] = X.m[3] * X.m[7] - X.m[4] * X.m[6];
    C.m[3] = X.m[2] * X.m[7] - X.m[1] * X.m[8];
    C.m[4] = X.m[0] * X.m[8] - X.m[2] * X.m[6];
    C.m[5] = X.m[1] * X.m[6] - X.m[0] * X.m[7];
    C.m[6] = X.m[1] * X.m[5] - X.m[2] * X.m[4];
    C.m[7] = X.m[2] * X.m[3] - X.m[0] * X.m[5];
    C.m[8] = X.m[0] * X.m[4] - X.m[1] * X.m[3];
    const v4 inv_det = 1.0 / (X.m[0] * C.m[0] + X.m[1] * C.m[1] + X.m[2] * C.m[2]);
    v4 nx = splat(0.0), ni = splat(0.0);
    for (int f = 0; f < 9; ++f) {
      C.m[f] *= inv_det;
      nx += X.m[f] * X.m[f];
      ni += C.m[f] * C.m[f];
    }
    const v4 g = vsqrt(vsqrt(ni / nx));
    const v4 half_g = 0.5 * g, half_inv_g = 0.5 / g;
    for (int f = 0; f < 9; ++f) X.m[f] = half_g * X.m[f] + half_inv_g * C.m[f];
  }
  return X;
}

// The pass over one batch of four elements, phase by phase (BatchedElementPass::run_batches).

// The 4 nodes' 3-vectors of the 4 lanes from `xp` (3 doubles a node); padding lanes hold node
// -(n+1) and read node n.
inline void gather(const int* nodes, const double* xp, V3 out[4]) {
  for (int k = 0; k < 4; ++k) {
    double px[4], py[4], pz[4];
    for (int l = 0; l < 4; ++l) {
      const int n = nodes[4 * k + l];
      const double* q = xp + 3 * (n >= 0 ? n : -(n + 1));
      px[l] = q[0];
      py[l] = q[1];
      pz[l] = q[2];
    }
    out[k] = {load(px), load(py), load(pz)};
  }
}

// Each lane's rotation: the QR edge frame times the rest frame^T, the polar factor (lanes that
// are inverted or did not converge take the exact scalar path, an SVD), or identity.
inline M3 lane_rotations(RotationMethod method, const M3& ds, const M3& F, const M3& Rt) {
  M3 R;
  if (method == RotationMethod::kQr) {
    const V3 e1{ds.m[0], ds.m[3], ds.m[6]}, e2{ds.m[1], ds.m[4], ds.m[7]};
    const V3 a = scaled(e1, 1.0 / vsqrt(dot(e1, e1)));
    V3 cz = cross(e1, e2);
    cz = scaled(cz, 1.0 / vsqrt(dot(cz, cz)));
    const V3 bb = cross(cz, a);
    const M3 frame{{a.x, bb.x, cz.x, a.y, bb.y, cz.y, a.z, bb.z, cz.z}};
    return mul(frame, Rt);
  }
  if (method == RotationMethod::kPolar) {
    R = polar_newton(F);
    const v4 det = determinant(F);
    const M3 RtR = mul_tn(R, R);
    v4 err = splat(0.0);
    for (int f = 0; f < 9; ++f) {
      const v4 d = RtR.m[f] - (f % 4 == 0 ? 1.0 : 0.0);
      err += d * d;
    }
    for (int l = 0; l < 4; ++l) {
      if (det[l] > 0.0 && err[l] < 1e-24) continue;
      Eigen::Matrix3d Fl;
      for (int f = 0; f < 9; ++f) Fl(f / 3, f % 3) = F.m[f][l];
      const Eigen::Matrix3d Rl = polar_rotation(Fl);
      for (int f = 0; f < 9; ++f) R.m[f][l] = Rl(f / 3, f % 3);
    }
    return R;
  }
  for (int f = 0; f < 9; ++f) R.m[f] = splat(f % 4 == 0 ? 1.0 : 0.0);
  return R;
}

// The four nodes' forces from P = R (V sigma): g_b (b = 1..3) is row b-1 of dm_inv (`D`),
// f_b(i) = -sum_j P(i, j) D(b-1, j), and f_0 = -(f_1 + f_2 + f_3).
inline void node_forces(const M3& P, const M3& D, V3 f[4]) {
  for (int bn = 1; bn <= 3; ++bn) {
    const v4 g0 = D.m[3 * (bn - 1)], g1 = D.m[3 * (bn - 1) + 1], g2 = D.m[3 * (bn - 1) + 2];
    f[bn] = {-(P.m[0] * g0 + P.m[1] * g1 + P.m[2] * g2), -(P.m[3] * g0 + P.m[4] * g1 + P.m[5] * g2),
             -(P.m[6] * g0 + P.m[7] * g1 + P.m[8] * g2)};
  }
  f[0] = {-(f[1].x + f[2].x + f[3].x), -(f[1].y + f[2].y + f[3].y), -(f[1].z + f[2].z + f[3].z)};
}

// Adds `scale` times the real lanes' node forces into `fp` (3 doubles a node); returns how many
// of them are inverted or flat (det F <= 0).
inline int scatter_forces(const int* nodes, const v4& det, const V3 f[4], double scale,
                          double* fp) {
  int inverted = 0;
  for (int l = 0; l < 4; ++l) {
    if (nodes[l] < 0) continue;  // padding
    inverted += det[l] <= 0.0;
    for (int k = 0; k < 4; ++k) {
      double* o = fp + 3 * nodes[4 * k + l];
      o[0] += scale * f[k].x[l];
      o[1] += scale * f[k].y[l];
      o[2] += scale * f[k].z[l];
    }
  }
  return inverted;
}

// Stiffness: r_a = R g_a, K_ab = s (V lambda r_a r_b^T + V mu r_b r_a^T + V mu g_a.g_b I)
// [+ s V (g_a^T sigma(F) g_b) I with `geometric`], added into the blocks `slots` name (an odd
// slot is the global block (b, a): K_ab^T goes there; negative: a padding lane's).
inline void add_stiffness(const M3& D, const M3& R, const M3& F, v4 vl, v4 vm,
                          double stiffness_scale, bool geometric, const int* slots,
                          double* values) {
  V3 g[4], rg[4];
  for (int a = 1; a <= 3; ++a)
    g[a] = {D.m[3 * (a - 1)], D.m[3 * (a - 1) + 1], D.m[3 * (a - 1) + 2]};
  g[0] = {-(g[1].x + g[2].x + g[3].x), -(g[1].y + g[2].y + g[3].y), -(g[1].z + g[2].z + g[3].z)};
  for (int a = 0; a < 4; ++a)
    rg[a] = {R.m[0] * g[a].x + R.m[1] * g[a].y + R.m[2] * g[a].z,
             R.m[3] * g[a].x + R.m[4] * g[a].y + R.m[5] * g[a].z,
             R.m[6] * g[a].x + R.m[7] * g[a].y + R.m[8] * g[a].z};
  const v4 sl = stiffness_scale * vl, sm = stiffness_scale * vm;
  M3 sig{};
  if (geometric) {
    // V sigma(F) in the rotated frame against the rest gradients:
    // g_a^T sigma g_b = (R g_a)^T (R sigma R^T) (R g_b).
    sig = volume_stress(R, F, vl, vm);
    for (int f2 = 0; f2 < 9; ++f2) sig.m[f2] *= stiffness_scale;
  }
  for (int k = 0; k < 10; ++k) {
    const int a = kTetBlockPairs[k][0], bb = kTetBlockPairs[k][1];
    const v4 ra[3] = {rg[a].x, rg[a].y, rg[a].z}, rb[3] = {rg[bb].x, rg[bb].y, rg[bb].z};
    v4 d = sm * dot(g[a], g[bb]);
    if (geometric) {
      const V3 sg{sig.m[0] * g[bb].x + sig.m[1] * g[bb].y + sig.m[2] * g[bb].z,
                  sig.m[3] * g[bb].x + sig.m[4] * g[bb].y + sig.m[5] * g[bb].z,
                  sig.m[6] * g[bb].x + sig.m[7] * g[bb].y + sig.m[8] * g[bb].z};
      d += dot(g[a], sg);
    }
    v4 K[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) K[3 * i + j] = sl * ra[i] * rb[j] + sm * rb[i] * ra[j];
    K[0] += d;
    K[4] += d;
    K[8] += d;
    for (int l = 0; l < 4; ++l) {
      const int slot = slots[4 * k + l];
      if (slot < 0) continue;
      double* out = values + 9 * (slot >> 1);
      if (slot & 1) {
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) out[3 * i + j] += K[3 * j + i][l];
      } else {
        for (int q = 0; q < 9; ++q) out[q] += K[q][l];
      }
    }
  }
}

}  // namespace

BatchedElementPass::BatchedElementPass(const FemModel& model) : model_(model) {
  const ElementPartition partition = partition_elements(model.mesh());
  const std::vector<int>* parts[kParts] = {&partition.halves[0], &partition.halves[1],
                                           &partition.separator};
  part_batches_[0] = 0;
  for (int p = 0; p < kParts; ++p)
    part_batches_[p + 1] = part_batches_[p] + (static_cast<int>(parts[p]->size()) + 3) / 4;
  batches_ = part_batches_[kParts];
  separator_elements_ = static_cast<int>(partition.separator.size());
  rest_.assign(static_cast<size_t>(batches_) * kFields * 4, 0.0);
  nodes_.assign(static_cast<size_t>(batches_) * 16, -1);
  slots_.assign(static_cast<size_t>(batches_) * 40, -1);
  for (int p = 0; p < kParts; ++p) {
    const std::vector<int>& elements = *parts[p];
    const int lanes = 4 * (part_batches_[p + 1] - part_batches_[p]);
    for (int i = 0; i < lanes; ++i) {
      const int b = part_batches_[p] + i / 4, l = i % 4;
      // Padding lanes repeat the part's first element (valid, finite) on negated nodes
      // -(n + 1): computed, never scattered.
      const bool padding = i >= static_cast<int>(elements.size());
      const int e = elements[padding ? 0 : i];
      const CorotationalElement& el = model.elements()[e];
      double* r = rest_.data() + static_cast<size_t>(b) * kFields * 4;
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) {
          r[(3 * row + col) * 4 + l] = el.dm_inv(row, col);
          r[(9 + 3 * row + col) * 4 + l] = el.rest_frame_t(row, col);
        }
      r[18 * 4 + l] = el.volume * el.lambda;
      r[19 * 4 + l] = el.volume * el.mu;
      for (int k = 0; k < 4; ++k) {
        const int n = model.mesh().tets[e][k];
        nodes_[16 * b + 4 * k + l] = padding ? -(1 + n) : n;
      }
      if (!padding)
        for (int k = 0; k < 10; ++k) slots_[40 * b + 4 * k + l] = model.block_slot(e, k);
    }
  }
}

int BatchedElementPass::run(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd* v, double c,
                            double force_scale, double stiffness_scale, bool geometric,
                            Eigen::Matrix3Xd* forces, double* values, ParallelTasks& tasks) const {
  const PassInputs in{x, v, c, force_scale, stiffness_scale, geometric, forces, values};
  // The halves share no node: their scatters are disjoint. The separator touches both, so it
  // runs after them, on the caller's thread.
  int inverted[2] = {0, 0};
  tasks.run(2, [&](int half) {
    inverted[half] = run_batches(part_batches_[half], part_batches_[half + 1], in);
  });
  return inverted[0] + inverted[1] + run_batches(part_batches_[2], part_batches_[3], in);
}

int BatchedElementPass::run_batches(int first, int last, const PassInputs& in) const {
  const RotationMethod method = model_.options().rotation;
  const double* vp = in.v ? in.v->data() : nullptr;
  int inverted = 0;
  for (int b = first; b < last; ++b) {
    const double* r = rest_.data() + static_cast<size_t>(b) * kFields * 4;
    const int* nodes = nodes_.data() + 16 * b;
    V3 p[4];
    gather(nodes, in.x.data(), p);
    M3 D, Rt;
    for (int f = 0; f < 9; ++f) {
      D.m[f] = load(r + 4 * f);
      Rt.m[f] = load(r + 4 * (9 + f));
    }
    const v4 vl = load(r + 4 * 18), vm = load(r + 4 * 19);
    const M3 ds = edges(p);
    const M3 F = mul(ds, D);
    const M3 R = lane_rotations(method, ds, F, Rt);

    // Effective gradient F + c L, stress, forces f_b = -R (V sigma) g_b.
    M3 Fe = F;
    if (vp != nullptr && in.c != 0.0) {
      V3 q[4];
      gather(nodes, vp, q);
      const M3 L = mul(edges(q), D);
      for (int f = 0; f < 9; ++f) Fe.m[f] += in.c * L.m[f];
    }
    V3 f[4];
    node_forces(mul(R, volume_stress(R, Fe, vl, vm)), D, f);
    inverted += scatter_forces(nodes, determinant(F), f, in.force_scale, in.forces->data());
    if (in.values != nullptr)
      add_stiffness(D, R, F, vl, vm, in.stiffness_scale, in.geometric, slots_.data() + 40 * b,
                    in.values);
  }
  return inverted;
}

}  // namespace myofem
