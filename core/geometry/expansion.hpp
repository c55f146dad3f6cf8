// Exact floating-point expansion arithmetic (Shewchuk, "Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", 1997) and an exact orient3d built on it.
//
// An expansion is an array of doubles, ordered by increasing magnitude, whose exact sum is
// the value it stands for; its components do not overlap (strongly nonoverlapping under
// round-to-nearest-even), so its sign is the sign of its last (largest) component. Every
// routine here drops zero components, so an expansion of length 0 is exactly zero.
//
// Exactness needs every rounding error of a sum or product to be representable: no
// overflow and no loss below 2^-1074. orient3d_expansion checks a range that guarantees it
// (kExactMin..kExactMax below) and refers everything else to its caller.
#pragma once

namespace tetmesh::geometry {

// The coordinates orient3d_expansion is exact for: 0, or kExactMin <= |x| <= kExactMax.
// Why these bounds: a double of magnitude >= 2^-300 is a multiple of 2^-352, so every
// difference, every difference's rounding error and every partial product of the 3x3
// determinant is a multiple of 2^-1056, above the smallest subnormal 2^-1074 (nothing
// underflows inexactly). With |x| <= 2^300 every intermediate value stays below
// 48 * (2^301)^3 < 2^910, far from overflow.
constexpr double kExactMin = 0x1p-300;
constexpr double kExactMax = 0x1p300;

// Sign (-1, 0, +1) of det(b-a, c-a, d-a), exact, or 2 when a coordinate is outside the
// exact range (not finite, too large, or too small and non-zero). Stages, cheapest first:
// four points sharing their x, y or z (0 for any finite input); differences and all
// products exact in plain doubles; a 24-component expansion when the differences are
// exact; expansions of the two-component differences otherwise.
int orient3d_expansion(const double* a, const double* b, const double* c, const double* d);

namespace expansion {

// x + y == a + b exactly, x = fl(a + b).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  const double a_virtual = x - b_virtual;
  y = (a - a_virtual) + (b - b_virtual);
}

// x + y == a - b exactly, x = fl(a - b).
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double b_virtual = a - x;
  const double a_virtual = x + b_virtual;
  y = (a - a_virtual) + (b_virtual - b);
}

// x + y == a * b exactly, x = fl(a * b), when the error is representable (no underflow).
void two_product(double a, double b, double& x, double& y);

// Sum of the expansions e (length ne) and f (length nf) into h (room for ne + nf);
// returns the length of h. h may not alias e or f.
int sum(int ne, const double* e, int nf, const double* f, double* h);

// e * b into h (room for 2 * ne); returns the length of h. h may not alias e.
int scale(int ne, const double* e, double b, double* h);

// e * f into h (room for 2 * ne * nf); `scratch` needs room for 4 * ne * nf doubles.
int product(int ne, const double* e, int nf, const double* f, double* h, double* scratch);

// Sign of an expansion (its largest component's sign; 0 for the empty expansion).
inline int sign(int n, const double* e) {
  if (n == 0) return 0;
  return e[n - 1] > 0 ? 1 : (e[n - 1] < 0 ? -1 : 0);
}

}  // namespace expansion
}  // namespace tetmesh::geometry
