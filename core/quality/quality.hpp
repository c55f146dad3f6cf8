// Tetrahedron quality (seed chapter 2.1): weighted condition number (WCN), the cost c_W of
// eq. 2.18 and its gradient, aspect ratio r_c / (3 r_i), dihedral angles, inscribed radius,
// and the statistics of the seed's tables. Points are 3 doubles each.
#pragma once

#include <cstdint>
#include <vector>

namespace tetmesh::quality {

// WCN = ||A W^-1||_F ||W A^-1||_F / 3; +infinity when J = det(A) <= 0.
double wcn(const double* p0, const double* p1, const double* p2, const double* p3);

// c_W = 1 - 1/WCN for J > 0. For J <= 0 the seed uses 1 - J, which depends on the size of
// the tet; we use the scale-free 1 - J / l_rms^3 (l_rms: root mean square edge length),
// which is >= 1 exactly when J <= 0, like the seed's.
double cost(const double* p0, const double* p1, const double* p2, const double* p3);

// The seed's cost exactly as eq. 2.18 (1 - J for J <= 0), for --mode seed and tests.
double cost_seed(const double* p0, const double* p1, const double* p2, const double* p3);

// Cost and its gradient: grad[3*i + k] = d cost / d p_i[k], i = 0..3, k = 0..2.
// Analytic (fast path).
double cost_gradient(const double* p0, const double* p1, const double* p2, const double* p3,
                     double grad[12]);

// Same value and gradient by forward-mode dual numbers (seed appendix A); test oracle.
double cost_gradient_dual(const double* p0, const double* p1, const double* p2, const double* p3,
                          double grad[12]);

// Aspect ratio r_c / (3 r_i): 1 for the regular tet; +infinity for J <= 0.
double aspect_ratio(const double* p0, const double* p1, const double* p2, const double* p3);

// Radius of the inscribed sphere: 3 V / (sum of face areas); 0 for flat tets.
double inscribed_radius(const double* p0, const double* p1, const double* p2, const double* p3);

// The six interior dihedral angles in degrees, at edges (0,1),(0,2),(0,3),(1,2),(1,3),(2,3).
void dihedral_angles(const double* p0, const double* p1, const double* p2, const double* p3,
                     double angles_deg[6]);

// The seed's statistics table. Percentiles use the nearest-rank method on the sorted values.
struct Distribution {
  double min = 0, p20 = 0, p40 = 0, median = 0, p60 = 0, p80 = 0, max = 0;
};

struct MeshQuality {
  int64_t node_count = 0;
  int64_t tet_count = 0;
  Distribution wcn;           // over tets with J > 0
  Distribution aspect_ratio;  // over tets with J > 0
  double min_dihedral_deg = 0;
  double max_dihedral_deg = 0;
  double max_cost = 0;
  int64_t wcn_at_least_2 = 0;  // tets with WCN >= 2 (inverted tets included)
  int64_t inverted = 0;        // tets with J <= 0
};

// tets: 4 node ids per tet (0-based); a tet whose first id is negative is skipped (dead slot).
MeshQuality mesh_quality(const double* xyz, int64_t node_count, const int32_t* tets,
                         int64_t tet_slots);

// Per-tet values for output (dead slots get NaN).
void per_tet_wcn(const double* xyz, const int32_t* tets, int64_t tet_slots,
                 std::vector<double>& out);

}  // namespace tetmesh::quality
