// C API: mesh generation from a closed surface (generation::generate_mesh, both meshers),
// holes and regions on the option set, the default sizing field of a surface file and the
// surface's WCN bound.
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "capi_internal.hpp"
#include "generation/generate.hpp"
#include "io/mesh_io.hpp"
#include "quality/surface_bound.hpp"
#include "sizing/vdb_sizing.hpp"
#include "surface/surface_check.hpp"
#include "surface/surface_tags.hpp"

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::require;

namespace {

constexpr int64_t kMaxNodes = std::numeric_limits<int32_t>::max();
constexpr int64_t kMaxTriangles = std::numeric_limits<int32_t>::max() / 3;

void check_finite_points(const double* xyz, int64_t n, const char* name, int base) {
  for (int64_t i = 0; i < 3 * n; ++i)
    if (!std::isfinite(xyz[i]))
      invalid(std::string(name) + ": point " + std::to_string(i / 3 + base) + " coordinate " +
              std::to_string(i % 3) + " is not finite");
}

void check_report(const tetmesh_generate_report* report) {
  if (report && report->struct_size < sizeof(size_t))
    invalid("report->struct_size = " + std::to_string(report->struct_size) +
            " is too small (set it to sizeof(tetmesh_generate_report))");
}

tetmesh::generation::GenerateOptions generate_options(const tetmesh_options_t* options) {
  tetmesh::generation::GenerateOptions g;
  if (!options) return g;
  const tetmesh::OptimizeOptions& o = options->options;
  g.mesher = static_cast<tetmesh::generation::Mesher>(o.mesher);  // in [0, 1] by its bounds
  g.feature_angle_deg = o.feature_angle;
  g.optimize = o.generate_optimize != 0;
  for (const std::string& key : options->keys_set)
    tetmesh::set_option(g.optimize_options, key, tetmesh::get_option(o, key));
  g.seed = static_cast<uint32_t>(o.generate_seed);
  for (size_t i = 0; i + 2 < options->hole_points.size(); i += 3)
    g.holes.push_back(
        {options->hole_points[i], options->hole_points[i + 1], options->hole_points[i + 2]});
  for (size_t i = 0; i < options->region_refs.size(); ++i) {
    tetmesh::generation::RegionSeed r;
    for (int k = 0; k < 3; ++k) r.point[k] = options->region_points[3 * i + k];
    r.ref = options->region_refs[i];
    g.regions.push_back(r);
  }
  return g;
}

// True when the option set leaves the default field's parameters at their defaults, so that
// generate_mesh may build that field itself (after its surface check).
bool default_sizing_params(const tetmesh_options_t* options) {
  if (!options) return true;
  const tetmesh::sizing::SizingParams defaults;
  const tetmesh::OptimizeOptions& o = options->options;
  return o.hmin == defaults.hmin && o.hmax == defaults.hmax && o.hgrad == defaults.hgrad;
}

tetmesh_generate_report to_c_report(const tetmesh::generation::GenerateReport& r) {
  tetmesh_generate_report c{};
  c.struct_size = sizeof(c);
  c.surface_nodes = r.surface_nodes;
  c.surface_triangles = r.surface_triangles;
  c.recovered_by_flips = r.recovered_by_flips;
  c.steiner_points = r.steiner_points;
  c.missing_after_insertion = r.missing_after_insertion;
  c.recovered_with_steiner = r.recovered_with_steiner;
  c.interior_points = r.interior_points;
  c.refinement_points = r.refinement_points;
  c.simply_partitioned_removed = r.simply_partitioned_removed;
  c.apex_points = r.apex_points;
  c.apex_moves = r.apex_moves;
  c.nodes = r.nodes;
  c.tets = r.tets;
  c.max_wcn = r.max_wcn;
  c.min_dihedral_deg = r.min_dihedral_deg;
  c.volume = r.volume;
  const tetmesh::OptimizeReport& o = r.optimize;
  c.optimize_initial_max_wcn = o.initial_max_wcn;
  c.optimize_final_max_wcn = o.final_max_wcn;
  c.optimize_flips = o.flips_2_3 + o.flips_3_2 + o.flips_4_4 + o.edge_removals + o.boundary_flips;
  c.optimize_node_moves = o.node_moves;
  c.optimize_cycles_run = o.cycles_run;
  c.optimize_stop_reason = static_cast<int32_t>(o.stop_reason);
  const std::pair<const char*, double*> stages[] = {
      {"check", &c.seconds_check},
      {"box", &c.seconds_box},
      {"tiling", &c.seconds_tiling},
      {"boundary nodes", &c.seconds_boundary_nodes},
      {"recovery", &c.seconds_recovery},
      {"outside", &c.seconds_outside},
      {"refinement", &c.seconds_refinement},
      {"simply partitioned", &c.seconds_simply_partitioned},
      {"optimize", &c.seconds_optimize},
      {"tetgen", &c.seconds_tetgen},
      {"apex points", &c.seconds_apex_points},
      {"apex moves", &c.seconds_apex_moves}};
  for (const tetmesh::generation::GenerateStage& s : r.stages)
    for (const auto& named : stages)
      if (s.name == named.first) *named.second += s.seconds;
  c.seconds = r.seconds;
  return c;
}

// The shared body of tetmesh_generate and tetmesh_generate_file: `surface` is 0-based and
// range-checked; `source` prefixes the messages about the surface ("" for arrays).
tetmesh_t* generate(const tetmesh::io::SurfaceData& surface, int base, const std::string& source,
                    const tetmesh_sizing_t* sizing, const tetmesh_options_t* options,
                    tetmesh_generate_report* report, tetmesh_progress_fn progress,
                    void* user_data) {
  if (options) tetmesh::capi::require_live(options);
  check_report(report);
  std::shared_ptr<const tetmesh::sizing::SizingField> field;
  if (sizing) field = tetmesh::capi::sizing_field(sizing);
  const tetmesh::generation::GenerateOptions gen = generate_options(options);
  const tetmesh::sizing::SizingParams params = tetmesh::capi::sizing_params(options);

  const auto start = std::chrono::steady_clock::now();
  tetmesh::generation::GenerateProgressFn hook;
  if (progress)
    hook = [progress, user_data, start](const tetmesh::generation::GenerateProgress& p) {
      tetmesh_progress info{};
      info.struct_size = sizeof(info);
      info.stage = p.stage;
      info.fraction = p.fraction;
      info.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return progress(&info, user_data) != 0;
    };

  tetmesh::generation::GenerateReport r;
  tetmesh::io::MeshData data;
  try {
    // The engine's messages count from 0; a 1-based caller gets its own ids from a first
    // check in its base (the pipeline's own, stricter checks follow).
    if (base != 0) {
      tetmesh::surface::CheckOptions check;
      check.index_base = base;
      check.feature_angle_deg = gen.feature_angle_deg;
      check.manifold = false;
      tetmesh::surface::check_surface(surface, check);
    }
    if (!field && !default_sizing_params(options))
      field = tetmesh::sizing::VdbSizing::from_surface(surface.xyz.data(), surface.xyz.size() / 3,
                                                       surface.tris.data(), surface.tris.size() / 3,
                                                       params);
    data = tetmesh::generation::generate_mesh(surface, field.get(), gen, &r, hook);
  } catch (const tetmesh::Error& e) {
    if (source.empty() || e.status() != tetmesh::Status::kInvalidMesh) throw;
    throw tetmesh::Error(e.status(), source + ": " + e.what());
  }

  auto handle = std::make_unique<tetmesh_handle>();
  try {
    tetmesh::TetMesh mesh = tetmesh::TetMesh::from_arrays(std::move(data.xyz), std::move(data.tets),
                                                          std::move(data.tet_refs));
    mesh.set_boundary_triangles(data.tris, data.tri_tags);
    mesh.compact();
    tetmesh::capi::set_mesh(*handle, std::move(mesh));
  } catch (const tetmesh::Error& e) {
    tetmesh::fail(tetmesh::Status::kInternal,
                  std::string("the generated mesh is not valid: ") + e.what());
  }
  handle->base = base;
  // Never hand out an invalid mesh as a success.
  const tetmesh::MeshCheck c = handle->mesh.check(true, base);
  if (!c.ok)
    tetmesh::fail(tetmesh::Status::kInternal, "the generated mesh fails the check: " + c.message);
  if (report) tetmesh::capi::copy_sized(to_c_report(r), report, "report");
  return tetmesh::capi::publish(std::move(handle));
}

// Surface arrays of a caller, 0-based, checked: counts, NULLs, finite coordinates, ids.
tetmesh::io::SurfaceData surface_from_arrays(int index_base, int64_t nv, const double* xyz,
                                             int64_t ntri, const int32_t* tri,
                                             const int32_t* tri_tags) {
  tetmesh::capi::check_base(index_base);
  tetmesh::capi::check_count(nv, "nv", 4, kMaxNodes);
  tetmesh::capi::check_count(ntri, "ntri", 4, kMaxTriangles);
  require(xyz, "xyz");
  require(tri, "tri");
  check_finite_points(xyz, nv, "xyz", index_base);
  tetmesh::io::SurfaceData s;
  s.tris = tetmesh::capi::indices_from_base(tri, ntri, 3, index_base, static_cast<int32_t>(nv),
                                            "triangle", "node");
  s.xyz.assign(xyz, xyz + 3 * nv);
  if (tri_tags)
    s.tri_tags.assign(tri_tags, tri_tags + ntri);
  else
    s.tri_tags.assign(static_cast<size_t>(ntri), 0);
  return s;
}

tetmesh::io::SurfaceData read_surface_file(const char* surface_path, const char* tags_path) {
  require(surface_path, "surface_path");
  tetmesh::io::SurfaceData s = tetmesh::io::read_surface(surface_path);
  if (tags_path) s.tri_tags = tetmesh::surface::read_tags(tags_path, s.tris.size() / 3);
  if (s.tri_tags.size() != s.tris.size() / 3) s.tri_tags.assign(s.tris.size() / 3, 0);
  return s;
}

}  // namespace

