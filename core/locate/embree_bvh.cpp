// The Embree-backed BVHs: SurfaceBvh (surface_bvh.hpp) and TetLocator (tet_locator.hpp).
// The only translation unit of tetmesh that includes Embree.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>

#include "common/geometry.hpp"
#include "common/status.hpp"
#include "geometry/predicates.hpp"
#include "locate/surface_bvh.hpp"
#include "locate/tet_locator.hpp"

namespace tetmesh::locate {
namespace {

// Embree reports errors through a callback; the last one is kept for the exception text.
void record_error(void* user, RTCError code, const char* message) {
  auto* text = static_cast<std::string*>(user);
  *text = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
          (message != nullptr ? message : "");
}

// Closest point of triangle (a, b, c) to p, in double precision: the Voronoi region of p
// (a vertex, an edge or the face) decides which formula applies.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate triangle: the best of its three edges' endpoints
    const double da = dot(p - a, p - a), db = dot(p - b, p - b), dc = dot(p - c, p - c);
    return da <= db && da <= dc ? a : (db <= dc ? b : c);
  }
  return a + (vb / denom) * ab + (vc / denom) * ac;
}

// Fixed, irrational-looking unit directions (no axis alignment with lattice surfaces).
constexpr double kDirections[][3] = {
    {0.5773502691896258, 0.5773502691896258, 0.5773502691896258},
    {-0.3141592653589793, 0.8461538461538461, 0.4306049956118914},
    {0.7071067811865476, -0.2360679774997897, -0.6666666666666666},
    {-0.6180339887498949, -0.5411961001461970, 0.5697629319556174},
    {0.1234567890123457, -0.9129452507276277, 0.3889300000000000},
    {-0.8017837257372732, 0.2672612419124244, -0.5345224838248488},
    {0.4472135954999579, 0.3651483716701107, -0.8164965809277260},
};
constexpr int kDirectionCount = sizeof(kDirections) / sizeof(kDirections[0]);

struct HitCollector {
  RTCIntersectContext context;  // first member: Embree hands back a pointer to it
  std::vector<uint32_t>* hits;
};

void collect_hit(const RTCFilterFunctionNArguments* args) {
  auto* collector = reinterpret_cast<HitCollector*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    collector->hits->push_back(RTCHitN_primID(args->hit, args->N, i));
    args->valid[i] = 0;  // reject, so that the traversal goes on to every other hit
  }
}

// The axis-aligned box of the nodes; nnodes > 0.
void node_bounds(const double* xyz, size_t nnodes, double lo[3], double hi[3]) {
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = xyz[k];
  for (size_t i = 0; i < nnodes; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], xyz[3 * i + k]);
      hi[k] = std::max(hi[k], xyz[3 * i + k]);
    }
  }
}

}  // namespace

struct SurfaceBvh::Impl {
  const double* xyz = nullptr;
  const int32_t* tris = nullptr;
  size_t ntris = 0;
  double center[3] = {0, 0, 0};
  double diagonal = 0;  // of the bounding box
  std::string error;
  RTCDevice device = nullptr;
  RTCScene triangles = nullptr;  // enlarged float triangles: rays and point queries
  RTCScene boxes = nullptr;      // user geometry of enlarged boxes: rtcCollide

  const double* node(int32_t v) const { return xyz + 3 * static_cast<size_t>(v); }
  const int32_t* tri(size_t t) const { return tris + 3 * t; }

