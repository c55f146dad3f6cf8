// The only translation unit that includes OpenVDB.
#include "sizing/vdb_sizing.hpp"

// tetmesh_core is built with hidden visibility; OpenVDB's templates must keep default
// visibility, or their static members get a second, uninitialized copy here and
// openvdb::initialize() crashes (libtetmesh.so's version script still exports only tetmesh_*).
#pragma GCC visibility push(default)
#include <openvdb/io/File.h>
#include <openvdb/math/Maps.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#pragma GCC visibility pop

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "common/status.hpp"
#include "common/thread_count.hpp"
#include "sizing/cone_field.hpp"
#include "sizing/rasterize.hpp"

namespace tetmesh::sizing {
namespace {

using Accessor = openvdb::tree::ValueAccessor<const openvdb::FloatTree, /*IsSafe=*/false>;

std::atomic<uint64_t> g_next_id{1};

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

std::string coord_text(const openvdb::Coord& c) {
  std::ostringstream s;
  s << "(" << c.x() << ", " << c.y() << ", " << c.z() << ")";
  return s.str();
}

bool valid_size(double h) { return std::isfinite(h) && h > 0.0; }

// Multi-level fields interpolate on voxels of h / (2 r) to h / r (r = this), so their
// trilinear error stays a small part of h while the voxel count per surface triangle stays
// small (r = 2 gave 85 voxels a triangle on S09, 8 times r = 1's).
constexpr double kVoxelsPerSize = 1.5;

}  // namespace

struct VdbSizing::Impl {
  openvdb::FloatGrid::Ptr grid;
  double dx = 1.0;
  double offset[3] = {0.0, 0.0, 0.0};
  double hmin = 0.0, hmax = 0.0, hgrad = 0.0;
  double box_lo[3] = {0, 0, 0}, box_hi[3] = {0, 0, 0};  // the graded box, index space
  double slope = 0.0;  // (hgrad - 1) * dx per index unit, 0 when ungraded
  uint64_t id = 0;
  int64_t voxel_budget = 0;
  // A multi-level field (from_surface): levels[l] has voxel size dx * 2^l on the lattice
  // through the world origin (level l's voxel i is level l - 1's voxel 2i) and holds the
  // corners of every cell that level interpolates. grid is levels[0]; empty for one grid.
  std::vector<openvdb::FloatGrid::Ptr> levels;

  // World point to index space, or false when it is not finite or absurdly far away.
  bool to_index(const double p[3], openvdb::Vec3R& x) const {
    for (int a = 0; a < 3; ++a) {
      const double v = (p[a] - offset[a]) / dx;
      if (!(std::fabs(v) < 1073741824.0)) return false;
      x[a] = v;
    }
    return true;
  }
  double sample(const Accessor& accessor, const double p[3]) const {
    openvdb::Vec3R x;
    if (!to_index(p, x)) return hmax;
    // Outside the graded box the field keeps growing from the box's boundary at the
    // gradation rate, up to hmax, instead of jumping to hmax.
    double outside = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double c = std::clamp(x[a], box_lo[a], box_hi[a]);
      outside += (x[a] - c) * (x[a] - c);
      x[a] = c;
    }
    const double h = openvdb::tools::BoxSampler::sample(accessor, x);
    if (outside == 0.0) return h;
    return slope > 0.0 ? std::min(hmax, h + slope * std::sqrt(outside)) : hmax;
  }
};