extern "C" {

tetmesh_status tetmesh_options_set_holes(tetmesh_options_t* options, int64_t n, const double* xyz) {
  return guarded("tetmesh_options_set_holes", [&] {
    tetmesh::capi::require_live(options);
    tetmesh::capi::check_count(n, "n", 0, kMaxNodes);
    if (n > 0) require(xyz, "xyz");
    if (n > 0) check_finite_points(xyz, n, "xyz", 0);
    std::vector<double> points;
    if (n > 0) points.assign(xyz, xyz + 3 * n);
    options->hole_points = std::move(points);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_options_set_regions(tetmesh_options_t* options, int64_t n, const double* xyz,
                                           const int32_t* refs) {
  return guarded("tetmesh_options_set_regions", [&] {
    tetmesh::capi::require_live(options);
    tetmesh::capi::check_count(n, "n", 0, kMaxNodes);
    std::vector<double> points;
    std::vector<int32_t> values;
    if (n > 0) {
      require(xyz, "xyz");
      require(refs, "refs");
      check_finite_points(xyz, n, "xyz", 0);
      points.assign(xyz, xyz + 3 * n);
      values.assign(refs, refs + n);
    }
    options->region_points = std::move(points);
    options->region_refs = std::move(values);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_generate(int index_base, int64_t nv, const double* xyz, int64_t ntri,
                                const int32_t* tri, const int32_t* tri_tags,
                                const tetmesh_sizing_t* sizing, const tetmesh_options_t* options,
                                tetmesh_generate_report* report, tetmesh_progress_fn progress,
                                void* user_data, tetmesh_t** out) {
  return guarded("tetmesh_generate", [&] {
    require(out, "out");
    *out = nullptr;
    const tetmesh::io::SurfaceData surface =
        surface_from_arrays(index_base, nv, xyz, ntri, tri, tri_tags);
    *out = generate(surface, index_base, "", sizing, options, report, progress, user_data);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_generate_file(const char* surface_path, const char* tags_path,
                                     const tetmesh_sizing_t* sizing,
                                     const tetmesh_options_t* options,
                                     tetmesh_generate_report* report, tetmesh_progress_fn progress,
                                     void* user_data, tetmesh_t** out) {
  return guarded("tetmesh_generate_file", [&] {
    require(out, "out");
    *out = nullptr;
    const tetmesh::io::SurfaceData surface = read_surface_file(surface_path, tags_path);
    *out = generate(surface, 0, surface_path, sizing, options, report, progress, user_data);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_create_surface_file(const char* surface_path,
                                                  const tetmesh_options_t* params,
                                                  tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_surface_file", [&] {
    require(out, "out");
    *out = nullptr;
    require(surface_path, "surface_path");
    const tetmesh::io::SurfaceData s = tetmesh::io::read_surface(surface_path);
    const int64_t nv = static_cast<int64_t>(s.xyz.size() / 3);
    const int64_t ntri = static_cast<int64_t>(s.tris.size() / 3);
    // The array constructor's checks and handle, with the file named on failure.
    const tetmesh_status status =
        tetmesh_sizing_create_surface(0, nv, s.xyz.data(), ntri, s.tris.data(), params, out);
    if (status < 0)
      tetmesh::fail(static_cast<tetmesh::Status>(status),
                    std::string(surface_path) + ": " + tetmesh_last_error());
    return status;
  });
}

tetmesh_status tetmesh_surface_wcn_bound(int index_base, int64_t nv, const double* xyz,
                                         int64_t ntri, const int32_t* tri, double* bound,
                                         int64_t* worst_triangle) {
  return guarded("tetmesh_surface_wcn_bound", [&] {
    require(bound, "bound");
    tetmesh::capi::check_base(index_base);
    tetmesh::capi::check_count(nv, "nv", 1, kMaxNodes);
    tetmesh::capi::check_count(ntri, "ntri", 1, kMaxTriangles);
    require(xyz, "xyz");
    require(tri, "tri");
    check_finite_points(xyz, nv, "xyz", index_base);
    const std::vector<int32_t> tris = tetmesh::capi::indices_from_base(
        tri, ntri, 3, index_base, static_cast<int32_t>(nv), "triangle", "node");
    const tetmesh::quality::SurfaceBound b =
        tetmesh::quality::surface_wcn_bound(xyz, tris.data(), static_cast<size_t>(ntri));
    *bound = b.bound;
    if (worst_triangle) *worst_triangle = b.triangle + index_base;
    return TETMESH_OK;
  });
}

}  // extern "C"