  void check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code == RTC_ERROR_NONE) return;
    const Status status =
        code == RTC_ERROR_OUT_OF_MEMORY ? Status::kOutOfMemory : Status::kInternal;
    fail(status, std::string("surface BVH: ") + what + " failed: " + error);
  }

  ~Impl() {
    if (boxes != nullptr) rtcReleaseScene(boxes);
    if (triangles != nullptr) rtcReleaseScene(triangles);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  // Enough to cover float rounding of coordinates relative to the centre.
  float pad() const { return static_cast<float>(1e-6 * diagonal) + 1e-30f; }

  RTCBounds bounds(size_t t) const {
    RTCBounds b{};
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::numeric_limits<double>::max();
      hi[k] = -lo[k];
    }
    for (int j = 0; j < 3; ++j) {
      const double* p = node(tri(t)[j]);
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k] - center[k]);
        hi[k] = std::max(hi[k], p[k] - center[k]);
      }
    }
    const float e = pad();
    b.lower_x = static_cast<float>(lo[0]) - e;
    b.lower_y = static_cast<float>(lo[1]) - e;
    b.lower_z = static_cast<float>(lo[2]) - e;
    b.upper_x = static_cast<float>(hi[0]) + e;
    b.upper_y = static_cast<float>(hi[1]) + e;
    b.upper_z = static_cast<float>(hi[2]) + e;
    return b;
  }

  // Exact crossing of segment (p, q) with triangle t: +1 proper crossing, 0 no crossing,
  // -1 degenerate (p on the triangle's plane, or the segment grazes an edge or vertex).
  int crossing(const double* p, const double* q, size_t t) const {
    const double* a = node(tri(t)[0]);
    const double* b = node(tri(t)[1]);
    const double* c = node(tri(t)[2]);
    const int op = geometry::orient3d(a, b, c, p), oq = geometry::orient3d(a, b, c, q);
    if (op == oq && op != 0) return 0;
    const int s1 = geometry::orient3d(p, q, a, b), s2 = geometry::orient3d(p, q, b, c),
              s3 = geometry::orient3d(p, q, c, a);
    const bool all_pos = s1 >= 0 && s2 >= 0 && s3 >= 0, all_neg = s1 <= 0 && s2 <= 0 && s3 <= 0;
    if (!all_pos && !all_neg) return 0;  // the line misses the triangle
    if (op == 0 || oq == 0 || s1 == 0 || s2 == 0 || s3 == 0) return -1;
    return 1;
  }

  // Whether p lies exactly on triangle t (closed).
  bool on_triangle(const double* p, size_t t) const {
    const double* a = node(tri(t)[0]);
    const double* b = node(tri(t)[1]);
    const double* c = node(tri(t)[2]);
    if (geometry::orient3d(a, b, c, p) != 0) return false;
    for (int drop = 0; drop < 3; ++drop) {
      const int s = geometry::orient2d_projected(a, b, c, drop);
      if (s == 0) continue;
      return s * geometry::orient2d_projected(a, b, p, drop) >= 0 &&
             s * geometry::orient2d_projected(b, c, p, drop) >= 0 &&
             s * geometry::orient2d_projected(c, a, p, drop) >= 0;
    }
    return false;  // a degenerate triangle
  }

  // One ray's vote: +1 inside, -1 outside, 0 abstains, 2 on the surface.
  int vote(const double* p, const double* dir) const {
    double q[3];
    const double length = 4.0 * diagonal + 1.0;
    for (int k = 0; k < 3; ++k) q[k] = p[k] + length * dir[k];
    std::vector<uint32_t> hits;
    HitCollector collector;
    rtcInitIntersectContext(&collector.context);
    collector.context.filter = collect_hit;
    collector.hits = &hits;
    RTCRayHit rh{};
    // Start a little behind p: hits near p that float rounding would lose are kept (the
    // exact test discards those behind p).
    const double back = 1e-4 * diagonal;
    rh.ray.org_x = static_cast<float>(p[0] - center[0] - back * dir[0]);
    rh.ray.org_y = static_cast<float>(p[1] - center[1] - back * dir[1]);
    rh.ray.org_z = static_cast<float>(p[2] - center[2] - back * dir[2]);
    rh.ray.dir_x = static_cast<float>(dir[0]);
    rh.ray.dir_y = static_cast<float>(dir[1]);
    rh.ray.dir_z = static_cast<float>(dir[2]);
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(triangles, &collector.context, &rh);
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    int parity = 0;
    for (const uint32_t t : hits) {
      if (on_triangle(p, t)) return 2;
      const int c = crossing(p, q, t);
      if (c < 0) return 0;
      parity ^= c;
    }
    return parity == 1 ? 1 : -1;
  }
};

