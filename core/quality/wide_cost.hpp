// quality::cost() and quality::cost_gradient_at() of four tets at once. On x86-64 CPUs with AVX2
// the four are evaluated in the lanes of one 256-bit vector; each lane does the scalar formula's
// IEEE operations in its order (+, -, *, /, sqrt are correctly rounded at any width, and no fused
// multiply-add is used), so every cost is quality::cost()'s bit for bit. The library is built for
// generic x86-64: the AVX2 code sits in one translation unit behind a target attribute and is
// chosen at run time.
#pragma once

namespace tetmesh::quality {

// points[4 * k + i] is point i of tet k (k, i = 0..3); costs[k] = cost() of tet k.
using FourCostsFn = void (*)(const double* const points[16], double costs[4]);

// cost() of the four tets, one after the other: the reference, and the path without AVX2.
void four_costs_scalar(const double* const points[16], double costs[4]);

// The AVX2 kernel if this CPU (and its OS) supports AVX2, else null.
FourCostsFn four_costs_avx2();

// four_costs_avx2() where available, else four_costs_scalar.
inline FourCostsFn four_costs_kernel() {
  const FourCostsFn wide = four_costs_avx2();
  return wide ? wide : &four_costs_scalar;
}

// cost_gradient_at() of the four tets: costs[k], gradients[3 k .. 3 k + 2] (at point nodes[k] of
// tet k) and inradii[k], bit for bit.
using FourGradientsFn = void (*)(const double* const points[16], const int nodes[4],
                                 double costs[4], double gradients[12], double inradii[4]);

// cost_gradient_at() of the four tets, one after the other.
void four_gradients_scalar(const double* const points[16], const int nodes[4], double costs[4],
                           double gradients[12], double inradii[4]);

// The AVX2 kernel if this CPU (and its OS) supports AVX2, else null.
FourGradientsFn four_gradients_avx2();

}  // namespace tetmesh::quality
