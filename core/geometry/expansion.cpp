// Expansion arithmetic after Shewchuk (1997): the merge-then-sum expansion sum (his
// Fast-Expansion-Sum), the scale by one double (Scale-Expansion), both with zero elimination,
// and two_product through a fused multiply-add (the error of a*b is fma(a, b, -fl(a*b)),
// exact when nothing underflows; Dekker's splitting instead measured the same speed).
// Compiled with -ffp-contract=off: a contracted a*b+c would break the error-free
// transformations.
#include "geometry/expansion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace tetmesh::geometry {
namespace expansion {
namespace {

// x + y == a + b exactly when |a| >= |b| (or a == 0).
inline void fast_two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  y = b - b_virtual;
}

// The 2x2 minor p*q - r*s of doubles as an expansion (at most 4 components) in h.
int minor2(double p, double q, double r, double s, double* h) {
  double pq[2], rs[2];
  two_product(p, q, pq[1], pq[0]);
  two_product(r, s, rs[1], rs[0]);
  rs[0] = -rs[0];
  rs[1] = -rs[1];
  // Drop a zero low part (the product was exact) so the inputs of sum have no zeros.
  const int npq = pq[0] == 0 ? 1 : 2;
  const int nrs = rs[0] == 0 ? 1 : 2;
  return sum(npq, pq + 2 - npq, nrs, rs + 2 - nrs, h);
}

void negate(int n, double* e) {
  for (int i = 0; i < n; ++i) e[i] = -e[i];
}

}  // namespace

void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

int sum(int ne, const double* e, int nf, const double* f, double* h) {
  if (ne == 0) {
    std::copy(f, f + nf, h);
    return nf;
  }
  if (nf == 0) {
    std::copy(e, e + ne, h);
    return ne;
  }
  // Merge by magnitude, then one pass of two_sums carrying the running total q; every
  // rounding error left behind is a component of the result (Shewchuk, Theorem 13).
  int i = 0, j = 0, n = 0;
  const auto next = [&]() {
    if (j == nf || (i < ne && std::fabs(e[i]) < std::fabs(f[j]))) return e[i++];
    return f[j++];
  };
  double q = next();
  while (i < ne || j < nf) {
    const double g = next();
    double x, y;
    two_sum(q, g, x, y);
    if (y != 0) h[n++] = y;
    q = x;
  }
  if (q != 0) h[n++] = q;
  return n;
}

int scale(int ne, const double* e, double b, double* h) {
  if (ne == 0 || b == 0) return 0;
  int n = 0;
  double q, low;
  two_product(e[0], b, q, low);
  if (low != 0) h[n++] = low;
  for (int i = 1; i < ne; ++i) {
    double product_high, product_low, s, y;
    two_product(e[i], b, product_high, product_low);
    two_sum(q, product_low, s, y);
    if (y != 0) h[n++] = y;
    fast_two_sum(product_high, s, q, y);
    if (y != 0) h[n++] = y;
  }
  if (q != 0) h[n++] = q;
  return n;
}

int product(int ne, const double* e, int nf, const double* f, double* h, double* scratch) {
  if (ne == 0 || nf == 0) return 0;
  // Accumulate e * f[k] over k, alternating between two buffers (h and scratch) so that no
  // sum writes over its own input; scratch's last 2 * ne doubles hold one scaled term.
  double* term = scratch + 2 * ne * nf;
  double* acc = h;
  double* other = scratch;
  int n = scale(ne, e, f[0], acc);
  for (int k = 1; k < nf; ++k) {
    const int nt = scale(ne, e, f[k], term);
    n = sum(n, acc, nt, term, other);
    std::swap(acc, other);
  }
  if (acc != h) std::copy(acc, acc + n, h);
  return n;
}

}  // namespace expansion

namespace {

// Every coordinate 0 or of magnitude in [kExactMin, kExactMax] (not NaN, not infinite),
// tested on the biased exponent field: 1023 - 300 <= e <= 1023 + 300, or all bits zero
// but the sign. Branch-free: this runs on every call that reaches the expansions.
bool in_exact_range(const double* a, const double* b, const double* c, const double* d) {
  static_assert(kExactMin == 0x1p-300 && kExactMax == 0x1p300, "the exponents below");
  const double* points[4] = {a, b, c, d};
  bool inside = true;
  for (const double* p : points) {
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits;
      std::memcpy(&bits, &p[k], sizeof bits);
      const std::uint64_t exponent = bits >> 52 & 0x7ff;
      // 2^300 itself (exponent 1323, zero significand) is inside; above it is not.
      const bool normal_inside = exponent - 723 < 600 || (exponent == 1323 && (bits << 12) == 0);
      inside &= normal_inside | ((bits << 1) == 0);
    }
  }
  return inside;
}

