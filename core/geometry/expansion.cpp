// Expansion arithmetic after Shewchuk (1997): the merge-then-sum expansion sum (his
// Fast-Expansion-Sum), the scale by one double (Scale-Expansion), both with zero elimination,
// and two_product through a fused multiply-add (the error of a*b is fma(a, b, -fl(a*b)),
// exact when nothing underflows). Compiled with -ffp-contract=off: a contracted a*b+c would
// break the error-free transformations.
#include "geometry/expansion.hpp"

#include <algorithm>
#include <cmath>

namespace tetmesh::geometry {
namespace expansion {
namespace {

// x + y == a + b exactly when |a| >= |b| (or a == 0).
inline void fast_two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  y = b - b_virtual;
}

inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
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

bool in_exact_range(const double* p) {
  for (int k = 0; k < 3; ++k) {
    const double m = std::fabs(p[k]);
    // NaN fails both comparisons that admit a value.
    if (!(m <= kExactMax)) return false;
    if (m < kExactMin && m != 0) return false;
  }
  return true;
}

// det(u, v, w) of 3-vectors of doubles, exact, as an expansion in h (room for 24).
int det3_of_doubles(const double* u, const double* v, const double* w, double* h) {
  using expansion::scale;
  using expansion::sum;
  double m[4], t0[8], t1[8], t2[8], s01[16];
  const int n0 = scale(expansion::minor2(v[0], w[1], w[0], v[1], m), m, u[2], t0);
  const int n1 = scale(expansion::minor2(w[0], u[1], u[0], w[1], m), m, v[2], t1);
  const int n2 = scale(expansion::minor2(u[0], v[1], v[0], u[1], m), m, w[2], t2);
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
  const int n0 = expansion::product(minor_of_entries(v[0], w[1], w[0], v[1], m), m, u[2].n,
                                    u[2].data(), t0, scratch);
  const int n1 = expansion::product(minor_of_entries(w[0], u[1], u[0], w[1], m), m, v[2].n,
                                    v[2].data(), t1, scratch);
  const int n2 = expansion::product(minor_of_entries(u[0], v[1], v[0], u[1], m), m, w[2].n,
                                    w[2].data(), t2, scratch);
  const int n01 = expansion::sum(n0, t0, n1, t1, s01);
  return expansion::sum(n01, s01, n2, t2, h);
}

}  // namespace

int orient3d_expansion(const double* a, const double* b, const double* c, const double* d) {
  if (!in_exact_range(a) || !in_exact_range(b) || !in_exact_range(c) || !in_exact_range(d)) {
    return 2;
  }
  // det(b-a, c-a, d-a) = -det(a-d, b-d, c-d). Each difference is head + tail exactly.
  double head[3][3], tail[3][3];
  const double* rows[3] = {a, b, c};
  bool exact_differences = true;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      expansion::two_diff(rows[r][k], d[k], head[r][k], tail[r][k]);
      exact_differences = exact_differences && tail[r][k] == 0;
    }
  }
  if (exact_differences) {
    // The common case on the exact path (nearby points: Sterbenz's lemma makes their
    // differences exact): a determinant of plain doubles, at most 24 components.
    double det[24];
    const int n = det3_of_doubles(head[0], head[1], head[2], det);
    return -expansion::sign(n, det);
  }
  Entry entries[3][3];
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) entries[r][k] = make_entry(head[r][k], tail[r][k]);
  }
  double det[192];
  const int n = det3_of_entries(entries[0], entries[1], entries[2], det);
  return -expansion::sign(n, det);
}

}  // namespace tetmesh::geometry
