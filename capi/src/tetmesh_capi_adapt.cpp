// C API: adaptation to a sizing field (core/adapt), origins of the adapted mesh, size
// conformity, and the sizing fields made from solver data (nodal sizes, a callback).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "adapt/adapt.hpp"
#include "adapt/conformity.hpp"
#include "adapt/solver_sizing.hpp"
#include "capi_internal.hpp"
#include "capi_sizing.hpp"
#include "io/mesh_io.hpp"

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::require;

namespace {

static_assert(static_cast<int>(tetmesh::adapt::AdaptStop::kConverged) == TETMESH_ADAPT_CONVERGED);
static_assert(static_cast<int>(tetmesh::adapt::AdaptStop::kStalled) == TETMESH_ADAPT_STALLED);
static_assert(static_cast<int>(tetmesh::adapt::AdaptStop::kPassLimit) == TETMESH_ADAPT_PASS_LIMIT);
static_assert(static_cast<int>(tetmesh::adapt::AdaptStop::kCancelled) == TETMESH_ADAPT_CANCELLED);

tetmesh_ratio_stats to_c_stats(const tetmesh::adapt::RatioStats& s) {
  tetmesh_ratio_stats c{};
  c.edges = s.edges;
  c.min = s.min;
  c.q10 = s.q10;
  c.q25 = s.q25;
  c.median = s.median;
  c.q75 = s.q75;
  c.q90 = s.q90;
  c.max = s.max;
  c.mean = s.mean;
  c.within = s.within;
  c.too_short = s.too_short;
  c.too_long = s.too_long;
  return c;
}

tetmesh_adapt_report to_c_report(const tetmesh::adapt::AdaptReport& r) {
  tetmesh_adapt_report c{};
  c.struct_size = sizeof(c);
  c.splits = r.splits;
  c.boundary_splits = r.boundary_splits;
  c.collapses = r.collapses;
  c.boundary_collapses = r.boundary_collapses;
  c.flips = r.flips;
  c.node_moves = r.node_moves;
  c.passes = r.passes;
  c.stop_reason = static_cast<int>(r.stop);
  c.before = to_c_stats(r.before);
  c.after = to_c_stats(r.after);
  c.max_wcn_before = r.max_wcn_before;
  c.max_wcn_after = r.max_wcn_after;
  c.inverted_after = r.inverted_after;
  c.nodes_before = r.nodes_before;
  c.nodes_after = r.nodes_after;
  c.tets_before = r.tets_before;
  c.tets_after = r.tets_after;
  c.hausd = r.hausd;
  c.seconds = r.seconds;
  return c;
}

tetmesh::adapt::AdaptOptions adapt_options_from(const tetmesh_options_t* options) {
  tetmesh::adapt::AdaptOptions a;
  if (!options) return a;
  tetmesh::capi::require_live(options);
  a.hausd = options->options.hausd;
  a.max_passes = options->options.adapt_passes;
  // Only the keys the caller set: adapt's final run has its own defaults (max-only with
  // distribution rounds after it, boundary flips on, multi-face removal off), and a handle
  // created only to pass hausd must not bring back the optimizer's.
  for (const std::string& key : options->keys_set)
    tetmesh::set_option(a.final_optimize, key, tetmesh::get_option(options->options, key));
  return a;
}

// Origins 0-based (or -1) to int64 in the handle's base.
void write_origins(const std::vector<int32_t>& origin, int base, int64_t* out) {
  for (size_t i = 0; i < origin.size(); ++i) out[i] = origin[i] < 0 ? -1 : origin[i] + base;
}

// The bounding box of the mesh a nodal sizing is built from: its domain.
void set_domain(tetmesh_sizing& s, const tetmesh::TetMesh& mesh) {
  s.has_domain = mesh.node_count() > 0;
  for (int32_t v = 0; v < mesh.node_count(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.node(v)[k];
      s.domain_lo[k] = v == 0 ? x : std::min(s.domain_lo[k], x);
      s.domain_hi[k] = v == 0 ? x : std::max(s.domain_hi[k], x);
    }
}

// Refuses a mesh with a node outside the sizing's domain (a relative tolerance of 1e-6 of the
// domain's diagonal): the first such node in the handle's base.
void require_covered(const tetmesh_sizing& s, const tetmesh_handle& m) {
  if (!s.has_domain) return;
  double diag2 = 0;
  for (int k = 0; k < 3; ++k)
    diag2 += (s.domain_hi[k] - s.domain_lo[k]) * (s.domain_hi[k] - s.domain_lo[k]);
  const double tol = 1e-6 * std::sqrt(diag2);
  for (int32_t v = 0; v < m.mesh.node_count(); ++v) {
    const double* p = m.mesh.node(v);
    for (int k = 0; k < 3; ++k)
      if (p[k] < s.domain_lo[k] - tol || p[k] > s.domain_hi[k] + tol) {
        char box[256];
        std::snprintf(
            box, sizeof box,
            "(%.9g, %.9g, %.9g) is outside the box [%.9g, %.9g] x [%.9g, %.9g] x [%.9g, %.9g]",
            p[0], p[1], p[2], s.domain_lo[0], s.domain_hi[0], s.domain_lo[1], s.domain_hi[1],
            s.domain_lo[2], s.domain_hi[2]);
        invalid("sizing does not cover the mesh: node " + std::to_string(v + m.base) + " at " +
                box + " of the mesh its nodal sizes were given on");
      }
  }
}

}  // namespace

extern "C" {

tetmesh_status tetmesh_adapt(const tetmesh_t* in, const tetmesh_sizing_t* sizing,
                             const tetmesh_options_t* options, tetmesh_adapt_report* report,
                             tetmesh_progress_fn progress, void* user_data, tetmesh_t** out) {
  return guarded("tetmesh_adapt", [&]() -> tetmesh_status {
    require(out, "out");
    *out = nullptr;
    const tetmesh_handle& input = tetmesh::capi::require_mesh(in);
    const tetmesh_sizing& field = tetmesh::capi::require_sizing(sizing);
    if (report && report->struct_size < sizeof(size_t))
      invalid("report->struct_size = " + std::to_string(report->struct_size) +
              " is too small (set it to sizeof(tetmesh_adapt_report))");
    require_covered(field, input);
    const tetmesh::adapt::AdaptOptions opts = adapt_options_from(options);
    tetmesh::adapt::AdaptProgressFn hook;
    if (progress)
      hook = [progress, user_data](const tetmesh::adapt::AdaptProgress& p) {
        tetmesh_progress info{};
        info.struct_size = sizeof(info);
        info.stage = "adapt";
        info.cycle = p.pass;
        info.cycles = p.passes;
        info.fraction = p.passes > 0 ? static_cast<double>(p.pass) / p.passes : 1.0;
        info.max_cost = 0;
        info.flips = p.splits + p.collapses;
        info.node_moves = 0;
        info.seconds = p.seconds;
        return progress(&info, user_data) != 0;
      };
    auto handle = std::make_unique<tetmesh_handle>();
    handle->base = input.base;
    handle->log_fn = input.log_fn;
    handle->log_user_data = input.log_user_data;
    handle->log_max_level = input.log_max_level;
    tetmesh::TetMesh mesh = input.mesh;
    const tetmesh::adapt::AdaptReport r =
        tetmesh::adapt::adapt_to_size(mesh, *field.field, opts, &handle->node_origin, hook);
    // Never hand out an invalid mesh.
    const tetmesh::MeshCheck c = mesh.check(true, input.base);
    if (!c.ok)
      tetmesh::fail(tetmesh::Status::kInternal, "the adapted mesh fails the check: " + c.message);
    handle->mesh = std::move(mesh);
    if (report) tetmesh::capi::copy_sized(to_c_report(r), report, "report");
    *out = tetmesh::capi::publish(std::move(handle));
    switch (r.stop) {
      case tetmesh::adapt::AdaptStop::kCancelled:
        return tetmesh::capi::set_error(TETMESH_CANCELLED, "tetmesh_adapt",
                                        "cancelled by the progress callback");
      case tetmesh::adapt::AdaptStop::kPassLimit:
      case tetmesh::adapt::AdaptStop::kStalled:
        return TETMESH_STOPPED_EARLY;
      default:
        return TETMESH_OK;
    }
  });
}

tetmesh_status tetmesh_get_node_origin(const tetmesh_t* mesh, int64_t capacity, int64_t* origin) {
  return guarded("tetmesh_get_node_origin", [&] {
    const tetmesh_handle& h = tetmesh::capi::require_mesh(mesh);
    const int64_t n = h.mesh.node_count();
    tetmesh::capi::check_capacity(capacity, n, "nodes");
    require(origin, "origin");
    if (h.node_origin.empty()) {
      for (int64_t v = 0; v < n; ++v) origin[v] = v + h.base;
    } else {
      write_origins(h.node_origin, h.base, origin);
    }
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_tet_origin(const tetmesh_t* mesh, int64_t capacity, int64_t* origin) {
  return guarded("tetmesh_get_tet_origin", [&] {
    const tetmesh_handle& h = tetmesh::capi::require_mesh(mesh);
    const int64_t n = h.mesh.live_tet_count();
    tetmesh::capi::check_capacity(capacity, n, "tets");
    require(origin, "origin");
    std::vector<int32_t> o(static_cast<size_t>(n));
    for (int32_t t = 0; t < h.mesh.tet_slot_count(); ++t) o[t] = h.mesh.tet_origin(t);
    write_origins(o, h.base, origin);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_size_conformity(const tetmesh_t* mesh, const tetmesh_sizing_t* sizing,
                                       tetmesh_ratio_stats* stats) {
  return guarded("tetmesh_size_conformity", [&] {
    const tetmesh_handle& h = tetmesh::capi::require_mesh(mesh);
    const tetmesh_sizing& field = tetmesh::capi::require_sizing(sizing);
    require(stats, "stats");
    *stats = to_c_stats(tetmesh::adapt::size_conformity(h.mesh, *field.field));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_create_nodal(const tetmesh_t* mesh, int64_t n, const double* h,
                                           const tetmesh_options_t* params,
                                           tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_nodal", [&] {
    require(out, "out");
    *out = nullptr;
    const tetmesh_handle& m = tetmesh::capi::require_mesh(mesh);
    if (n != m.mesh.node_count())
      invalid("n = " + std::to_string(n) + " must be the mesh's node count " +
              std::to_string(m.mesh.node_count()));
    require(h, "h");
    const tetmesh::sizing::SizingParams p = tetmesh::capi::params_from(params);
    auto s = std::make_unique<tetmesh_sizing>();
    s->grid = tetmesh::adapt::nodal_sizing(m.mesh, h, p);
    s->field = s->grid;
    set_domain(*s, m.mesh);
    *out = tetmesh::capi::publish_sizing(std::move(s));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_create_nodal_sol(const tetmesh_t* mesh, const char* path,
                                               const tetmesh_options_t* params,
                                               tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_nodal_sol", [&] {
    require(out, "out");
    *out = nullptr;
    const tetmesh_handle& m = tetmesh::capi::require_mesh(mesh);
    require(path, "path");
    const tetmesh::sizing::SizingParams p = tetmesh::capi::params_from(params);
    const tetmesh::io::SolData sol = tetmesh::io::read_sol(path);
    const std::string file(path);
    if (sol.fields.empty() || sol.fields[0].type != tetmesh::io::SolType::kScalar)
      tetmesh::fail(tetmesh::Status::kIoError,
                    file + ": the first field is not a scalar size (SolAtVertices type 1)");
    if (sol.num_vertices != m.mesh.node_count())
      tetmesh::fail(tetmesh::Status::kIoError, file + ": " + std::to_string(sol.num_vertices) +
                                                   " vertices, the mesh has " +
                                                   std::to_string(m.mesh.node_count()) + " nodes");
    std::vector<double> h(static_cast<size_t>(sol.num_vertices));
    for (size_t v = 0; v < h.size(); ++v) h[v] = sol.fields[0].values[v];
    auto s = std::make_unique<tetmesh_sizing>();
    try {
      s->grid = tetmesh::adapt::nodal_sizing(m.mesh, h.data(), p);
    } catch (const tetmesh::Error& e) {
      tetmesh::fail(e.status(), file + ": " + e.what());
    }
    s->field = s->grid;
    set_domain(*s, m.mesh);
    *out = tetmesh::capi::publish_sizing(std::move(s));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_create_callback(tetmesh_size_fn fn, void* user_data,
                                              const tetmesh_options_t* params,
                                              tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_callback", [&] {
    require(out, "out");
    *out = nullptr;
    if (!fn) invalid("fn is NULL");
    const tetmesh::sizing::SizingParams p = tetmesh::capi::params_from(params);
    auto s = std::make_unique<tetmesh_sizing>();
    s->field = std::make_shared<const tetmesh::adapt::CallbackSizing>(fn, user_data, p);
    *out = tetmesh::capi::publish_sizing(std::move(s));
    return TETMESH_OK;
  });
}

}  // extern "C"