namespace {

using Accessors = std::vector<Accessor>;

Accessors accessors_of(const std::vector<openvdb::FloatGrid::Ptr>& levels) {
  Accessors out;
  out.reserve(levels.size());
  for (const auto& g : levels) out.emplace_back(g->constTree());
  return out;
}

// The 8 corner values of the cell with lower corner c on one level; false when one is not
// stored. A cell inside one leaf node (most cells) is read from the leaf directly.
bool cell_corners(const Accessor& acc, const openvdb::Coord& c, float v[8]) {
  using Leaf = openvdb::FloatTree::LeafNodeType;
  constexpr int32_t kLast = Leaf::DIM - 1;
  if ((c[0] & kLast) != kLast && (c[1] & kLast) != kLast && (c[2] & kLast) != kLast) {
    if (const Leaf* leaf = acc.probeConstLeaf(c)) {
      for (int corner = 0; corner < 8; ++corner) {
        const openvdb::Index at = Leaf::coordToOffset(
            openvdb::Coord(c[0] + (corner & 1), c[1] + ((corner >> 1) & 1), c[2] + (corner >> 2)));
        if (!leaf->isValueOn(at)) return false;
        v[corner] = leaf->getValue(at);
      }
      return true;
    }
  }
  for (int corner = 0; corner < 8; ++corner) {
    const openvdb::Coord q(c[0] + (corner & 1), c[1] + ((corner >> 1) & 1), c[2] + (corner >> 2));
    if (!acc.probeValue(q, v[corner])) return false;
  }
  return true;
}

// The finest level whose cell around p has all 8 corners stored, interpolated there; hmax
// where no level has the cell (the field is capped there). The level is the first one where
// the cell's lower corner is stored, which holds from some level up (the levels are nested,
// see build_levels), then confirmed on the 8 corners. `level_hint` (the level the caller's
// previous point started from, updated here) is tried first: nearby points share it, so
// most lookups probe two levels instead of a binary search's four or five.
double sample_levels(const VdbSizing::Impl& impl, const Accessors& acc, const double p[3],
                     int& level_hint) {
  double x0[3];
  for (int a = 0; a < 3; ++a) {
    x0[a] = p[a] / impl.dx;
    if (!(std::fabs(x0[a]) < 1073741824.0)) return impl.hmax;
  }
  const int nlevels = static_cast<int>(acc.size());
  auto index_at = [&](int l, double x[3], openvdb::Coord& c) {
    const double scale = std::ldexp(1.0, -l);
    for (int a = 0; a < 3; ++a) {
      x[a] = x0[a] * scale;
      c[a] = static_cast<int32_t>(std::floor(x[a]));
    }
  };
  auto lower_corner_on = [&](int l) {
    double x[3];
    openvdb::Coord c;
    index_at(l, x, c);
    return acc[l].isValueOn(c);
  };
  int lo = 0, hi = nlevels;
  if (level_hint >= 0 && level_hint < nlevels) {
    // Narrow [lo, hi) around the hint; the binary search below finishes the job.
    if (lower_corner_on(level_hint)) {
      hi = level_hint;
      if (level_hint == 0 || !lower_corner_on(level_hint - 1))
        lo = level_hint;
      else
        hi = level_hint - 1;
    } else {
      lo = level_hint + 1;
    }
  }
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (lower_corner_on(mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  level_hint = lo;
  for (int l = lo; l < nlevels; ++l) {
    double x[3];
    openvdb::Coord c;
    index_at(l, x, c);
    float v[8];
    if (!cell_corners(acc[l], c, v)) continue;
    const double u = x[0] - c[0], w = x[1] - c[1], t = x[2] - c[2];
    auto lerp = [](double a, double b, double f) { return a + (b - a) * f; };
    const double y0 = lerp(lerp(v[0], v[1], u), lerp(v[2], v[3], u), w);
    const double y1 = lerp(lerp(v[4], v[5], u), lerp(v[6], v[7], u), w);
    return lerp(y0, y1, t);
  }
  return impl.hmax;
}

// Levels with fewer parents than this are evaluated on the calling thread alone.
constexpr size_t kParallelParents = 4096;

// Threads for the level evaluation: the requested count, or the machine's cores, at most 8.
size_t build_threads(int requested) {
  if (requested > 0) return static_cast<size_t>(requested);
  return static_cast<size_t>(std::min(resolve_thread_count(0), 8));
}

struct LatticePoint {
  int32_t i, j, k;
  int32_t source;  // the cone that gave its value: the search hint for its children
  float h;         // min(hmax, c)
};

// Fills impl.levels from the exact field c (cone_field.hpp, capped at hmax) with voxels of
// h / (2 r) to h / r: level l covers (stores every cell corner of) the points where
// c < T_l, T_l = 2 r dx_l below the top level and hmax at the top. A corner is stored when
// c < T_l + slope sqrt(3) dx_l; its parent (its voxel on level l + 1, within sqrt(3) dx_l)
// is then stored on level l + 1, so the levels are found top-down, evaluating only the 8
// children of stored voxels, at a cost in proportion to the stored voxels, not the box.
void build_levels(VdbSizing::Impl& impl, const ConeField& cone, double hmax, double r,
                  int64_t max_voxels, int requested_threads) {
  const double k = cone.slope();
  double dx0 = cone.smallest() / r;
  double extent = 0.0;
  const double reach = (hmax - cone.smallest()) / k;  // beyond it every cone exceeds hmax
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = cone.lo()[a] - reach;
    hi[a] = cone.hi()[a] + reach;
    extent = std::max({extent, std::fabs(lo[a]), std::fabs(hi[a])});
  }
  dx0 = std::max(dx0, extent / 536870912.0);  // lattice indices within 2^29
  int top = 0;
  while (2.0 * r * std::ldexp(dx0, top) < hmax) ++top;
  auto dx_of = [&](int l) { return std::ldexp(dx0, l); };
  auto threshold = [&](int l) {
    const double t = l >= top ? hmax : 2.0 * r * dx_of(l);
    return t + 1.01 * k * std::sqrt(3.0) * dx_of(l);
  };
  auto points_in_box = [&](int l) {
    double n = 1.0;
    for (int a = 0; a < 3; ++a)
      n *= std::floor(hi[a] / dx_of(l)) - std::floor(lo[a] / dx_of(l)) + 2.0;
    return n;
  };
  int scan = top;
  while (points_in_box(scan) > 32768.0) ++scan;
  std::vector<LatticePoint> current;  // the coarsest level: every lattice point of the box
  {
    const double d = dx_of(scan);
    int32_t first[3], last[3];
    for (int a = 0; a < 3; ++a) {
      first[a] = static_cast<int32_t>(std::floor(lo[a] / d));
      last[a] = static_cast<int32_t>(std::floor(hi[a] / d)) + 1;
    }
    int32_t hint = -1;
    const double bound = threshold(scan);
    for (int32_t z = first[2]; z <= last[2]; ++z)
      for (int32_t y = first[1]; y <= last[1]; ++y)
        for (int32_t x = first[0]; x <= last[0]; ++x) {
          const double p[3] = {x * d, y * d, z * d};
          int32_t which = -1;
          const double c = cone.value(p, bound, hint, &which);
          if (c < bound) {
            current.push_back({x, y, z, which, static_cast<float>(std::min(hmax, c))});
            hint = which;
          }
        }
  }
  // A voxel stores the least c can be within its dual cell (radius sqrt(3)/2 voxels), as
  // the dense box's min-splat did, so interpolation does not overshoot the surface's sizes.
  const double lowest = impl.hmin;
  auto stored = [&](double c, int l) {
    return static_cast<float>(
        std::max(lowest, std::min(hmax, c) - 0.5 * k * std::sqrt(3.0) * dx_of(l)));
  };
  for (LatticePoint& q : current) q.h = stored(q.h, scan);
  impl.levels.assign(static_cast<size_t>(top) + 1, nullptr);
  for (int l = scan;; --l) {
    if (l <= top) {
      auto grid = openvdb::FloatGrid::create(static_cast<float>(hmax));
      grid->setTransform(openvdb::math::Transform::createLinearTransform(dx_of(l)));
      grid->setName("size");
      auto acc = grid->getAccessor();
      for (const LatticePoint& q : current) acc.setValue(openvdb::Coord(q.i, q.j, q.k), q.h);
      impl.levels[l] = grid;
    }
    if (l == 0) break;
    const double d = dx_of(l - 1), bound = threshold(l - 1);
    // A child's value depends on its parent only (the parent's source is the hint), so the
    // parents are cut into contiguous chunks, one a thread, and the chunks' children are
    // concatenated in order: the same level for any thread count.
    auto children = [&](size_t begin, size_t end, std::vector<LatticePoint>& out) {
      for (size_t i = begin; i < end; ++i) {
        const LatticePoint& q = current[i];
        for (int c = 0; c < 8; ++c) {
          const int32_t x = 2 * q.i + (c & 1), y = 2 * q.j + ((c >> 1) & 1), z = 2 * q.k + (c >> 2);
          const double p[3] = {x * d, y * d, z * d};
          int32_t which = -1;
          const double h = cone.value(p, bound, q.source, &which);
          if (h < bound) out.push_back({x, y, z, which, stored(h, l - 1)});
        }
      }
    };
    const size_t threads =
        current.size() >= kParallelParents ? build_threads(requested_threads) : 1;
    std::vector<std::vector<LatticePoint>> parts(threads);
    {
      // An exception (out of memory) in a worker is carried to this thread, never let out
      // of the thread (that would terminate the process).
      std::vector<std::exception_ptr> errors(threads);
      auto chunk = [&](size_t w) {
        try {
          children(current.size() * w / threads, current.size() * (w + 1) / threads, parts[w]);
        } catch (...) {
          errors[w] = std::current_exception();
        }
      };
      std::vector<std::thread> workers;
      try {
        for (size_t w = 1; w < threads; ++w) workers.emplace_back(chunk, w);
      } catch (...) {
        // No thread could be started: the chunks left run here.
        for (size_t w = workers.size() + 1; w < threads; ++w) chunk(w);
      }
      chunk(0);
      for (std::thread& t : workers) t.join();
      for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    }
    std::vector<LatticePoint> next = std::move(parts[0]);
    for (size_t w = 1; w < threads; ++w) next.insert(next.end(), parts[w].begin(), parts[w].end());
    if (static_cast<int64_t>(next.size()) > max_voxels)
      fail(Status::kInvalidArgument,
           "sizing: level " + std::to_string(l - 1) + " of the surface field (voxel size " +
               std::to_string(d) + ") needs " + std::to_string(next.size()) +
               " voxels, more than max_voxels = " + std::to_string(max_voxels) +
               "; raise hmin or max_voxels");
    current.swap(next);
  }
  impl.dx = dx0;
  impl.grid = impl.levels[0];
}

}  // namespace

VdbSizing::VdbSizing(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VdbSizing::~VdbSizing() = default;

std::shared_ptr<const VdbSizing> VdbSizing::from_dense(DenseField field, SizingParams params) {
  validate(params);
  const size_t n = field.count();
  if (n == 0 || field.values.size() != n)
    fail(Status::kInvalidArgument, "sizing: the dense box is empty or its value count is wrong");
  float top = 0.0f;
  for (size_t v = 0; v < n; ++v) {
    if (!valid_size(field.values[v])) {
      const int64_t i = static_cast<int64_t>(v) % field.dims[0];
      const int64_t j = (static_cast<int64_t>(v) / field.dims[0]) % field.dims[1];
      const int64_t k = static_cast<int64_t>(v) / (field.dims[0] * field.dims[1]);
      fail(Status::kInvalidArgument,
           "sizing: voxel (" + std::to_string(field.lo[0] + i) + ", " +
               std::to_string(field.lo[1] + j) + ", " + std::to_string(field.lo[2] + k) +
               ") has size " + std::to_string(field.values[v]) + "; sizes must be finite and > 0");
    }
    top = std::max(top, field.values[v]);
  }
  if (params.hmax == 0.0) params.hmax = std::max<double>(top, params.hmin);
  const auto lo_clamp = static_cast<float>(params.hmin);
  const auto hi_clamp = static_cast<float>(params.hmax);
  for (float& h : field.values) h = std::clamp(h, lo_clamp, hi_clamp);
  if (params.grade) grade(field, params.hgrad);

  auto impl = std::make_unique<Impl>();
  impl->dx = field.voxel_size;
  for (int a = 0; a < 3; ++a) impl->offset[a] = field.offset[a];
  impl->hmax = hi_clamp;
  impl->hgrad = params.grade ? params.hgrad : std::numeric_limits<double>::infinity();
  impl->slope = params.grade ? (params.hgrad - 1.0) * field.voxel_size : 0.0;
  for (int a = 0; a < 3; ++a) {
    impl->box_lo[a] = static_cast<double>(field.lo[a]);
    impl->box_hi[a] = static_cast<double>(field.lo[a] + field.dims[a] - 1);
  }
  impl->id = g_next_id.fetch_add(1);
  try {
    impl->grid = openvdb::FloatGrid::create(hi_clamp);
    openvdb::math::Transform::Ptr xform =
        openvdb::math::Transform::createLinearTransform(field.voxel_size);
    if (field.offset[0] != 0.0 || field.offset[1] != 0.0 || field.offset[2] != 0.0)
      xform->postTranslate(openvdb::Vec3d(field.offset[0], field.offset[1], field.offset[2]));
    impl->grid->setTransform(xform);
    impl->grid->setName("size");
    float smallest = hi_clamp;
    openvdb::FloatGrid::Accessor accessor = impl->grid->getAccessor();
    for (int64_t k = 0; k < field.dims[2]; ++k)
      for (int64_t j = 0; j < field.dims[1]; ++j)
        for (int64_t i = 0; i < field.dims[0]; ++i) {
          const float h = field.values[field.index(i, j, k)];
          if (h >= hi_clamp) continue;
          smallest = std::min(smallest, h);
          accessor.setValue(openvdb::Coord(static_cast<int32_t>(field.lo[0] + i),
                                           static_cast<int32_t>(field.lo[1] + j),
                                           static_cast<int32_t>(field.lo[2] + k)),
                            h);
        }
    impl->hmin = smallest;
  } catch (const std::bad_alloc&) {
    fail(Status::kOutOfMemory, "sizing: out of memory while building the grid");
  } catch (const openvdb::Exception& e) {
    fail(Status::kInternal, std::string("sizing: OpenVDB: ") + e.what());
  }
  return std::shared_ptr<const VdbSizing>(new VdbSizing(std::move(impl)));
}

std::shared_ptr<const VdbSizing> VdbSizing::from_surface(const double* xyz, size_t nnodes,
                                                         const int32_t* tris, size_t ntris,
                                                         SizingParams params) {
  if (!params.multi_level || !params.grade || params.hgrad == 1.0 || params.voxel_size > 0.0) {
    DenseField field = rasterize_surface(xyz, nnodes, tris, ntris, params);
    return from_dense(std::move(field), params);
  }
  validate(params);
  if (ntris == 0) fail(Status::kInvalidArgument, "sizing: the surface has no triangles");
  std::vector<ConeField::Source> sources;
  {
    // hmax defaults to max(bbox diagonal / 5, largest local edge length).
    const std::vector<double> local = node_edge_lengths(xyz, nnodes, tris, ntris);
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    double largest = 0.0;
    for (size_t v = 0; v < nnodes; ++v) {
      if (!(local[v] > 0.0)) continue;
      largest = std::max(largest, local[v]);
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(xyz[3 * v + a]))
          fail(Status::kInvalidArgument, "sizing: coordinate " + std::to_string(a) + " of point " +
                                             std::to_string(v) + " is not finite");
        lo[a] = std::min(lo[a], xyz[3 * v + a]);
        hi[a] = std::max(hi[a], xyz[3 * v + a]);
      }
    }
    if (!(largest > 0.0)) fail(Status::kInvalidArgument, "sizing: every surface edge has length 0");
    const double diagonal =
        std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (params.hmax == 0.0) params.hmax = std::max(diagonal / 5.0, std::max(largest, params.hmin));
    sources = surface_sources(xyz, nnodes, tris, ntris, params.hmin, params.hmax);
  }
  const double slope = params.hgrad - 1.0;
  auto impl = std::make_unique<Impl>();
  impl->hmax = params.hmax;
  impl->hgrad = params.hgrad;
  impl->slope = slope;
  impl->voxel_budget = params.max_voxels;
  impl->id = g_next_id.fetch_add(1);
  try {
    const ConeField cone(std::move(sources), slope);
    impl->hmin = std::max(params.hmin, std::min(cone.smallest(), params.hmax));
    build_levels(*impl, cone, params.hmax, kVoxelsPerSize, params.max_voxels, params.threads);
  } catch (const std::bad_alloc&) {
    fail(Status::kOutOfMemory, "sizing: out of memory while building the grid");
  } catch (const openvdb::Exception& e) {
    fail(Status::kInternal, std::string("sizing: OpenVDB: ") + e.what());
  }
  return std::shared_ptr<const VdbSizing>(new VdbSizing(std::move(impl)));
}

