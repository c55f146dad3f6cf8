// The test oracle: cost and gradient by forward-mode dual numbers (seed appendix A), computed
// literally from the definitions (A W^-1, W A^-1, explicit inverse) so that it shares no
// algebra with the analytic cost_gradient().
#include <cmath>

#include "quality/dual.hpp"
#include "quality/quality.hpp"

namespace tetmesh::quality {

namespace {

using D = Dual<12>;

struct Mat3 {
  D m[3][3];
};

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      D s(0.0);
      for (int k = 0; k < 3; ++k) s = s + a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

D determinant(const Mat3& a) {
  const auto& m = a.m;
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Mat3 inverse(const Mat3& a) {
  const auto& m = a.m;
  const D det = determinant(a);
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      // Inverse (i, j) = cofactor (j, i) / det.
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      r.m[i][j] = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det;
    }
  return r;
}

D frobenius(const Mat3& a) {
  D s(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s = s + a.m[i][j] * a.m[i][j];
  return sqrt(s);
}

Mat3 constant_w() {
  const double r3 = std::sqrt(3.0), r23 = std::sqrt(2.0 / 3.0);
  Mat3 w;
  const double v[3][3] = {{1, 0.5, 0.5}, {0, r3 / 2, r3 / 6}, {0, 0, r23}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w.m[i][j] = D(v[i][j]);
  return w;
}

}  // namespace

double cost_gradient_dual(const double* p0, const double* p1, const double* p2, const double* p3,
                          double grad[12]) {
  const double* p[4] = {p0, p1, p2, p3};
  D x[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) x[i][k] = D::variable(p[i][k], 3 * i + k);

  Mat3 a;  // columns p_j - p0
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) a.m[k][j] = x[j + 1][k] - x[0][k];
  const D J = determinant(a);

  D c;
  if (J.v > 0) {
    const Mat3 w = constant_w();
    const D wcn = frobenius(multiply(a, inverse(w))) * frobenius(multiply(w, inverse(a))) / 3.0;
    c = 1.0 - 1.0 / wcn;
  } else {
    D sum_sq(0.0);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        for (int k = 0; k < 3; ++k) sum_sq = sum_sq + (x[i][k] - x[j][k]) * (x[i][k] - x[j][k]);
    if (sum_sq.v > 0) {
      const D l_rms = sqrt(sum_sq / 6.0);
      c = 1.0 - J / (l_rms * l_rms * l_rms);
    } else {
      c = D(1.0);  // all points coincide
    }
  }
  for (int i = 0; i < 12; ++i) grad[i] = c.d[i];
  return c.v;
}

}  // namespace tetmesh::quality
