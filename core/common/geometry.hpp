// Small fixed-size geometry on raw coordinate pointers (3 doubles per point).
#pragma once

#include <cmath>

namespace tetmesh {

struct Vec3 {
  double x, y, z;
};

inline Vec3 load(const double* p) { return {p[0], p[1], p[2]}; }
inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Six times the signed volume of (a, b, c, d): det(b-a, c-a, d-a). Positive for the
// orientation tetmesh stores.
inline double orient3d(const double* a, const double* b, const double* c, const double* d) {
  const Vec3 u = load(b) - load(a), v = load(c) - load(a), w = load(d) - load(a);
  return dot(u, cross(v, w));
}

inline double tet_volume(const double* a, const double* b, const double* c, const double* d) {
  return orient3d(a, b, c, d) / 6.0;
}

// Edge vectors whose products neither overflow nor underflow: while the largest component m
// lies in [2^-kSafeExponent, 2^kSafeExponent] (every mesh of ordinary size) nothing is
// scaled; outside, the vectors are multiplied by the power of two 2^-e that brings m into
// [0.5, 1). Powers of two are exact, so a scaled tet gives bit for bit the values of the same
// tet at ordinary size; `exponent` is e (0 when not scaled): true lengths = scaled * 2^e.
inline constexpr int kSafeExponent = 150;

inline int safe_scale_exponent(double m) {
  if (!(m > 0) || !std::isfinite(m)) return 0;
  const int e = std::ilogb(m) + 1;
  return e > kSafeExponent || e < -kSafeExponent ? e : 0;
}

inline int scale_to_safe(Vec3* v, int count) {
  double m = 0;
  for (int i = 0; i < count; ++i)
    m = std::fmax(m, std::fmax(std::fabs(v[i].x), std::fmax(std::fabs(v[i].y), std::fabs(v[i].z))));
  const int e = safe_scale_exponent(m);
  if (e != 0)
    for (int i = 0; i < count; ++i)
      v[i] = {std::ldexp(v[i].x, -e), std::ldexp(v[i].y, -e), std::ldexp(v[i].z, -e)};
  return e;
}

// Sign of orient3d (1, 0 or -1) computed on scaled edge vectors, so that it is right for any
// finite coordinates: at 1e150 the determinant itself overflows, at 1e-120 it underflows.
inline int orientation(const double* a, const double* b, const double* c, const double* d) {
  Vec3 e[3] = {load(b) - load(a), load(c) - load(a), load(d) - load(a)};
  scale_to_safe(e, 3);
  const double det = dot(e[0], cross(e[1], e[2]));
  return det > 0 ? 1 : det < 0 ? -1 : 0;
}

}  // namespace tetmesh
