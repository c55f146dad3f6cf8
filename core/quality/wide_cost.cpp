// The four-lane cost kernel of wide_cost.hpp. Only four_costs_lanes is compiled for AVX2 (a
// target attribute, not a file-wide -mavx2: inline functions of shared headers emitted here
// must stay generic, or the linker could keep an AVX2 copy for the whole program). It calls
// nothing but intrinsics and, for the rare lanes, the generic quality::cost().
#include "quality/wide_cost.hpp"

#include "quality/kernels.hpp"
#include "quality/quality.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace tetmesh::quality {

void four_costs_scalar(const double* const points[16], double costs[4]) {
  for (int k = 0; k < 4; ++k)
    costs[k] = cost(points[4 * k], points[4 * k + 1], points[4 * k + 2], points[4 * k + 3]);
}

void four_gradients_scalar(const double* const points[16], const int nodes[4], double costs[4],
                           double gradients[12], double inradii[4]) {
  for (int k = 0; k < 4; ++k)
    costs[k] = cost_gradient_at(points[4 * k], points[4 * k + 1], points[4 * k + 2],
                                points[4 * k + 3], nodes[k], gradients + 3 * k, inradii[k]);
}

#if defined(__x86_64__)

namespace {

typedef double Lanes __attribute__((vector_size(32)));

// One coordinate of one point of the four tets.
[[gnu::target("avx2"), gnu::always_inline]] inline Lanes gather(const double* const points[16],
                                                                int point, int coordinate) {
  return Lanes{points[point][coordinate], points[4 + point][coordinate],
               points[8 + point][coordinate], points[12 + point][coordinate]};
}

// detail::WcnTerms of four tets, lane by lane.
struct LaneTerms {
  Lanes a1x, a1y, a1z, a2x, a2y, a2z, a3x, a3y, a3z;
  Lanes n1x, n1y, n1z, n2x, n2y, n2z, n3x, n3y, n3z, n4x, n4y, n4z;
  Lanes J, f, g;
  Lanes g1, g2, g3, g4;  // |n_f|^2, the terms of g
  int ordinary;          // bit k: tet k's f lies in (2^-290, 2^296), no scaling needed
};

// detail::fill_wcn_terms lane by lane, in its operations' order (the comments name the scalar
// terms).
[[gnu::target("avx2"), gnu::always_inline]] inline LaneTerms lane_terms(
    const double* const points[16]) {
  LaneTerms t;
  const Lanes ox = gather(points, 0, 0), oy = gather(points, 0, 1), oz = gather(points, 0, 2);
  // a_i = p_i - p0
  t.a1x = gather(points, 1, 0) - ox, t.a1y = gather(points, 1, 1) - oy;
  t.a1z = gather(points, 1, 2) - oz;
  t.a2x = gather(points, 2, 0) - ox, t.a2y = gather(points, 2, 1) - oy;
  t.a2z = gather(points, 2, 2) - oz;
  t.a3x = gather(points, 3, 0) - ox, t.a3y = gather(points, 3, 1) - oy;
  t.a3z = gather(points, 3, 2) - oz;
  const Lanes &a1x = t.a1x, &a1y = t.a1y, &a1z = t.a1z, &a2x = t.a2x, &a2y = t.a2y, &a2z = t.a2z,
              &a3x = t.a3x, &a3y = t.a3y, &a3z = t.a3z;
  // b = a2 - a1, c = a3 - a1
  const Lanes bx = a2x - a1x, by = a2y - a1y, bz = a2z - a1z;
  const Lanes cx = a3x - a1x, cy = a3y - a1y, cz = a3z - a1z;
  // n1 = a2 x a3, n2 = a3 x a1, n3 = a1 x a2, n4 = b x c
  t.n1x = a2y * a3z - a2z * a3y, t.n1y = a2z * a3x - a2x * a3z, t.n1z = a2x * a3y - a2y * a3x;
  t.n2x = a3y * a1z - a3z * a1y, t.n2y = a3z * a1x - a3x * a1z, t.n2z = a3x * a1y - a3y * a1x;
  t.n3x = a1y * a2z - a1z * a2y, t.n3y = a1z * a2x - a1x * a2z, t.n3z = a1x * a2y - a1y * a2x;
  t.n4x = by * cz - bz * cy, t.n4y = bz * cx - bx * cz, t.n4z = bx * cy - by * cx;
  // J = dot(a1, n1)
  t.J = a1x * t.n1x + a1y * t.n1y + a1z * t.n1z;
  // f = 1.5 (a1.a1 + a2.a2 + a3.a3) - (a1.a2 + a1.a3 + a2.a3)
  const Lanes d11 = a1x * a1x + a1y * a1y + a1z * a1z;
  const Lanes d22 = a2x * a2x + a2y * a2y + a2z * a2z;
  const Lanes d33 = a3x * a3x + a3y * a3y + a3z * a3z;
  const Lanes d12 = a1x * a2x + a1y * a2y + a1z * a2z;
  const Lanes d13 = a1x * a3x + a1y * a3y + a1z * a3z;
  const Lanes d23 = a2x * a3x + a2y * a3y + a2z * a3z;
  t.f = 1.5 * (d11 + d22 + d33) - (d12 + d13 + d23);
  // g = |n1|^2 + |n2|^2 + |n3|^2 + |n4|^2
  t.g1 = t.n1x * t.n1x + t.n1y * t.n1y + t.n1z * t.n1z;
  t.g2 = t.n2x * t.n2x + t.n2y * t.n2y + t.n2z * t.n2z;
  t.g3 = t.n3x * t.n3x + t.n3y * t.n3y + t.n3z * t.n3z;
  t.g4 = t.n4x * t.n4x + t.n4y * t.n4y + t.n4z * t.n4z;
  t.g = t.g1 + t.g2 + t.g3 + t.g4;
  // detail::wcn_terms' test for the unscaled terms (NaN fails it).
  const auto in_range = (t.f > 0x1p-290) & (t.f < 0x1p296);
  t.ordinary = _mm256_movemask_pd((__m256d)in_range);
  return t;
}

[[gnu::target("avx2"), gnu::always_inline]] inline Lanes lane_sqrt(Lanes x) {
  return (Lanes)_mm256_sqrt_pd((__m256d)x);
}

// detail::cost_from_terms lane by lane. Lanes that need the scaled terms (huge, tiny, NaN or
// infinite edges) are recomputed by quality::cost(), which takes that path.
[[gnu::target("avx2")]] void four_costs_lanes(const double* const points[16], double costs[4]) {
  const LaneTerms t = lane_terms(points);
  // J > 0: 1 - (3 sqrt(2) J) sqrt(1 / (f g)) (inverse_wcn). Otherwise inverted_cost: with f in
  // range f > 0, so 1 - J (u sqrt(u)), u = 3 / f. Both are computed, the sign selects.
  const Lanes ones = {1.0, 1.0, 1.0, 1.0};
  const Lanes positive = 1.0 - detail::k3Sqrt2 * t.J * lane_sqrt(ones / (t.f * t.g));
  const Lanes u = 3.0 / t.f;
  const Lanes inverted = 1.0 - t.J * (u * lane_sqrt(u));
  const Lanes cost_lanes = t.J > 0 ? positive : inverted;
  _mm256_storeu_pd(costs, (__m256d)cost_lanes);
  if (t.ordinary == 0xf) return;
  for (int k = 0; k < 4; ++k)
    if (!(t.ordinary >> k & 1))
      costs[k] = cost(points[4 * k], points[4 * k + 1], points[4 * k + 2], points[4 * k + 3]);
}

// Vec3 cross(a, b) and a - b on lanes, as in common/geometry.hpp.
struct LaneVec {
  Lanes x, y, z;
};
[[gnu::target("avx2"), gnu::always_inline]] inline LaneVec cross(const LaneVec& a,
                                                                 const LaneVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::target("avx2"), gnu::always_inline]] inline LaneVec operator-(const LaneVec& a,
                                                                     const LaneVec& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[gnu::target("avx2"), gnu::always_inline]] inline LaneVec operator+(const LaneVec& a,
                                                                     const LaneVec& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}