SurfaceBvh::SurfaceBvh(const double* xyz, size_t nnodes, const int32_t* tris, size_t ntris)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.xyz = xyz;
  m.tris = tris;
  m.ntris = ntris;
  if (ntris == 0 || nnodes == 0) fail(Status::kInvalidArgument, "surface BVH: empty surface");
  if (ntris > std::numeric_limits<uint32_t>::max() / 4) {
    fail(Status::kInvalidArgument, "surface BVH: too many triangles");
  }
  double lo[3], hi[3];
  node_bounds(xyz, nnodes, lo, hi);
  for (int k = 0; k < 3; ++k) m.center[k] = 0.5 * (lo[k] + hi[k]);
  m.diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                         (hi[2] - lo[2]) * (hi[2] - lo[2]));

  m.device = rtcNewDevice(nullptr);
  if (m.device == nullptr) fail(Status::kInternal, "surface BVH: cannot create an Embree device");
  rtcSetDeviceErrorFunction(m.device, record_error, &m.error);

  // Triangles, each enlarged about its centroid to cover float rounding.
  m.triangles = rtcNewScene(m.device);
  rtcSetSceneFlags(m.triangles, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION | RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  m.check("creating the triangle geometry");
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * ntris));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), ntris));
  if (vertices == nullptr || indices == nullptr) {
    rtcReleaseGeometry(geom);
    m.check("allocating the triangle buffers");
    fail(Status::kOutOfMemory, "surface BVH: cannot allocate the triangle buffers");
  }
  const double pad = 1e-6 * m.diagonal;
  for (size_t t = 0; t < ntris; ++t) {
    Vec3 c{0, 0, 0};
    for (int j = 0; j < 3; ++j) c = c + (1.0 / 3.0) * load(m.node(m.tri(t)[j]));
    for (int j = 0; j < 3; ++j) {
      const Vec3 v = load(m.node(m.tri(t)[j]));
      const Vec3 d = v - c;
      const double len = norm(d);
      const Vec3 e = len > 0 ? v + ((1e-5 * len + pad) / len) * d : v;
      vertices[9 * t + 3 * j + 0] = static_cast<float>(e.x - m.center[0]);
      vertices[9 * t + 3 * j + 1] = static_cast<float>(e.y - m.center[1]);
      vertices[9 * t + 3 * j + 2] = static_cast<float>(e.z - m.center[2]);
      indices[3 * t + j] = static_cast<unsigned>(3 * t + j);
    }
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.triangles, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(m.triangles);
  m.check("building the triangle BVH");

  // Boxes for rtcCollide, which works on user geometries.
  m.boxes = rtcNewScene(m.device);
  RTCGeometry user = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
  m.check("creating the box geometry");
  rtcSetGeometryUserPrimitiveCount(user, static_cast<unsigned>(ntris));
  rtcSetGeometryUserData(user, &m);
  rtcSetGeometryBoundsFunction(
      user,
      [](const RTCBoundsFunctionArguments* args) {
        const auto* impl = static_cast<const Impl*>(args->geometryUserPtr);
        *args->bounds_o = impl->bounds(args->primID);
      },
      nullptr);
  rtcCommitGeometry(user);
  rtcAttachGeometry(m.boxes, user);
  rtcReleaseGeometry(user);
  rtcCommitScene(m.boxes);
  m.check("building the box BVH");
}

SurfaceBvh::~SurfaceBvh() = default;

std::vector<std::pair<int32_t, int32_t>> SurfaceBvh::overlapping_pairs() const {
  // Pairs as 64-bit keys (lo << 32 | hi): sorting those is several times faster than pairs.
  struct Collected {
    std::vector<uint64_t> keys;
    std::mutex mutex;  // rtcCollide may call back from several threads
  } collected;
  collected.keys.reserve(16 * impl_->ntris);
  rtcCollide(
      impl_->boxes, impl_->boxes,
      [](void* user, RTCCollision* collisions, unsigned n) {
        auto* out = static_cast<Collected*>(user);
        std::lock_guard<std::mutex> lock(out->mutex);
        for (unsigned i = 0; i < n; ++i) {
          const uint64_t a = collisions[i].primID0, b = collisions[i].primID1;
          if (a != b) out->keys.push_back(a < b ? (a << 32 | b) : (b << 32 | a));
        }
      },
      &collected);
  impl_->check("rtcCollide");
  auto& keys = collected.keys;
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::pair<int32_t, int32_t>> pairs(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    pairs[i] = {static_cast<int32_t>(keys[i] >> 32), static_cast<int32_t>(keys[i] & 0xFFFFFFFFu)};
  }
  return pairs;
}

