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

#if defined(__x86_64__)

namespace {

typedef double Lanes __attribute__((vector_size(32)));

// One coordinate of one point of the four tets.
[[gnu::target("avx2"), gnu::always_inline]] inline Lanes gather(const double* const points[16],
                                                                int point, int coordinate) {
  return Lanes{points[point][coordinate], points[4 + point][coordinate],
               points[8 + point][coordinate], points[12 + point][coordinate]};
}

// detail::fill_wcn_terms and detail::cost_from_terms lane by lane, in their operations' order
// (the comments name the scalar terms). Lanes whose f is outside (2^-290, 2^296) (huge, tiny,
// NaN or infinite edges) are recomputed by quality::cost(), which takes the scaled path there.
[[gnu::target("avx2")]] void four_costs_lanes(const double* const points[16], double costs[4]) {
  const Lanes ox = gather(points, 0, 0), oy = gather(points, 0, 1), oz = gather(points, 0, 2);
  // a_i = p_i - p0
  const Lanes a1x = gather(points, 1, 0) - ox, a1y = gather(points, 1, 1) - oy,
              a1z = gather(points, 1, 2) - oz;
  const Lanes a2x = gather(points, 2, 0) - ox, a2y = gather(points, 2, 1) - oy,
              a2z = gather(points, 2, 2) - oz;
  const Lanes a3x = gather(points, 3, 0) - ox, a3y = gather(points, 3, 1) - oy,
              a3z = gather(points, 3, 2) - oz;
  // b = a2 - a1, c = a3 - a1
  const Lanes bx = a2x - a1x, by = a2y - a1y, bz = a2z - a1z;
  const Lanes cx = a3x - a1x, cy = a3y - a1y, cz = a3z - a1z;
  // n1 = a2 x a3, n2 = a3 x a1, n3 = a1 x a2, n4 = b x c
  const Lanes n1x = a2y * a3z - a2z * a3y, n1y = a2z * a3x - a2x * a3z, n1z = a2x * a3y - a2y * a3x;
  const Lanes n2x = a3y * a1z - a3z * a1y, n2y = a3z * a1x - a3x * a1z, n2z = a3x * a1y - a3y * a1x;
  const Lanes n3x = a1y * a2z - a1z * a2y, n3y = a1z * a2x - a1x * a2z, n3z = a1x * a2y - a1y * a2x;
  const Lanes n4x = by * cz - bz * cy, n4y = bz * cx - bx * cz, n4z = bx * cy - by * cx;
  // J = dot(a1, n1)
  const Lanes J = a1x * n1x + a1y * n1y + a1z * n1z;
  // f = 1.5 (a1.a1 + a2.a2 + a3.a3) - (a1.a2 + a1.a3 + a2.a3)
  const Lanes d11 = a1x * a1x + a1y * a1y + a1z * a1z;
  const Lanes d22 = a2x * a2x + a2y * a2y + a2z * a2z;
  const Lanes d33 = a3x * a3x + a3y * a3y + a3z * a3z;
  const Lanes d12 = a1x * a2x + a1y * a2y + a1z * a2z;
  const Lanes d13 = a1x * a3x + a1y * a3y + a1z * a3z;
  const Lanes d23 = a2x * a3x + a2y * a3y + a2z * a3z;
  const Lanes f = 1.5 * (d11 + d22 + d33) - (d12 + d13 + d23);
  // g = |n1|^2 + |n2|^2 + |n3|^2 + |n4|^2
  const Lanes g1 = n1x * n1x + n1y * n1y + n1z * n1z;
  const Lanes g2 = n2x * n2x + n2y * n2y + n2z * n2z;
  const Lanes g3 = n3x * n3x + n3y * n3y + n3z * n3z;
  const Lanes g4 = n4x * n4x + n4y * n4y + n4z * n4z;
  const Lanes g = g1 + g2 + g3 + g4;
  // J > 0: 1 - (3 sqrt(2) J) sqrt(1 / (f g)) (inverse_wcn). Otherwise inverted_cost: with f in
  // range f > 0, so 1 - J (u sqrt(u)), u = 3 / f. Both are computed, the sign selects.
  const Lanes ones = {1.0, 1.0, 1.0, 1.0};
  const Lanes inverse_sqrt_fg = (Lanes)_mm256_sqrt_pd((__m256d)(ones / (f * g)));
  const Lanes positive = 1.0 - detail::k3Sqrt2 * J * inverse_sqrt_fg;
  const Lanes u = 3.0 / f;
  const Lanes inverted = 1.0 - J * (u * (Lanes)_mm256_sqrt_pd((__m256d)u));
  const Lanes cost_lanes = J > 0 ? positive : inverted;
  _mm256_storeu_pd(costs, (__m256d)cost_lanes);
  const auto in_range = (f > 0x1p-290) & (f < 0x1p296);
  const int ordinary = _mm256_movemask_pd((__m256d)in_range);
  if (ordinary == 0xf) return;
  for (int k = 0; k < 4; ++k)
    if (!(ordinary >> k & 1))
      costs[k] = cost(points[4 * k], points[4 * k + 1], points[4 * k + 2], points[4 * k + 3]);
}

}  // namespace

FourCostsFn four_costs_avx2() {
  __builtin_cpu_init();  // idempotent; needed only if called before constructors ran
  return __builtin_cpu_supports("avx2") ? &four_costs_lanes : nullptr;
}

#else

FourCostsFn four_costs_avx2() { return nullptr; }

#endif

}  // namespace tetmesh::quality
