// Tetrahedron quality (seed chapter 2.1): weighted condition number (WCN), the cost c_W of
// eq. 2.18 and its gradient, aspect ratio r_c / (3 r_i), dihedral angles and inscribed radius
// of one tet. Points are 3 doubles each. Whole-mesh statistics: quality/statistics.hpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace tetmesh {
class TetMesh;
}

namespace tetmesh::quality {

// WCN = ||A W^-1||_F ||W A^-1||_F / 3; +infinity when J = det(A) <= 0.
double wcn(const double* p0, const double* p1, const double* p2, const double* p3);
// wcn() of tet t of the mesh, in its node order.
double tet_wcn(const TetMesh& mesh, int32_t t);
// The largest tet_wcn over the live tets (0 for none).
double max_tet_wcn(const TetMesh& mesh);
// (tet_wcn, tet) of the live tets among `tets` (dead or out-of-range slots skipped), worst
// first, ties by the larger slot first.
std::vector<std::pair<double, int32_t>> live_tets_worst_first(const TetMesh& mesh,
                                                              const std::vector<int32_t>& tets);

// c_W = 1 - 1/WCN for J > 0. For J <= 0 the seed uses 1 - J, which depends on the size of
// the tet; we use the scale-free 1 - J / l_rms^3 (l_rms: root mean square edge length),
// which is >= 1 exactly when J <= 0, like the seed's.
double cost(const double* p0, const double* p1, const double* p2, const double* p3);

// The WCN of a positive tet's cost c (c < 1), +infinity for an inverted one (c >= 1).
inline double wcn_of_cost(double c) { return c < 1 ? 1 / (1 - c) : HUGE_VAL; }

// The seed's cost exactly as eq. 2.18 (1 - J for J <= 0), for --mode seed and tests.
double cost_seed(const double* p0, const double* p1, const double* p2, const double* p3);

// Cost and its gradient: grad[3*i + k] = d cost / d p_i[k], i = 0..3, k = 0..2.
// Analytic (fast path).
double cost_gradient(const double* p0, const double* p1, const double* p2, const double* p3,
                     double grad[12]);
// The same, and the tet's inscribed_radius() (bit for bit) from the same terms.
double cost_gradient(const double* p0, const double* p1, const double* p2, const double* p3,
                     double grad[12], double& inradius);
// The same cost and inradius, and of the gradient only d cost / d p_node (grad[0..2] equal to
// cost_gradient's grad[3 * node .. 3 * node + 2] bit for bit), at about half the work.
double cost_gradient_at(const double* p0, const double* p1, const double* p2, const double* p3,
                        int node, double grad[3], double& inradius);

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

}  // namespace tetmesh::quality