Side SurfaceBvh::classify(const double* p) const {
  int inside = 0, outside = 0;
  // A deterministic sequence of further directions if the fixed ones abstain.
  uint64_t state = 0x9e3779b97f4a7c15ull;
  for (int r = 0; r < 64 && inside < 3 && outside < 3; ++r) {
    double dir[3];
    if (r < kDirectionCount) {
      std::memcpy(dir, kDirections[r], sizeof(dir));
    } else {
      double len = 0;
      do {
        for (double& d : dir) {
          state = state * 6364136223846793005ull + 1442695040888963407ull;
          d = static_cast<double>(state >> 11) * 0x1.0p-52 - 1.0;
        }
        len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      } while (len < 0.1 || len > 1.0);
      for (double& d : dir) d /= len;
    }
    const int v = impl_->vote(p, dir);
    if (v == 2) return Side::kOnSurface;
    inside += v == 1;
    outside += v == -1;
  }
  return inside > outside ? Side::kInside : Side::kOutside;
}

ClosestPoint SurfaceBvh::closest(const double* p) const {
  struct Query {
    const Impl* impl;
    Vec3 p;
    ClosestPoint best;
  } state{impl_.get(), load(p), {}};
  state.best.distance = std::numeric_limits<double>::infinity();
  RTCPointQuery query{};
  query.x = static_cast<float>(p[0] - impl_->center[0]);
  query.y = static_cast<float>(p[1] - impl_->center[1]);
  query.z = static_cast<float>(p[2] - impl_->center[2]);
  query.radius = std::numeric_limits<float>::infinity();
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(
      impl_->triangles, &query, &context,
      [](RTCPointQueryFunctionArguments* args) {
        auto* s = static_cast<Query*>(args->userPtr);
        const Impl& m = *s->impl;
        const int32_t* t = m.tri(args->primID);
        const Vec3 c =
            closest_on_triangle(s->p, load(m.node(t[0])), load(m.node(t[1])), load(m.node(t[2])));
        const double d = norm(c - s->p);
        if (d < s->best.distance) {
          s->best = {d, {c.x, c.y, c.z}, static_cast<int32_t>(args->primID)};
          // Shrink the search, keeping a margin for the float BVH.
          const float r = static_cast<float>(d * (1 + 1e-5) + 2e-6 * m.diagonal);
          if (r < args->query->radius) {
            args->query->radius = r;
            return true;
          }
        }
        return false;
      },
      &state);
  impl_->check("rtcPointQuery");
  return state.best;
}

// ---------------------------------------------------------------------------------------
// TetLocator

struct TetLocator::Impl {
  const double* xyz = nullptr;
  const int32_t* tets = nullptr;
  double center[3] = {0, 0, 0};
  float pad = 0;
  std::string error;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
  const double* node(int32_t v) const { return xyz + 3 * static_cast<size_t>(v); }

  void check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code == RTC_ERROR_NONE) return;
    fail(code == RTC_ERROR_OUT_OF_MEMORY ? Status::kOutOfMemory : Status::kInternal,
         std::string("tet locator: ") + what + " failed: " + error);
  }

  // Barycentric coordinates of p in tet t, from signed sub-volumes in double precision.
  std::array<double, 4> bary(const double* p, size_t t) const {
    const int32_t* v = tets + 4 * t;
    const double* a = node(v[0]);
    const double* b = node(v[1]);
    const double* c = node(v[2]);
    const double* d = node(v[3]);
    const double total = tetmesh::orient3d(a, b, c, d);
    if (total == 0) return {-1, -1, -1, -1};  // flat tet: contains nothing
    return {tetmesh::orient3d(p, b, c, d) / total, tetmesh::orient3d(a, p, c, d) / total,
            tetmesh::orient3d(a, b, p, d) / total, tetmesh::orient3d(a, b, c, p) / total};
  }
};