// Heads and tails of p - pivot, q - pivot, r - pivot; true when every tail is 0.
bool differences(const double* pivot, const double* p, const double* q, const double* r,
                 double (&head)[3][3], double (&tail)[3][3]) {
  const double* rows[3] = {p, q, r};
  bool exact = true;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      expansion::two_diff(rows[i][k], pivot[k], head[i][k], tail[i][k]);
      exact &= tail[i][k] == 0;
    }
  }
  return exact;
}

// Number of significant bits of x (from its highest to its lowest set bit; 0 for 0).
inline int significant_bits(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  std::uint64_t significand = bits & ((std::uint64_t{1} << 52) - 1);
  if ((bits >> 52 & 0x7ff) != 0) significand |= std::uint64_t{1} << 52;  // normal numbers
  if (significand == 0) return 0;
  return 64 - __builtin_clzll(significand) - __builtin_ctzll(significand);
}

// fl(p * q) == p * q when the significands' bits fit in 53 together (a sufficient test, no
// rounding error computed; the exact range rules out underflow).
inline bool product_is_exact(int p_bits, int q_bits) { return p_bits + q_bits <= 53; }

// p*q + r*s in plain doubles into out; true when no operation rounded.
inline bool exact_two_products_sum(double p, int p_bits, double q, int q_bits, double r, int r_bits,
                                   double s, int s_bits, double& out) {
  if (!product_is_exact(p_bits, q_bits) || !product_is_exact(r_bits, s_bits)) return false;
  double error;
  expansion::two_sum(p * q, r * s, out, error);
  return error == 0;
}

// det(u, v, w) in plain doubles into det; true when no operation rounded (so det is exact).
// Cheap when it succeeds, as it does for exactly coplanar points with short coordinates.
bool plain_determinant_is_exact(const double* u, const double* v, const double* w, double& det) {
  int ub[3], vb[3], wb[3];
  for (int k = 0; k < 3; ++k) {
    ub[k] = significant_bits(u[k]);
    vb[k] = significant_bits(v[k]);
    wb[k] = significant_bits(w[k]);
  }
  double m0 = 0, m1 = 0, m2 = 0;
  // A zero multiplier makes its minor irrelevant.
  if (ub[2] != 0 &&
      !exact_two_products_sum(v[0], vb[0], w[1], wb[1], -w[0], wb[0], v[1], vb[1], m0))
    return false;
  if (vb[2] != 0 &&
      !exact_two_products_sum(w[0], wb[0], u[1], ub[1], -u[0], ub[0], w[1], wb[1], m1))
    return false;
  if (wb[2] != 0 &&
      !exact_two_products_sum(u[0], ub[0], v[1], vb[1], -v[0], vb[0], u[1], ub[1], m2))
    return false;
  double t01, error;
  if (!exact_two_products_sum(u[2], ub[2], m0, significant_bits(m0), v[2], vb[2], m1,
                              significant_bits(m1), t01))
    return false;
  if (!product_is_exact(wb[2], significant_bits(m2))) return false;
  expansion::two_sum(t01, w[2] * m2, det, error);
  return error == 0;
}

// det(u, v, w) of 3-vectors of doubles, exact, as an expansion in h (room for 24).
int det3_of_doubles(const double* u, const double* v, const double* w, double* h) {
  using expansion::scale;
  using expansion::sum;
  double m[4], t0[8], t1[8], t2[8], s01[16];
  const int n0 = u[2] == 0 ? 0 : scale(expansion::minor2(v[0], w[1], w[0], v[1], m), m, u[2], t0);
  const int n1 = v[2] == 0 ? 0 : scale(expansion::minor2(w[0], u[1], u[0], w[1], m), m, v[2], t1);
  const int n2 = w[2] == 0 ? 0 : scale(expansion::minor2(u[0], v[1], v[0], u[1], m), m, w[2], t2);
  const int n01 = sum(n0, t0, n1, t1, s01);
  return sum(n01, s01, n2, t2, h);
}

