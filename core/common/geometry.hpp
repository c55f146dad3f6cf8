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

}  // namespace tetmesh
