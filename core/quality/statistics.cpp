// The seed's quality table over a whole mesh: one fused pass over the tets, then nearest-rank
// percentiles by successive std::nth_element (linear time, no full sort).
#include "quality/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>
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

namespace {

// What one range of tet slots contributes; the WCNs and aspect ratios of its valid tets are
// written to out_wcn / out_ar from their first element (room for the whole range).
struct RangeScan {
  int64_t tet_count = 0, inverted = 0, wcn_at_least_2 = 0, valid = 0;
  // The extreme angles are picked by their cosines (cheap) and measured exactly at the end.
  double max_cos = -2, min_cos = 2;
  int64_t max_cos_tet = -1, min_cos_tet = -1;
  // Valid tets: cost = 1 - 1/WCN is largest where WCN is, so cost() runs once at the end.
  double max_inverted_cost = -kInf, max_wcn = -kInf;
  int64_t max_wcn_tet = -1;
};

void scan_range(const double* xyz, const int32_t* tets, int64_t begin, int64_t end, double* out_wcn,
                double* out_ar, RangeScan& r) {
  for (int64_t t = begin; t < end; ++t) {
    if (tets[4 * t] < 0) continue;
    ++r.tet_count;
    const TetPoints p = points_of(xyz, tets, t);
    const detail::WcnTerms w = detail::wcn_terms(p.p0, p.p1, p.p2, p.p3);
    if (!(w.J > 0)) {
      ++r.inverted;
      ++r.wcn_at_least_2;
      r.max_inverted_cost = std::max(r.max_inverted_cost, detail::inverted_cost(w));
      continue;
    }
    const double wcn = detail::wcn_from_terms(w);
    if (wcn >= 2) ++r.wcn_at_least_2;
    if (wcn > r.max_wcn) {
      r.max_wcn = wcn;
      r.max_wcn_tet = t;
    }
    const detail::FaceLengths l = detail::face_lengths(w);
    out_wcn[r.valid] = wcn;
    out_ar[r.valid] = detail::aspect_ratio_from(w, l);
    ++r.valid;
    double cs[6];
    dihedral_cosines(w, l, cs);
    for (double x : cs) {
      if (x > r.max_cos) {
        r.max_cos = x;
        r.max_cos_tet = t;
      }
      if (x < r.min_cos) {
        r.min_cos = x;
        r.min_cos_tet = t;
      }
    }
  }
}

// Folds the scan of a later range into `a`: strict comparisons keep the earliest tet of a
// tie, so the result is the one scan of the whole range's, whatever the split.
void merge_later(RangeScan& a, const RangeScan& b) {
  a.tet_count += b.tet_count;
  a.inverted += b.inverted;
  a.wcn_at_least_2 += b.wcn_at_least_2;
  a.valid += b.valid;
  a.max_inverted_cost = std::max(a.max_inverted_cost, b.max_inverted_cost);
  if (b.max_wcn > a.max_wcn) {
    a.max_wcn = b.max_wcn;
    a.max_wcn_tet = b.max_wcn_tet;
  }
  if (b.max_cos > a.max_cos) {
    a.max_cos = b.max_cos;
    a.max_cos_tet = b.max_cos_tet;
  }
  if (b.min_cos < a.min_cos) {
    a.min_cos = b.min_cos;
    a.min_cos_tet = b.min_cos_tet;
  }
}

}  // namespace

MeshQuality mesh_quality(const double* xyz, int64_t node_count, const int32_t* tets,
                         int64_t tet_slots, int threads) {
  MeshQuality q;
  q.node_count = node_count;
  const int64_t slots = std::max<int64_t>(tet_slots, 0);
  std::vector<double> wcns(static_cast<size_t>(slots)), ars(static_cast<size_t>(slots));
  // A second thread only where it pays for its start (about 0.1 ms against ~0.6 us a tet).
  constexpr int64_t kMinSlotsForTwoThreads = 20000;
  RangeScan r;
  if (threads >= 2 && slots >= kMinSlotsForTwoThreads) {
    const int64_t half = slots / 2;
    RangeScan second;
    // scan_range allocates nothing and throws nothing, so the thread needs no error path.
    std::thread helper(
        [&] { scan_range(xyz, tets, half, slots, &wcns[half], &ars[half], second); });
    scan_range(xyz, tets, 0, half, wcns.data(), ars.data(), r);
    helper.join();
    std::copy(wcns.begin() + half, wcns.begin() + half + second.valid, wcns.begin() + r.valid);
    std::copy(ars.begin() + half, ars.begin() + half + second.valid, ars.begin() + r.valid);
    merge_later(r, second);
  } else {
    scan_range(xyz, tets, 0, slots, wcns.data(), ars.data(), r);
  }
  wcns.resize(static_cast<size_t>(r.valid));
  ars.resize(static_cast<size_t>(r.valid));
  q.tet_count = r.tet_count;
  q.inverted = r.inverted;
  q.wcn_at_least_2 = r.wcn_at_least_2;
  if (q.tet_count > 0) {
    q.max_cost = r.max_inverted_cost;
    if (r.max_wcn_tet >= 0) {
      const TetPoints p = points_of(xyz, tets, r.max_wcn_tet);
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
  if (r.max_cos_tet >= 0) {
    angles_of(r.max_cos_tet, a);
    q.min_dihedral_deg = *std::min_element(a, a + 6);
  }
  if (r.min_cos_tet >= 0) {
    angles_of(r.min_cos_tet, a);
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
