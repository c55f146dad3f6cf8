// Tetrahedron quality measures; see quality.hpp and seed chapter 2.1.
#include "quality/quality.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "common/geometry.hpp"
#include "mesh/tet_mesh.hpp"
#include "quality/kernels.hpp"

namespace tetmesh::quality {

using detail::k3Sqrt2;
using detail::scaled;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 57.295779513082320877;

inline void store(double* out, const Vec3& v) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

// Gradients at p1..p3 -> all 4 points (d/dp0 = -sum of the others).
// The gradients are with respect to the scaled coordinates; d/dp = 2^-length_exponent d/dq.
inline void store_point_gradient(const Vec3& g1, const Vec3& g2, const Vec3& g3,
                                 int length_exponent, double grad[12]) {
  store(grad, scaled(g1 + g2 + g3, -1.0));
  store(grad + 3, g1);
  store(grad + 6, g2);
  store(grad + 9, g3);
  if (length_exponent != 0)
    for (int i = 0; i < 12; ++i) grad[i] = std::ldexp(grad[i], -length_exponent);
}

}  // namespace

double wcn(const double* p0, const double* p1, const double* p2, const double* p3) {
  const detail::WcnTerms t = detail::wcn_terms(p0, p1, p2, p3);
  if (!(t.J > 0)) return kInf;
  return detail::wcn_from_terms(t);
}

double tet_wcn(const TetMesh& mesh, int32_t t) {
  const int32_t* n = mesh.tet(t);
  return wcn(mesh.node(n[0]), mesh.node(n[1]), mesh.node(n[2]), mesh.node(n[3]));
}

double max_tet_wcn(const TetMesh& mesh) {
  double worst = 0;
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    if (mesh.tet_alive(t)) worst = std::max(worst, tet_wcn(mesh, t));
  return worst;
}

std::vector<std::pair<double, int32_t>> live_tets_worst_first(const TetMesh& mesh,
                                                              const std::vector<int32_t>& tets) {
  std::vector<std::pair<double, int32_t>> order;
  for (int32_t t : tets)
    if (t >= 0 && t < mesh.tet_slot_count() && mesh.tet_alive(t))
      order.push_back({tet_wcn(mesh, t), t});
  std::sort(order.begin(), order.end(), std::greater<>());
  return order;
}

double cost(const double* p0, const double* p1, const double* p2, const double* p3) {
  return detail::cost_inline(p0, p1, p2, p3);
}

double cost_seed(const double* p0, const double* p1, const double* p2, const double* p3) {
  const detail::WcnTerms t = detail::wcn_terms(p0, p1, p2, p3);
  // The seed's inverted branch 1 - J is not scale-free: it takes the true J.
  return t.J > 0 ? 1.0 - detail::inverse_wcn(t) : 1.0 - std::ldexp(t.J, 3 * t.length_exponent);
}

namespace {

// inscribed_radius() of the terms: the same expressions, so the same value.
double inscribed_radius_of(const detail::WcnTerms& t) {
  const detail::FaceLengths l = detail::face_lengths(t);
  // 3 V / sum(areas) = |J| / sum |n_f| (V = |J|/6, area = |n_f|/2): the size, not the sign.
  const double area_sum = l.l1 + l.l2 + l.l3 + l.l4;
  if (!(area_sum > 0)) return 0.0;
  const double r = std::fabs(t.J) / area_sum;
  return t.length_exponent == 0 ? r : std::ldexp(r, t.length_exponent);
}

// The cost gradient in parts: at p1..p3 (k = 0..2) it is kj n_k + kf df_k + kg dg_k, with
// df_k = 4 a_k - (a1 + a2 + a3) and no dg term for an inverted tet; at p0 it is minus their
// sum (translation invariance). The one home of these expressions, for the whole gradient
// and for one point's, so the two agree bit for bit. All with respect to the scaled
// coordinates (d/dp = 2^-length_exponent d/dq). wide_cost.cpp repeats these operations (and
// inscribed_radius_of's) four tets at a time: change both (wide_cost_test compares them).
struct GradientParts {
  const detail::WcnTerms& t;
  Vec3 sum;
  bool zero = false;  // an inverted tet with f <= 0: gradient 0, cost 1
  bool valid = false;
  double kj = 0, kf = 0, kg = 0, value = 1;

  explicit GradientParts(const detail::WcnTerms& terms)
      : t(terms), sum(terms.a1 + terms.a2 + terms.a3) {
    if (!(t.J > 0)) {
      // c = 1 - J q, q = (3/f)^(3/2): dc = -q dJ + (3/2) (J q / f) df.
      if (!(t.f > 0)) {
        zero = true;
        return;
      }
      const double u = 3.0 / t.f;
      const double q = u * std::sqrt(u);
      kj = -q;
      kf = 1.5 * t.J * q / t.f;
      value = 1.0 - t.J * q;
      return;
    }
    // c = 1 - h, h = 3 sqrt(2) J r, r = 1 / sqrt(f g):
    //   dc = -3 sqrt(2) r dJ + (h / 2) (df / f + dg / g).
    valid = true;
    const double inv_fg = 1.0 / (t.f * t.g);
    const double r = std::sqrt(inv_fg);  // = detail::inverse_sqrt_fg(t)
    const double h = k3Sqrt2 * t.J * r;  // = detail::inverse_wcn(t), bit for bit
    kj = -k3Sqrt2 * r;
    kf = 0.5 * h * t.g * inv_fg;  // h / (2 f)
    kg = h * t.f * inv_fg;        // 2 h / (2 g)
    value = 1.0 - h;
  }