typedef long long LaneMask __attribute__((vector_size(32)));

// GradientParts::at(k) = n kj + df kf (+ dg kg where J > 0), df = 4 a - sum. (A function, not
// a lambda: a lambda would not inherit the target attribute.)
[[gnu::target("avx2"), gnu::always_inline]] inline LaneVec point_gradient(
    const LaneVec& a, const LaneVec& n, const LaneVec& sum, Lanes kj, Lanes kf, Lanes kg,
    LaneMask positive, const LaneVec& dg) {
  const LaneVec df = {4.0 * a.x - sum.x, 4.0 * a.y - sum.y, 4.0 * a.z - sum.z};
  const LaneVec base = {n.x * kj + df.x * kf, n.y * kj + df.y * kf, n.z * kj + df.z * kf};
  return {positive ? base.x + dg.x * kg : base.x, positive ? base.y + dg.y * kg : base.y,
          positive ? base.z + dg.z * kg : base.z};
}

// quality.cpp's inscribed_radius_of, GradientParts and cost_gradient_at_node_of lane by lane,
// in their operations' order; the rare lanes by quality::cost_gradient_at().
[[gnu::target("avx2")]] void four_gradients_lanes(const double* const points[16],
                                                  const int nodes[4], double costs[4],
                                                  double gradients[12], double inradii[4]) {
  const LaneTerms t = lane_terms(points);
  // inscribed_radius_of: |J| / (sum of |n_f|), 0 unless that sum is > 0; |n_f| = sqrt(g_f).
  const Lanes area_sum = lane_sqrt(t.g1) + lane_sqrt(t.g2) + lane_sqrt(t.g3) + lane_sqrt(t.g4);
  const Lanes zeros = {0.0, 0.0, 0.0, 0.0}, ones = {1.0, 1.0, 1.0, 1.0};
  const Lanes abs_J = (Lanes)_mm256_andnot_pd(_mm256_set1_pd(-0.0), (__m256d)t.J);
  _mm256_storeu_pd(inradii, (__m256d)(area_sum > 0 ? abs_J / area_sum : zeros));
  // GradientParts, inverted (f > 0 in range): kj = -q, kf = 1.5 J q / f, value = 1 - J q.
  const Lanes u = 3.0 / t.f;
  const Lanes q = u * lane_sqrt(u);
  // Positive: kj = -3 sqrt(2) r, kf = h g / (f g), kg = h f / (f g), value = 1 - h.
  const Lanes inv_fg = ones / (t.f * t.g);
  const Lanes r = lane_sqrt(inv_fg);
  const Lanes h = detail::k3Sqrt2 * t.J * r;
  const LaneMask positive = t.J > 0;
  const Lanes kj = positive ? -detail::k3Sqrt2 * r : -q;
  const Lanes kf = positive ? 0.5 * h * t.g * inv_fg : 1.5 * t.J * q / t.f;
  const Lanes kg = h * t.f * inv_fg;
  _mm256_storeu_pd(costs, (__m256d)(positive ? 1.0 - h : 1.0 - t.J * q));
  const LaneVec a1 = {t.a1x, t.a1y, t.a1z}, a2 = {t.a2x, t.a2y, t.a2z}, a3 = {t.a3x, t.a3y, t.a3z};
  const LaneVec n1 = {t.n1x, t.n1y, t.n1z}, n2 = {t.n2x, t.n2y, t.n2z}, n3 = {t.n3x, t.n3y, t.n3z},
                n4 = {t.n4x, t.n4y, t.n4z};
  const LaneVec sum = a1 + a2 + a3;
  const LaneVec at1 = point_gradient(a1, n1, sum, kj, kf, kg, positive,
                                     cross(n2, a3) - cross(n3, a2) + cross(n4, a3 - a2));
  const LaneVec at2 = point_gradient(a2, n2, sum, kj, kf, kg, positive,
                                     cross(n3, a1) - cross(n1, a3) - cross(n4, a3 - a1));
  const LaneVec at3 = point_gradient(a3, n3, sum, kj, kf, kg, positive,
                                     cross(n1, a2) - cross(n2, a1) + cross(n4, a2 - a1));
  // Point 0: scaled(at1 + at2 + at3, -1.0).
  const LaneVec s = at1 + at2 + at3;
  const LaneVec at0 = {s.x * -1.0, s.y * -1.0, s.z * -1.0};
  double lanes[4][3][4];
  const LaneVec* by_node[4] = {&at0, &at1, &at2, &at3};
  for (int i = 0; i < 4; ++i) {
    _mm256_storeu_pd(lanes[i][0], (__m256d)by_node[i]->x);
    _mm256_storeu_pd(lanes[i][1], (__m256d)by_node[i]->y);
    _mm256_storeu_pd(lanes[i][2], (__m256d)by_node[i]->z);
  }
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) gradients[3 * k + c] = lanes[nodes[k]][c][k];
  if (t.ordinary == 0xf) return;
  for (int k = 0; k < 4; ++k)
    if (!(t.ordinary >> k & 1))
      costs[k] = cost_gradient_at(points[4 * k], points[4 * k + 1], points[4 * k + 2],
                                  points[4 * k + 3], nodes[k], gradients + 3 * k, inradii[k]);
}

bool has_avx2() {
  __builtin_cpu_init();  // idempotent; needed only if called before constructors ran
  return __builtin_cpu_supports("avx2");
}

}  // namespace

FourCostsFn four_costs_avx2() { return has_avx2() ? &four_costs_lanes : nullptr; }

FourGradientsFn four_gradients_avx2() { return has_avx2() ? &four_gradients_lanes : nullptr; }

#else

FourCostsFn four_costs_avx2() { return nullptr; }

FourGradientsFn four_gradients_avx2() { return nullptr; }

#endif

}  // namespace tetmesh::quality