std::shared_ptr<const VdbSizing> VdbSizing::from_points(const double* xyz, const double* sizes,
                                                        size_t npoints, SizingParams params) {
  DenseField field = rasterize_points(xyz, sizes, npoints, params);
  return from_dense(std::move(field), params);
}

std::shared_ptr<const VdbSizing> VdbSizing::read(const std::string& path, SizingParams params) {
  validate(params);
  initialize_openvdb();
  auto bad = [&path](const std::string& what) { fail(Status::kIoError, path + ": " + what); };
  openvdb::GridBase::Ptr base;
  double file_hgrad = std::numeric_limits<double>::infinity();
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);
    if (!file.hasGrid("size")) {
      std::string names;
      for (auto it = file.beginName(); it != file.endName(); ++it)
        names += (names.empty() ? "" : ", ") + ("'" + it.gridName() + "'");
      file.close();
      bad("no grid named 'size' (the file has " + (names.empty() ? "no grids" : names) + ")");
    }
    base = file.readGrid("size");
    file.close();
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(Status::kOutOfMemory, path + ": out of memory while reading");
  } catch (const std::exception& e) {
    bad(std::string("cannot read as a .vdb file (") + e.what() + ")");
  }
  openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) bad("grid 'size' holds " + base->valueType() + " values, not float");
  const openvdb::math::Transform& xform = grid->transform();
  const openvdb::Name map = xform.mapType();
  if (map != openvdb::math::UniformScaleMap::mapType() &&
      map != openvdb::math::UniformScaleTranslateMap::mapType())
    bad("grid 'size' has a " + map +
        " transform; only uniform scale and translation are supported");
  if (auto meta = grid->getMetadata<openvdb::DoubleMetadata>("hgrad")) file_hgrad = meta->value();
  if (auto levels = grid->getMetadata<openvdb::Int32Metadata>("levels")) {
    // A multi-level field written by write(): already graded, read back as it was.
    auto impl = std::make_unique<Impl>();
    impl->dx = xform.voxelSize()[0];
    impl->hmax = grid->background();
    impl->hgrad = file_hgrad;
    impl->slope = std::isfinite(file_hgrad) ? file_hgrad - 1.0 : 0.0;
    auto hmin_meta = grid->getMetadata<openvdb::DoubleMetadata>("hmin");
    impl->hmin = hmin_meta ? hmin_meta->value() : 0.0;
    impl->voxel_budget = params.max_voxels;
    impl->id = g_next_id.fetch_add(1);
    impl->levels.push_back(grid);
    try {
      openvdb::io::File file(path);
      file.open(false);
      for (int32_t l = 1; l < levels->value(); ++l) {
        const std::string name = "size_level_" + std::to_string(l);
        if (!file.hasGrid(name)) bad("multi-level field without grid '" + name + "'");
        auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(name));
        if (!g || std::fabs(g->transform().voxelSize()[0] - std::ldexp(impl->dx, l)) >
                      1e-9 * std::ldexp(impl->dx, l))
          bad("grid '" + name + "' is not a float grid of voxel size 2^" + std::to_string(l) +
              " times level 0's");
        impl->levels.push_back(g);
      }
      file.close();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      bad(std::string("cannot read the levels (") + e.what() + ")");
    }
    impl->grid = impl->levels[0];
    return std::shared_ptr<const VdbSizing>(new VdbSizing(std::move(impl)));
  }

  const double background = grid->background();
  if (!valid_size(background))
    bad("grid 'size' has background " + std::to_string(background) +
        "; sizes must be finite and > 0");
  float smallest = static_cast<float>(background);
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    if (!valid_size(*it))
      bad("grid 'size' has value " + std::to_string(*it) + " at voxel " +
          coord_text(it.getCoord()) + "; sizes must be finite and > 0");
    smallest = std::min(smallest, *it);
  }

  DenseField field;
  field.voxel_size = xform.voxelSize()[0];
  const openvdb::Vec3d origin = xform.indexToWorld(openvdb::Vec3d(0.0, 0.0, 0.0));
  for (int a = 0; a < 3; ++a) field.offset[a] = origin[a];
  if (params.hmax == 0.0) params.hmax = std::max(background, params.hmin);
  openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
  if (box.empty()) box = openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(0));
  auto meta_lo = grid->getMetadata<openvdb::Vec3IMetadata>("graded_box_min");
  auto meta_hi = grid->getMetadata<openvdb::Vec3IMetadata>("graded_box_max");
  const bool has_box = meta_lo && meta_hi;
  if (has_box) {
    const openvdb::Vec3i a = meta_lo->value(), b = meta_hi->value();
    if (!(a[0] <= b[0] && a[1] <= b[1] && a[2] <= b[2]))
      bad("grid 'size' has an empty graded_box_min/max");
    box.expand(openvdb::CoordBBox(openvdb::Coord(a), openvdb::Coord(b)));
  }
  // Grading can lower values up to (hmax - smallest) / slope voxels away from the data.
  int64_t margin = has_box ? 0 : 1;
  if (params.grade) {
    const double slope = (params.hgrad - 1.0) * field.voxel_size;
    const double reach = slope > 0.0 ? (params.hmax - smallest) / slope : 1e18;
    margin = static_cast<int64_t>(std::min(1e9, std::ceil(std::max(0.0, reach)))) + 1;
  }
  auto voxels_with = [&box](int64_t m) {
    double count = 1.0;
    for (int a = 0; a < 3; ++a) count *= static_cast<double>(box.dim()[a]) + 2.0 * m;
    return count;
  };
  const auto budget = static_cast<double>(params.max_voxels);
  if (voxels_with(0) > budget)
    bad("grid 'size' spans " + std::to_string(static_cast<int64_t>(voxels_with(0))) +
        " voxels, more than max_voxels = " + std::to_string(params.max_voxels));
  while (margin > 0 && voxels_with(margin) > budget) margin = margin * 9 / 10;
  for (int a = 0; a < 3; ++a) {
    field.lo[a] = static_cast<int64_t>(box.min()[a]) - margin;
    field.dims[a] = static_cast<int64_t>(box.dim()[a]) + 2 * margin;
  }
  field.values.assign(field.count(), static_cast<float>(params.hmax));
  for (auto it = grid->cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox cells;
    it.getBoundingBox(cells);  // one voxel, or a whole active tile
    for (auto c = cells.begin(); c; ++c)
      field.values[field.index((*c)[0] - field.lo[0], (*c)[1] - field.lo[1],
                               (*c)[2] - field.lo[2])] = *it;
  }
  grid.reset();
  base.reset();
  std::shared_ptr<const VdbSizing> result;
  try {
    result = from_dense(std::move(field), params);
  } catch (const Error& e) {
    bad(e.what());
  }
  if (!params.grade && std::isfinite(file_hgrad) && file_hgrad >= 1.0) {
    result->impl_->hgrad = file_hgrad;
    result->impl_->slope = (file_hgrad - 1.0) * result->impl_->dx;
  }
  return result;
}