// An entry of a difference vector: head + tail, the tail first, zeros dropped.
struct Entry {
  double part[2];
  int n;
  const double* data() const { return part + 2 - n; }
};

Entry make_entry(double head, double tail) {
  Entry e{{tail, head}, 0};
  e.n = head == 0 ? 0 : (tail == 0 ? 1 : 2);
  return e;
}

// p*q - r*s of two-component entries, as an expansion in h (room for 16).
int minor_of_entries(const Entry& p, const Entry& q, const Entry& r, const Entry& s, double* h) {
  double pq[8], rs[8], scratch[16];
  const int npq = expansion::product(p.n, p.data(), q.n, q.data(), pq, scratch);
  const int nrs = expansion::product(r.n, r.data(), s.n, s.data(), rs, scratch);
  expansion::negate(nrs, rs);
  return expansion::sum(npq, pq, nrs, rs, h);
}

// det(u, v, w) of two-component entries, exact, as an expansion in h (room for 192).
int det3_of_entries(const Entry* u, const Entry* v, const Entry* w, double* h) {
  double m[16], t0[64], t1[64], t2[64], s01[128], scratch[128];
  // A zero multiplier makes its minor irrelevant.
  const int n0 = u[2].n == 0 ? 0
                             : expansion::product(minor_of_entries(v[0], w[1], w[0], v[1], m), m,
                                                  u[2].n, u[2].data(), t0, scratch);
  const int n1 = v[2].n == 0 ? 0
                             : expansion::product(minor_of_entries(w[0], u[1], u[0], w[1], m), m,
                                                  v[2].n, v[2].data(), t1, scratch);
  const int n2 = w[2].n == 0 ? 0
                             : expansion::product(minor_of_entries(u[0], v[1], v[0], u[1], m), m,
                                                  w[2].n, w[2].data(), t2, scratch);
  const int n01 = expansion::sum(n0, t0, n1, t1, s01);
  return expansion::sum(n01, s01, n2, t2, h);
}

// The rarer exact stages, out of line so that the common ones stay small (no spills).
__attribute__((noinline)) int sign_of_exact_differences(const double (&head)[3][3]) {
  double det[24];
  const int n = det3_of_doubles(head[0], head[1], head[2], det);
  return expansion::sign(n, det);
}

__attribute__((noinline)) int sign_of_inexact_differences(const double (&head)[3][3],
                                                          const double (&tail)[3][3]) {
  Entry entries[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) entries[r][k] = make_entry(head[r][k], tail[r][k]);
  }
  double det[192];
  const int n = det3_of_entries(entries[0], entries[1], entries[2], det);
  return expansion::sign(n, det);
}

bool all_finite(const double* a, const double* b, const double* c, const double* d) {
  bool finite = true;
  for (int k = 0; k < 3; ++k) {
    finite = finite && std::isfinite(a[k]) && std::isfinite(b[k]) && std::isfinite(c[k]) &&
             std::isfinite(d[k]);
  }
  return finite;
}

}  // namespace

int orient3d_expansion(const double* a, const double* b, const double* c, const double* d) {
  // All four points on a plane x, y or z = const (common on CAD surfaces): exactly 0 for
  // any finite input.
  for (int k = 0; k < 3; ++k) {
    if (a[k] == d[k] && b[k] == d[k] && c[k] == d[k]) return all_finite(a, b, c, d) ? 0 : 2;
  }
  if (!in_exact_range(a, b, c, d)) return 2;
  // det(b-a, c-a, d-a) = -det(a-d, b-d, c-d). Each difference is head + tail exactly.
  double head[3][3], tail[3][3];
  if (!differences(d, a, b, c, head, tail)) return -sign_of_inexact_differences(head, tail);
  // The common case on the exact path (nearby points: Sterbenz's lemma makes their
  // differences exact). Often every product and sum of the determinant is exact in plain
  // doubles too (exactly coplanar points with short coordinates); then the plain determinant
  // is the exact one. Else an expansion of at most 24 components.
  double plain = 0;
  if (plain_determinant_is_exact(head[0], head[1], head[2], plain)) {
    return plain > 0 ? -1 : (plain < 0 ? 1 : 0);
  }
  return -sign_of_exact_differences(head);
}

}  // namespace tetmesh::geometry