  // g = sum |n_f|^2; for a face (x, y, z) with n = (y - x) x (z - x), d|n|^2/dz = 2 n x (y - x)
  // and cyclically, which summed over the faces gives dg/dp_k = 2 dg_k.
  Vec3 dg(int k) const {
    switch (k) {
      case 0:
        return cross(t.n2, t.a3) - cross(t.n3, t.a2) + cross(t.n4, t.a3 - t.a2);
      case 1:
        return cross(t.n3, t.a1) - cross(t.n1, t.a3) - cross(t.n4, t.a3 - t.a1);
      default:
        return cross(t.n1, t.a2) - cross(t.n2, t.a1) + cross(t.n4, t.a2 - t.a1);
    }
  }

  Vec3 at(int k) const {
    const Vec3& a = k == 0 ? t.a1 : k == 1 ? t.a2 : t.a3;
    const Vec3& n = k == 0 ? t.n1 : k == 1 ? t.n2 : t.n3;
    const Vec3 df = 4.0 * a - sum;
    if (!valid) return scaled(n, kj) + scaled(df, kf);
    return scaled(n, kj) + scaled(df, kf) + scaled(dg(k), kg);
  }
};

double cost_gradient_of(const detail::WcnTerms& t, double grad[12]) {
  const GradientParts parts(t);
  if (parts.zero) {
    for (int i = 0; i < 12; ++i) grad[i] = 0;
    return 1.0;
  }
  store_point_gradient(parts.at(0), parts.at(1), parts.at(2), t.length_exponent, grad);
  return parts.value;
}

// cost_gradient_of's gradient at point `node` alone: only the parts that point needs (all
// three for p0).
double cost_gradient_at_node_of(const detail::WcnTerms& t, int node, double out[3]) {
  const GradientParts parts(t);
  if (parts.zero) {
    out[0] = out[1] = out[2] = 0;
    return 1.0;
  }
  const Vec3 g =
      node == 0 ? scaled(parts.at(0) + parts.at(1) + parts.at(2), -1.0) : parts.at(node - 1);
  store(out, g);
  if (t.length_exponent != 0)
    for (int k = 0; k < 3; ++k) out[k] = std::ldexp(out[k], -t.length_exponent);
  return parts.value;
}

}  // namespace

double cost_gradient(const double* p0, const double* p1, const double* p2, const double* p3,
                     double grad[12]) {
  return cost_gradient_of(detail::wcn_terms(p0, p1, p2, p3), grad);
}

double cost_gradient_at(const double* p0, const double* p1, const double* p2, const double* p3,
                        int node, double grad[3], double& inradius) {
  const detail::WcnTerms t = detail::wcn_terms(p0, p1, p2, p3);
  inradius = inscribed_radius_of(t);
  return cost_gradient_at_node_of(t, node, grad);
}

double cost_gradient(const double* p0, const double* p1, const double* p2, const double* p3,
                     double grad[12], double& inradius) {
  const detail::WcnTerms t = detail::wcn_terms(p0, p1, p2, p3);
  inradius = inscribed_radius_of(t);
  return cost_gradient_of(t, grad);
}

double aspect_ratio(const double* p0, const double* p1, const double* p2, const double* p3) {
  const detail::WcnTerms t = detail::wcn_terms(p0, p1, p2, p3);
  if (!(t.J > 0)) return kInf;
  return detail::aspect_ratio_from(t, detail::face_lengths(t));
}

double inscribed_radius(const double* p0, const double* p1, const double* p2, const double* p3) {
  return inscribed_radius_of(detail::wcn_terms(p0, p1, p2, p3));
}

void dihedral_angles(const double* p0, const double* p1, const double* p2, const double* p3,
                     double angles_deg[6]) {
  const double* p[4] = {p0, p1, p2, p3};
  // Edges scaled like wcn_terms' (by a power of two, so ordinary tets are unchanged): the
  // angles do not depend on the size, the products below must not overflow or underflow.
  Vec3 from_p0[3] = {load(p1) - load(p0), load(p2) - load(p0), load(p3) - load(p0)};
  const int exponent = scale_to_safe(from_p0, 3);
  auto edge_vector = [&](int from, int to) {
    const Vec3 d = load(p[to]) - load(p[from]);
    return exponent == 0 ? d
                         : Vec3{std::ldexp(d.x, -exponent), std::ldexp(d.y, -exponent),
                                std::ldexp(d.z, -exponent)};
  };
  static constexpr int kEdges[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                       {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  for (int e = 0; e < 6; ++e) {
    const Vec3 edge = edge_vector(kEdges[e][0], kEdges[e][1]);
    const Vec3 u = edge_vector(kEdges[e][0], kEdges[e][2]),
               v = edge_vector(kEdges[e][0], kEdges[e][3]);
    // Angle between the normals e x u and e x v, which is the angle between u and v seen along
    // the edge; atan2 keeps it accurate near 0 and 180 degrees. |(e x u) x (e x v)| = |e| |J|.
    const Vec3 nu = cross(edge, u), nv = cross(edge, v);
    const double sine = norm(edge) * std::fabs(dot(edge, cross(u, v)));
    angles_deg[e] = std::atan2(sine, dot(nu, nv)) * kRadToDeg;
  }
}

}  // namespace tetmesh::quality