void VdbSizing::write(const std::string& path) const {
  initialize_openvdb();
  try {
    openvdb::GridPtrVec grids;
    if (!impl_->levels.empty()) {
      // A multi-level field is written level by level ("size" is level 0, then
      // "size_level_1", ...), so that read() gives back the same field.
      for (size_t l = 0; l < impl_->levels.size(); ++l) {
        openvdb::FloatGrid::Ptr copy = impl_->levels[l]->deepCopy();
        copy->setName(l == 0 ? "size" : "size_level_" + std::to_string(l));
        if (l == 0) {
          copy->insertMeta("levels",
                           openvdb::Int32Metadata(static_cast<int32_t>(impl_->levels.size())));
          copy->insertMeta("hmin", openvdb::DoubleMetadata(impl_->hmin));
          copy->insertMeta("hgrad", openvdb::DoubleMetadata(impl_->hgrad));
        }
        grids.push_back(copy);
      }
    } else {
      openvdb::FloatGrid::Ptr copy = impl_->grid->deepCopy();
      copy->insertMeta("hmin", openvdb::DoubleMetadata(impl_->hmin));
      if (std::isfinite(impl_->hgrad))
        copy->insertMeta("hgrad", openvdb::DoubleMetadata(impl_->hgrad));
      // The graded box, so that a reader extends the field beyond it the same way.
      openvdb::Vec3i lo, hi;
      for (int a = 0; a < 3; ++a) {
        lo[a] = static_cast<int32_t>(impl_->box_lo[a]);
        hi[a] = static_cast<int32_t>(impl_->box_hi[a]);
      }
      copy->insertMeta("graded_box_min", openvdb::Vec3IMetadata(lo));
      copy->insertMeta("graded_box_max", openvdb::Vec3IMetadata(hi));
      grids.push_back(copy);
    }
    openvdb::io::File file(path);
    file.write(grids);
    file.close();
  } catch (const std::bad_alloc&) {
    fail(Status::kOutOfMemory, path + ": out of memory while writing");
  } catch (const std::exception& e) {
    fail(Status::kIoError, path + ": cannot write the .vdb file (" + e.what() + ")");
  }
}

