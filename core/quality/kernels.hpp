// Internal to core/quality: the shared inline pieces of the WCN computation, so that cost(),
// cost_gradient() and mesh_quality() produce bit-identical values.
#pragma once

#include "common/geometry.hpp"

namespace tetmesh::quality::detail {

constexpr double k3Sqrt2 = 4.24264068711928514641;  // 3 sqrt(2) = 3 det(S) / det(A), S = A W^-1

inline Vec3 scaled(const Vec3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }

// scale_to_safe of three edges with the common case inline: the same exponent (0 while the
// largest component lies in [2^-151, 2^150), where safe_scale_exponent gives 0), without
// its fmax and ilogb calls, which were a tenth of an optimize run. NaN components are
// skipped, as by fmax.
inline int edges_to_safe(Vec3 a[3]) {
  double m = 0;
  for (int i = 0; i < 3; ++i) {
    const double c[3] = {std::fabs(a[i].x), std::fabs(a[i].y), std::fabs(a[i].z)};
    for (double v : c) m = v > m ? v : m;
  }
  if (m >= 0x1p-151 && m < 0x1p150) return 0;
  return scale_to_safe(a, 3);
}

// WCN = ||S||_F ||adj S||_F / (3 det S), S = A W^-1, in vertex-symmetric form: W^T W =
// (I + 1 1^T) / 2 makes f = ||S||_F^2 half the sum of the squared edge lengths and
// g = ||adj S||_F^2 = 2 ||W adj A||_F^2 the sum of |n_f|^2 over the four face normals n_f
// (twice the face areas), while det S = sqrt(2) J. So WCN = sqrt(f g) / (3 sqrt(2) J).
struct WcnTerms {
  Vec3 a1, a2, a3;      // a_i = p_i - p0, the columns of A
  Vec3 n1, n2, n3, n4;  // a2 x a3, a3 x a1, a1 x a2 (= cof A; inward for J > 0), and the
                        // outward (a2 - a1) x (a3 - a1) of the face opposite p0
  double f, g, J;
  // The a_i are the true edges times 2^-length_exponent (see scale_to_safe): 0 for tets of
  // ordinary size; far from it (coordinates near 1e150 or 1e-120) the edges are scaled so
  // that f, g, J neither overflow nor underflow. WCN, cost, angles and aspect ratio are
  // scale-free; lengths are multiplied by 2^length_exponent, gradients divided by it.
  int length_exponent;
};

// f, g, J and the normals of the edges a (already scaled, length_exponent set by the caller).
// Two of the four normals, and two of the six dot products, at a time in SSE2 lanes (part of
// x86-64, so no build flag): every lane does the scalar formula's operations in its order
// (a.x b.x + a.y b.y, then + a.z b.z; no fused multiply-add), so the values are the scalar
// formula's bit for bit, at about half the instructions of the run's most called function.
// wide_cost.cpp repeats these operations (and cost_from_terms') four tets at a time: a change
// here must be made there too (wide_cost_test compares the two bit for bit).
[[gnu::always_inline]] inline void fill_wcn_terms(const Vec3 a[3], WcnTerms& t) {
  typedef double Pair __attribute__((vector_size(16)));
  t.a1 = a[0];
  t.a2 = a[1];
  t.a3 = a[2];
  const Vec3 b = t.a2 - t.a1, c = t.a3 - t.a1;
  // n1 = a2 x a3 and n2 = a3 x a1 in lanes (0, 1); n3 = a1 x a2 and n4 = b x c likewise.
  const Pair ux = {t.a2.x, t.a3.x}, uy = {t.a2.y, t.a3.y}, uz = {t.a2.z, t.a3.z};
  const Pair vx = {t.a3.x, t.a1.x}, vy = {t.a3.y, t.a1.y}, vz = {t.a3.z, t.a1.z};
  const Pair n12x = uy * vz - uz * vy, n12y = uz * vx - ux * vz, n12z = ux * vy - uy * vx;
  const Pair sx = {t.a1.x, b.x}, sy = {t.a1.y, b.y}, sz = {t.a1.z, b.z};
  const Pair wx = {t.a2.x, c.x}, wy = {t.a2.y, c.y}, wz = {t.a2.z, c.z};
  const Pair n34x = sy * wz - sz * wy, n34y = sz * wx - sx * wz, n34z = sx * wy - sy * wx;
  t.n1 = {n12x[0], n12y[0], n12z[0]};
  t.n2 = {n12x[1], n12y[1], n12z[1]};
  t.n3 = {n34x[0], n34y[0], n34z[0]};
  t.n4 = {n34x[1], n34y[1], n34z[1]};
  // Same expression as orient3d, so the inverted test agrees with the rest of tetmesh.
  t.J = dot(t.a1, t.n1);
  // f = a^T P a with P = (W^T W)^-1 = 2 I - 1 1^T / 2; the dots a1.a1, a2.a2 | a3.a3, a1.a2 |
  // a1.a3, a2.a3 in lanes.
  const Pair px = {t.a1.x, t.a2.x}, py = {t.a1.y, t.a2.y}, pz = {t.a1.z, t.a2.z};
  const Pair qx = {t.a3.x, t.a1.x}, qy = {t.a3.y, t.a1.y}, qz = {t.a3.z, t.a1.z};
  const Pair rx = {t.a3.x, t.a2.x}, ry = {t.a3.y, t.a2.y}, rz = {t.a3.z, t.a2.z};
  const Pair d11_22 = px * px + py * py + pz * pz;  // a1.a1, a2.a2
  const Pair d33_12 = qx * rx + qy * ry + qz * rz;  // a3.a3, a1.a2
  const Pair tx = {t.a3.x, t.a3.x}, ty = {t.a3.y, t.a3.y}, tz = {t.a3.z, t.a3.z};
  const Pair d13_23 = px * tx + py * ty + pz * tz;  // a1.a3, a2.a3
  t.f = 1.5 * (d11_22[0] + d11_22[1] + d33_12[0]) - (d33_12[1] + d13_23[0] + d13_23[1]);
  const Pair g12 = n12x * n12x + n12y * n12y + n12z * n12z;
  const Pair g34 = n34x * n34x + n34y * n34y + n34z * n34z;
  t.g = g12[0] + g12[1] + g34[0] + g34[1];
}

// The terms with the edges scaled by edges_to_safe: out of line, it is the rare path.
[[gnu::noinline]] inline WcnTerms wcn_terms_scaled(const double* p0, const double* p1,
                                                   const double* p2, const double* p3) {
  WcnTerms t;
  const Vec3 o = load(p0);
  Vec3 a[3] = {load(p1) - o, load(p2) - o, load(p3) - o};
  t.length_exponent = edges_to_safe(a);
  fill_wcn_terms(a, t);
  return t;
}

// Always inlined: cost() needs only f, g and J, and an out-of-line call that stores the whole
// struct was half the instructions of an optimize run. Same expressions, so same values.
// The terms are first computed on the unscaled edges. P's eigenvalues are 2, 2 and 1/2, so
// f lies in [m^2 / 2, 18 m^2] for the largest edge component m: f in (2^-290, 2^296) puts m
// well inside [2^-151, 2^150), where edges_to_safe scales nothing, and the values are the
// scaled path's bit for bit. Anything else (overflow, underflow, NaN) takes that path.
[[gnu::always_inline]] inline WcnTerms wcn_terms(const double* p0, const double* p1,
                                                 const double* p2, const double* p3) {
  WcnTerms t;
  const Vec3 o = load(p0);
  const Vec3 a[3] = {load(p1) - o, load(p2) - o, load(p3) - o};
  fill_wcn_terms(a, t);
  if (!(t.f > 0x1p-290 && t.f < 0x1p296)) return wcn_terms_scaled(p0, p1, p2, p3);
  t.length_exponent = 0;
  return t;
}

// 1 / WCN = 3 sqrt(2) J / sqrt(f g) for J > 0, written as cost_gradient() needs its parts so
// that both give bit-identical costs. (f g cannot underflow: the edges are scaled.)
inline double inverse_sqrt_fg(const WcnTerms& t) { return std::sqrt(1.0 / (t.f * t.g)); }
inline double inverse_wcn(const WcnTerms& t) { return k3Sqrt2 * t.J * inverse_sqrt_fg(t); }
inline double wcn_from_terms(const WcnTerms& t) { return std::sqrt(t.f * t.g) / (k3Sqrt2 * t.J); }

// The scale-free inverted branch 1 - J / l_rms^3, with l_rms^2 = (sum of squared edges) / 6
// = f / 3. All-coincident points: 1.
inline double inverted_cost(const WcnTerms& t) {
  if (!(t.f > 0)) return 1.0;
  const double u = 3.0 / t.f;
  return 1.0 - t.J * (u * std::sqrt(u));
}

inline double cost_from_terms(const WcnTerms& t) {
  return t.J > 0 ? 1.0 - inverse_wcn(t) : inverted_cost(t);
}

// quality::cost() inline, for loops that evaluate it per tet and trial position (the
// smoother's): the same expressions, so the same value bit for bit, without a call.
[[gnu::always_inline]] inline double cost_inline(const double* p0, const double* p1,
                                                 const double* p2, const double* p3) {
  return cost_from_terms(wcn_terms(p0, p1, p2, p3));
}

// A cost function's value, with quality::cost (inline_cost: fn is &quality::cost) evaluated
// inline, the same bits: for the loops that take any cost function but mostly get that one
// (the flip search's calls through the pointer were a tenth of an optimize run).
[[gnu::always_inline]] inline double cost_through(
    double (*fn)(const double*, const double*, const double*, const double*), bool inline_cost,
    const double* p0, const double* p1, const double* p2, const double* p3) {
  return inline_cost ? cost_inline(p0, p1, p2, p3) : fn(p0, p1, p2, p3);
}

// The lengths of the face normals n1..n4 of WcnTerms.
struct FaceLengths {
  double l1, l2, l3, l4;
};

inline FaceLengths face_lengths(const WcnTerms& t) {
  return {norm(t.n1), norm(t.n2), norm(t.n3), norm(t.n4)};
}

// r_c / (3 r_i) for J > 0: circumcenter - p0 = (|a1|^2 n1 + |a2|^2 n2 + |a3|^2 n3) / (2 J) and
// r_i = J / sum |n_f|.
inline double aspect_ratio_from(const WcnTerms& t, const FaceLengths& l) {
  const Vec3 m =
      scaled(t.n1, dot(t.a1, t.a1)) + scaled(t.n2, dot(t.a2, t.a2)) + scaled(t.n3, dot(t.a3, t.a3));
  return norm(m) * (l.l1 + l.l2 + l.l3 + l.l4) / (6.0 * t.J * t.J);
}

}  // namespace tetmesh::quality::detail
