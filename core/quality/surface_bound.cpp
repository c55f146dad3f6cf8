// The best WCN an apex can give a triangle, by Nelder-Mead over the apex position in the
// triangle's own frame (scaled to a unit rms edge), and the max of it over a surface.
#include "quality/surface_bound.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/geometry.hpp"
#include "quality/quality.hpp"

namespace tetmesh::quality {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using Point = std::array<double, 3>;

// The apex at frame coordinates (u, v, w): centroid + L (u e1 + v e2 + w n).
struct Frame {
  Vec3 centroid, e1, e2, n;
  double scale = 1;
  Vec3 apex(const Point& q) const { return centroid + scale * (q[0] * e1 + q[1] * e2 + q[2] * n); }
};

void store(const Vec3& v, double* out) {
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

// Minimizes f from `start` with a simplex of edge `step`; returns the best point.
template <typename F>
Point nelder_mead(const F& f, Point start, double step, int max_iterations) {
  std::array<Point, 4> x;
  std::array<double, 4> fx;
  x[0] = start;
  for (int i = 0; i < 3; ++i) {
    x[i + 1] = start;
    x[i + 1][i] += step;
  }
  for (int i = 0; i < 4; ++i) fx[i] = f(x[i]);
  for (int it = 0; it < max_iterations; ++it) {
    std::array<int, 4> order = {0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = order[0], worst = order[3], second = order[2];
    double size = 0;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) size = std::max(size, std::fabs(x[i][k] - x[best][k]));
    if (size < 1e-12) break;
    Point centre = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      if (i != worst)
        for (int k = 0; k < 3; ++k) centre[k] += x[i][k] / 3;
    auto along = [&](double t) {
      Point p;
      for (int k = 0; k < 3; ++k) p[k] = centre[k] + t * (x[worst][k] - centre[k]);
      return p;
    };
    const Point r = along(-1);
    const double fr = f(r);
    if (fr < fx[best]) {
      const Point e = along(-2);
      const double fe = f(e);
      if (fe < fr) {
        x[worst] = e;
        fx[worst] = fe;
      } else {
        x[worst] = r;
        fx[worst] = fr;
      }
      continue;
    }
    if (fr < fx[second]) {
      x[worst] = r;
      fx[worst] = fr;
      continue;
    }
    // Contract towards the better of the reflected and the worst point.
    const bool outside = fr < fx[worst];
    const Point c = along(outside ? -0.5 : 0.5);
    const double fc = f(c);
    if (fc < (outside ? fr : fx[worst])) {
      x[worst] = c;
      fx[worst] = fc;
      continue;
    }
    for (int i = 0; i < 4; ++i) {
      if (i == best) continue;
      for (int k = 0; k < 3; ++k) x[i][k] = x[best][k] + 0.5 * (x[i][k] - x[best][k]);
      fx[i] = f(x[i]);
    }
  }
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (fx[i] < fx[best]) best = i;
  return x[best];
}

}  // namespace

double best_apex_wcn(const double* a, const double* b, const double* c, double best_apex[3]) {
  const Vec3 pa = load(a), pb = load(b), pc = load(c);
  const Vec3 ab = pb - pa, ac = pc - pa, bc = pc - pb;
  const Vec3 normal = cross(ab, ac);
  const double area2 = norm(normal);
  const double rms = std::sqrt((dot(ab, ab) + dot(ac, ac) + dot(bc, bc)) / 3);
  // Collinear (or coincident) nodes: every apex gives a flat tet.
  if (!(area2 > 0) || !(rms > 0) || !std::isfinite(area2)) return kInf;
  Frame fr;
  fr.centroid = (1.0 / 3) * (pa + pb + pc);
  fr.n = (1 / area2) * normal;
  fr.e1 = (1 / norm(ab)) * ab;
  fr.e2 = cross(fr.n, fr.e1);
  fr.scale = rms;
  auto f = [&](const Point& q) {
    if (!(q[2] > 0)) return kInf;  // the apex must be on the positive side
    double d[3];
    store(fr.apex(q), d);
    return wcn(a, b, c, d);
  };
  // The regular tet's apex height for a unit edge; restarted from the best point so that a
  // collapsed simplex cannot stop the search early.
  Point q = {0, 0, std::sqrt(2.0 / 3.0)};
  for (double step : {0.25, 0.05, 0.01}) q = nelder_mead(f, q, step, 2000);
  if (best_apex) store(fr.apex(q), best_apex);
  return f(q);
}

SurfaceBound surface_wcn_bound(const double* xyz, const int32_t* tris, size_t ntris) {
  SurfaceBound out;
  for (size_t t = 0; t < ntris; ++t) {
    const int32_t* v = tris + 3 * t;
    const double w = best_apex_wcn(xyz + 3 * v[0], xyz + 3 * v[1], xyz + 3 * v[2]);
    if (out.triangle < 0 || w > out.bound) {
      out.bound = w;
      out.triangle = static_cast<int64_t>(t);
    }
  }
  return out;
}

}  // namespace tetmesh::quality