double VdbSizing::size_at(const double p[3]) const {
  struct Cached {
    uint64_t id = 0;
    std::optional<Accessor> accessor;
    Accessors levels;
    int level_hint = -1;
  };
  thread_local Cached cached;
  if (cached.id != impl_->id) {
    cached.accessor.emplace(impl_->grid->constTree());
    cached.levels = accessors_of(impl_->levels);
    cached.id = impl_->id;
    cached.level_hint = -1;
  }
  if (!impl_->levels.empty()) return sample_levels(*impl_, cached.levels, p, cached.level_hint);
  return impl_->sample(*cached.accessor, p);
}

double VdbSizing::size_at_uncached(const double p[3]) const {
  int level_hint = -1;
  if (!impl_->levels.empty())
    return sample_levels(*impl_, accessors_of(impl_->levels), p, level_hint);
  const Accessor accessor(impl_->grid->constTree());
  return impl_->sample(accessor, p);
}

void VdbSizing::evaluate(size_t n, const double* xyz, double* h) const {
  if (!impl_->levels.empty()) {
    const Accessors acc = accessors_of(impl_->levels);
    int level_hint = -1;
    for (size_t i = 0; i < n; ++i) h[i] = sample_levels(*impl_, acc, xyz + 3 * i, level_hint);
    return;
  }
  const Accessor accessor(impl_->grid->constTree());
  for (size_t i = 0; i < n; ++i) h[i] = impl_->sample(accessor, xyz + 3 * i);
}

