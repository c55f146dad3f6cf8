// The seed's quality table over a whole mesh: one fused pass over the tets, then nearest-rank
// percentiles by successive std::nth_element (linear time, no full sort).
#include "quality/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/geometry.hpp"
#include "quality/kernels.hpp"
#include "quality/quality.hpp"

namespace tetmesh::quality {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct TetPoints {
  const double *p0, *p1, *p2, *p3;
};

inline TetPoints points_of(const double* xyz, const int32_t* tets, int64_t t) {
  const int32_t* v = tets + 4 * t;
  return {xyz + 3 * static_cast<int64_t>(v[0]), xyz + 3 * static_cast<int64_t>(v[1]),
          xyz + 3 * static_cast<int64_t>(v[2]), xyz + 3 * static_cast<int64_t>(v[3])};
}

// Nearest rank: the value at sorted index ceil(p n / 100) - 1, in exact integer arithmetic.
int64_t rank_index(int percent, int64_t n) {
  const int64_t rank = (percent * n + 99) / 100;
  return std::clamp<int64_t>(rank - 1, 0, n - 1);
}

Distribution distribution(std::vector<double>& v) {
  Distribution d;
  const int64_t n = static_cast<int64_t>(v.size());
  if (n == 0) return d;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  d.min = *lo;
  d.max = *hi;
  const int kPercents[5] = {20, 40, 50, 60, 80};
  double* out[5] = {&d.p20, &d.p40, &d.median, &d.p60, &d.p80};
  int64_t first = 0;  // v[first..n) holds the not yet ordered values, all >= earlier ranks
  for (int i = 0; i < 5; ++i) {
    const int64_t k = rank_index(kPercents[i], n);
    if (k >= first) {
      std::nth_element(v.begin() + first, v.begin() + k, v.end());
      first = k + 1;
    }
    *out[i] = v[k];
  }
  return d;
}

// Cosines of the six interior dihedral angles from the face normals (outward n_f of the two
// faces at an edge: cos = -n_f . n_g / (|n_f| |n_g|); n1..n3 point inward, n4 outward).
inline void dihedral_cosines(const detail::WcnTerms& ft, const detail::FaceLengths& l,
                             double c[6]) {
  const double i1 = 1.0 / l.l1, i2 = 1.0 / l.l2, i3 = 1.0 / l.l3, i4 = 1.0 / l.l4;
  c[0] = -dot(ft.n2, ft.n3) * (i2 * i3);  // edge (0,1): faces opposite 2 and 3
  c[1] = -dot(ft.n1, ft.n3) * (i1 * i3);  // (0,2)
  c[2] = -dot(ft.n1, ft.n2) * (i1 * i2);  // (0,3)
  c[3] = dot(ft.n4, ft.n3) * (i4 * i3);   // (1,2)
  c[4] = dot(ft.n4, ft.n2) * (i4 * i2);   // (1,3)
  c[5] = dot(ft.n4, ft.n1) * (i4 * i1);   // (2,3)
}

}  // namespace

MeshQuality mesh_quality(const double* xyz, int64_t node_count, const int32_t* tets,
                         int64_t tet_slots) {
  MeshQuality q;
  q.node_count = node_count;
  std::vector<double> wcns, ars;
  wcns.reserve(static_cast<size_t>(std::max<int64_t>(tet_slots, 0)));
  ars.reserve(wcns.capacity());
  // The extreme angles are picked by their cosines (cheap) and measured exactly at the end.
  double max_cos = -2, min_cos = 2;
  int64_t max_cos_tet = -1, min_cos_tet = -1;
  // Valid tets: cost = 1 - 1/WCN is largest where WCN is, so cost() runs once at the end.
  double max_inverted_cost = -kInf, max_wcn = -kInf;
  int64_t max_wcn_tet = -1;
  for (int64_t t = 0; t < tet_slots; ++t) {
    if (tets[4 * t] < 0) continue;
    ++q.tet_count;
    const TetPoints p = points_of(xyz, tets, t);
    const detail::WcnTerms w = detail::wcn_terms(p.p0, p.p1, p.p2, p.p3);
    if (!(w.J > 0)) {
      ++q.inverted;
      ++q.wcn_at_least_2;
      max_inverted_cost = std::max(max_inverted_cost, detail::inverted_cost(w));
      continue;
    }
    const double wcn = detail::wcn_from_terms(w);
    if (wcn >= 2) ++q.wcn_at_least_2;
    if (wcn > max_wcn) {
      max_wcn = wcn;
      max_wcn_tet = t;
    }
    wcns.push_back(wcn);
    const detail::FaceLengths l = detail::face_lengths(w);
    ars.push_back(detail::aspect_ratio_from(w, l));
    double cs[6];
    dihedral_cosines(w, l, cs);
    for (double x : cs) {
      if (x > max_cos) {
        max_cos = x;
        max_cos_tet = t;
      }
      if (x < min_cos) {
        min_cos = x;
        min_cos_tet = t;
      }
    }
  }
  if (q.tet_count > 0) {
    q.max_cost = max_inverted_cost;
    if (max_wcn_tet >= 0) {
      const TetPoints p = points_of(xyz, tets, max_wcn_tet);
      q.max_cost = std::max(q.max_cost, cost(p.p0, p.p1, p.p2, p.p3));
    }
  }
  q.wcn = distribution(wcns);
  q.aspect_ratio = distribution(ars);
  auto angles_of = [&](int64_t t, double a[6]) {
    const TetPoints p = points_of(xyz, tets, t);
    dihedral_angles(p.p0, p.p1, p.p2, p.p3, a);
  };
  double a[6];
  if (max_cos_tet >= 0) {
    angles_of(max_cos_tet, a);
    q.min_dihedral_deg = *std::min_element(a, a + 6);
  }
  if (min_cos_tet >= 0) {
    angles_of(min_cos_tet, a);
    q.max_dihedral_deg = *std::max_element(a, a + 6);
  }
  return q;
}

void per_tet_wcn(const double* xyz, const int32_t* tets, int64_t tet_slots,
                 std::vector<double>& out) {
  out.assign(static_cast<size_t>(std::max<int64_t>(tet_slots, 0)),
             std::numeric_limits<double>::quiet_NaN());
  for (int64_t t = 0; t < tet_slots; ++t) {
    if (tets[4 * t] < 0) continue;
    const TetPoints p = points_of(xyz, tets, t);
    out[t] = wcn(p.p0, p.p1, p.p2, p.p3);
  }
}

}  // namespace tetmesh::quality