TetLocator::TetLocator(const double* xyz, size_t nnodes, const int32_t* tets, size_t ntets)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.xyz = xyz;
  m.tets = tets;
  if (ntets == 0 || nnodes == 0) fail(Status::kInvalidArgument, "tet locator: empty mesh");
  if (ntets > std::numeric_limits<uint32_t>::max() / 4) {
    fail(Status::kInvalidArgument, "tet locator: too many tets");
  }
  double lo[3], hi[3];
  node_bounds(xyz, nnodes, lo, hi);
  double diagonal = 0;
  for (int k = 0; k < 3; ++k) {
    m.center[k] = 0.5 * (lo[k] + hi[k]);
    diagonal += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  m.pad = static_cast<float>(1e-6 * std::sqrt(diagonal)) + 1e-30f;
  m.device = rtcNewDevice(nullptr);
  if (m.device == nullptr) fail(Status::kInternal, "tet locator: cannot create an Embree device");
  rtcSetDeviceErrorFunction(m.device, record_error, &m.error);
  m.scene = rtcNewScene(m.device);
  RTCGeometry user = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
  m.check("creating the tet geometry");
  rtcSetGeometryUserPrimitiveCount(user, static_cast<unsigned>(ntets));
  rtcSetGeometryUserData(user, &m);
  rtcSetGeometryBoundsFunction(
      user,
      [](const RTCBoundsFunctionArguments* args) {
        const auto* impl = static_cast<const Impl*>(args->geometryUserPtr);
        const int32_t* v = impl->tets + 4 * static_cast<size_t>(args->primID);
        float lo_f[3], hi_f[3];
        for (int k = 0; k < 3; ++k) {
          double l = impl->node(v[0])[k], h = l;
          for (int j = 1; j < 4; ++j) {
            l = std::min(l, impl->node(v[j])[k]);
            h = std::max(h, impl->node(v[j])[k]);
          }
          lo_f[k] = static_cast<float>(l - impl->center[k]) - impl->pad;
          hi_f[k] = static_cast<float>(h - impl->center[k]) + impl->pad;
        }
        RTCBounds* b = args->bounds_o;
        b->lower_x = lo_f[0];
        b->lower_y = lo_f[1];
        b->lower_z = lo_f[2];
        b->upper_x = hi_f[0];
        b->upper_y = hi_f[1];
        b->upper_z = hi_f[2];
      },
      nullptr);
  rtcCommitGeometry(user);
  rtcAttachGeometry(m.scene, user);
  rtcReleaseGeometry(user);
  rtcCommitScene(m.scene);
  m.check("building the tet BVH");
}

TetLocator::~TetLocator() = default;

TetHit TetLocator::locate(const double* p, double tolerance) const {
  struct Query {
    const Impl* impl;
    const double* p;
    TetHit best;
    double best_min;
  } state{impl_.get(), p, {}, -std::numeric_limits<double>::infinity()};
  RTCPointQuery query{};
  query.x = static_cast<float>(p[0] - impl_->center[0]);
  query.y = static_cast<float>(p[1] - impl_->center[1]);
  query.z = static_cast<float>(p[2] - impl_->center[2]);
  query.radius = impl_->pad;  // covers the rounding of the query point
  query.time = 0.0f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(
      impl_->scene, &query, &context,
      [](RTCPointQueryFunctionArguments* args) {
        auto* s = static_cast<Query*>(args->userPtr);
        if (s->best_min >= 0) return false;  // already inside one
        const std::array<double, 4> b = s->impl->bary(s->p, args->primID);
        const double lowest = std::min({b[0], b[1], b[2], b[3]});
        if (lowest > s->best_min) {
          s->best_min = lowest;
          s->best = {static_cast<int32_t>(args->primID), b};
        }
        return false;
      },
      &state);
  impl_->check("rtcPointQuery");
  if (state.best_min < -tolerance) return {};
  return state.best;
}

}  // namespace tetmesh::locate