double VdbSizing::hmin() const { return impl_->hmin; }
double VdbSizing::hmax() const { return impl_->hmax; }
double VdbSizing::hgrad() const { return impl_->hgrad; }
double VdbSizing::voxel_size() const { return impl_->dx; }
size_t VdbSizing::active_voxels() const {
  if (impl_->levels.empty()) return static_cast<size_t>(impl_->grid->activeVoxelCount());
  size_t n = 0;
  for (const auto& g : impl_->levels) n += static_cast<size_t>(g->activeVoxelCount());
  return n;
}
size_t VdbSizing::levels() const { return std::max<size_t>(1, impl_->levels.size()); }

std::vector<Voxel> VdbSizing::voxels() const {
  std::vector<Voxel> out;
  out.reserve(active_voxels());
  for (auto it = impl_->grid->cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox cells;
    it.getBoundingBox(cells);
    for (auto c = cells.begin(); c; ++c) out.push_back({(*c)[0], (*c)[1], (*c)[2], *it});
  }
  std::sort(out.begin(), out.end(), [](const Voxel& a, const Voxel& b) {
    return std::tie(a.i, a.j, a.k) < std::tie(b.i, b.j, b.k);
  });
  return out;
}

namespace detail {

template <typename GridT>
void write_grid_of(const std::string& path, const std::string& name,
                   const std::vector<Voxel>& voxels, float background, double voxel_size,
                   bool sheared) {
  using V = typename GridT::ValueType;
  typename GridT::Ptr grid = GridT::create(static_cast<V>(background));
  grid->setName(name);
  if (sheared) {
    openvdb::Mat4d m = openvdb::Mat4d::identity();
    m.setToScale(openvdb::Vec3d(voxel_size, 2.0 * voxel_size, voxel_size));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  } else {
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size));
  }
  auto accessor = grid->getAccessor();
  for (const Voxel& v : voxels)
    accessor.setValue(openvdb::Coord(v.i, v.j, v.k), static_cast<V>(v.h));
  openvdb::GridPtrVec grids{grid};
  openvdb::io::File file(path);
  file.write(grids);
  file.close();
}

void write_test_grid(const std::string& path, const std::string& name, GridKind kind,
                     const std::vector<Voxel>& voxels, float background, double voxel_size) {
  initialize_openvdb();
  switch (kind) {
    case GridKind::kFloat:
      return write_grid_of<openvdb::FloatGrid>(path, name, voxels, background, voxel_size, false);
    case GridKind::kDouble:
      return write_grid_of<openvdb::DoubleGrid>(path, name, voxels, background, voxel_size, false);
    case GridKind::kInt32:
      return write_grid_of<openvdb::Int32Grid>(path, name, voxels, background, voxel_size, false);
    case GridKind::kFloatSheared:
      return write_grid_of<openvdb::FloatGrid>(path, name, voxels, background, voxel_size, true);
  }
}

}  // namespace detail
}  // namespace tetmesh::sizing
