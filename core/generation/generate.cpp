// generate_mesh: the seed's pipeline (§2.5.5) and the TetGen path behind one call.
#include "generation/generate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>

#include "adapt/local_cycle.hpp"
#include "adapt/refine.hpp"
#include "common/status.hpp"
#include "generation/apex_insertion.hpp"
#include "generation/apex_moves.hpp"
#include "generation/boundary_recovery.hpp"
#include "generation/domain_parts.hpp"
#include "generation/pseudo_tiling.hpp"
#include "generation/simply_partitioned.hpp"
#include "insertion/bounding_box.hpp"
#include "insertion/insertion.hpp"
#include "insertion/point_location.hpp"
#include "locate/surface_bvh.hpp"
#include "mesh/mesh_faces.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"
#include "sizing/vdb_sizing.hpp"
#include "surface/surface_check.hpp"
#if TETMESH_HAVE_TETGEN
#include "generation/tetgen_adapter.hpp"
#endif

namespace tetmesh::generation {

namespace {

using Clock = std::chrono::steady_clock;

// Stage bookkeeping: times each stage into the report and polls the progress callback.
class Stages {
 public:
  Stages(GenerateReport& report, const GenerateProgressFn& progress)
      : report_(report), progress_(progress), start_(Clock::now()), stage_start_(start_) {}

  void begin(const char* name, double fraction) {
    end();
    name_ = name;
    stage_start_ = Clock::now();
    cpu_start_ = std::clock();
    poll(fraction);
  }
  void poll(double fraction) const {
    if (progress_ && progress_({name_ ? name_ : "", fraction}))
      fail(Status::kCancelled,
           std::string("generation cancelled in stage '") + (name_ ? name_ : "") + "'");
  }
  void end() {
    if (!name_) return;
    report_.stages.push_back({name_,
                              std::chrono::duration<double>(Clock::now() - stage_start_).count(),
                              static_cast<double>(std::clock() - cpu_start_) / CLOCKS_PER_SEC});
    name_ = nullptr;
  }
  double total() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  const char* name() const { return name_; }

 private:
  GenerateReport& report_;
  const GenerateProgressFn& progress_;
  Clock::time_point start_, stage_start_;
  std::clock_t cpu_start_ = 0;
  const char* name_ = nullptr;
};

void validate_options(const GenerateOptions& options) {
  if (options.mesher != Mesher::kSeed && options.mesher != Mesher::kTetGen)
    fail(Status::kInvalidArgument,
         "mesher " + std::to_string(static_cast<int>(options.mesher)) + " is not 0 or 1");
  if (!(options.feature_angle_deg >= 0 && options.feature_angle_deg <= 180))
    fail(Status::kInvalidArgument, "feature_angle_deg must be in [0, 180]");
  if (options.final_distribution_rounds < 0)
    fail(Status::kInvalidArgument, "final_distribution_rounds must be >= 0, not " +
                                       std::to_string(options.final_distribution_rounds));
  for (size_t i = 0; i < options.holes.size(); ++i)
    for (double x : options.holes[i])
      if (!std::isfinite(x))
        fail(Status::kInvalidArgument, "hole point " + std::to_string(i) + " is not finite");
  for (size_t i = 0; i < options.regions.size(); ++i)
    for (double x : options.regions[i].point)
      if (!std::isfinite(x))
        fail(Status::kInvalidArgument, "region point " + std::to_string(i) + " is not finite");
}

std::vector<int32_t> tags_of(const io::SurfaceData& s) {
  return s.tri_tags.empty() ? std::vector<int32_t>(s.tris.size() / 3, 0) : s.tri_tags;
}

TetMesh mesh_from(std::vector<double> xyz, std::vector<int32_t> tets, std::vector<int32_t> refs,
                  const io::SurfaceData& surface) {
  TetMesh m = TetMesh::from_arrays(std::move(xyz), std::move(tets), std::move(refs));
  m.set_boundary_triangles(surface.tris, tags_of(surface));
  return m;
}

// Keeps the parts inside the surface (ray parity: a cavity shell makes its inside outside),
// minus the parts holding a hole point; region points give their part a ref. Parts touching
// a node below `box_nodes` (the bounding box) are outside. Nodes [first_surface_node,
// first_surface_node + surface_nodes) become nodes 0.. of the result.
TetMesh carve(const TetMesh& mesh, const locate::SurfaceBvh& bvh, const GenerateOptions& options,
              int32_t box_nodes, int32_t first_surface_node, const io::SurfaceData& surface) {
  const DomainParts parts = connected_parts(mesh);
  std::vector<int32_t> ref_of_part(parts.count(), 0);
  std::vector<uint8_t> outside(parts.count(), 0);
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t) {
    if (!mesh.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i)
      if (mesh.tet(t)[i] < box_nodes) outside[parts.part_of_tet[t]] = 1;
  }
  for (int32_t p = 0; p < parts.count(); ++p) {
    if (outside[p]) continue;
    const int32_t* n = mesh.tet(parts.first_tet[p]);
    double c[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 3; ++k) c[k] += 0.25 * mesh.node(n[i])[k];
    outside[p] = bvh.classify(c) != locate::Side::kInside;
  }
  PointLocator locator;
  auto part_at = [&](const double* x) {
    const PointLocation loc = locator.locate(mesh, x, -1);
    return loc.where == Location::kOutside ? -1 : parts.part_of_tet[loc.tet];
  };
  for (const auto& h : options.holes) {
    const int32_t p = part_at(h.data());
    if (p >= 0) outside[p] = 1;
  }
  for (const RegionSeed& r : options.regions) {
    const int32_t p = part_at(r.point);
    if (p >= 0) ref_of_part[p] = r.ref;
  }
  std::vector<int32_t> ref_of_tet(mesh.tet_slot_count(), kDroppedTet);
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    if (mesh.tet_alive(t) && !outside[parts.part_of_tet[t]])
      ref_of_tet[t] = ref_of_part[parts.part_of_tet[t]];
  std::vector<double> xyz;
  std::vector<int32_t> tets, refs, new_id;
  const int32_t surface_nodes = static_cast<int32_t>(surface.xyz.size() / 3);
  extract_tets(mesh, ref_of_tet, first_surface_node, surface_nodes, xyz, tets, refs, new_id);
  if (tets.empty()) fail(Status::kInvalidMesh, "the surface encloses no volume to mesh");
  return mesh_from(std::move(xyz), std::move(tets), std::move(refs), surface);
}

// The mesh without its isolated nodes (the surface's nodes stay first).
TetMesh compacted(const TetMesh& mesh, const io::SurfaceData& surface) {
  std::vector<int32_t> ref_of_tet(mesh.tet_slot_count(), kDroppedTet);
  for (int32_t t = 0; t < mesh.tet_slot_count(); ++t)
    if (mesh.tet_alive(t)) ref_of_tet[t] = mesh.region(t);
  std::vector<double> xyz;
  std::vector<int32_t> tets, refs, new_id;
  extract_tets(mesh, ref_of_tet, 0, static_cast<int32_t>(surface.xyz.size() / 3), xyz, tets, refs,
               new_id);
  return mesh_from(std::move(xyz), std::move(tets), std::move(refs), surface);
}

// The apex moves (seed path): after the optimizer, whose max they lower, and before the
// distribution rounds, which then mend the rest without raising that max; and once more
// after those rounds.
void run_apex_moves(TetMesh& mesh, GenerateReport& report, const LogFn& log) {
  TetCosts costs;
  costs.cost_fn = quality::cost;
  costs.refresh_all(mesh);
  const ApexMoveReport moves = move_apexes_to_best(mesh, costs);
  report.apex_moves += moves.moves + moves.joint_moves;
  if (log)
    log(LogLevel::kInfo,
        "apex moves: " + std::to_string(moves.moves) + " in " + std::to_string(moves.rounds) +
            " rounds (" + std::to_string(moves.candidates) + " candidates), " +
            std::to_string(moves.joint_moves) + " plateau moves, max WCN " +
            std::to_string(moves.max_wcn_before) + " -> " + std::to_string(moves.max_wcn_after));
}

void run_optimizer(TetMesh& mesh, const GenerateOptions& options, GenerateReport& report,
                   Stages& stages, double from, double to, const LogFn& log,
                   bool apex_moves = false) {
  const ProgressFn progress = [&](const ProgressInfo& info) {
    try {
      stages.poll(from + (to - from) * info.fraction);
    } catch (const Error&) {
      return true;
    }
    return false;
  };
  report.optimize = tetmesh::optimize(mesh, options.optimize_options, progress, log);
  if (report.optimize.stop_reason == StopReason::kCancelled)
    fail(Status::kCancelled, "generation cancelled in stage 'optimize'");
  if (apex_moves) {
    stages.begin("apex moves", to);
    run_apex_moves(mesh, report, log);
    stages.begin("optimize", to);  // its distribution rounds: timed as the optimizer's again
  }
  if (options.final_distribution_rounds > 0 &&
      options.optimize_options.objective == static_cast<int>(OptimizeObjective::kMaxOnly)) {
    adapt::LocalCycleOptions distribution;
    distribution.sweeps = 2;
    distribution.distribution_flips = false;
    distribution.threads = options.optimize_options.threads;
    TetCosts costs;
    costs.cost_fn = quality::cost;
    const adapt::LocalCycleReport cycle = adapt::whole_mesh_distribution(
        mesh, costs, options.final_distribution_rounds, distribution);
    report.optimize.node_moves += cycle.node_moves;
    report.optimize.distribution_moves += cycle.distribution_moves;
    // Their moves can lower the max and leave a new plateau (S01 from hinge.stl: 67.025 ->
    // 67.017, then 67.009 after these moves).
    if (apex_moves) {
      stages.begin("apex moves", to);
      run_apex_moves(mesh, report, log);
    }
  }
}

io::MeshData output_of(const TetMesh& mesh, const io::SurfaceData& surface,
                       GenerateReport& report) {
  io::MeshData out;
  out.xyz = mesh.coordinates();
  out.tets = mesh.live_tet_nodes();
  out.tet_refs = mesh.live_tet_regions();
  out.tris = surface.tris;
  out.tri_tags = tags_of(surface);
  const quality::MeshQuality q =
      quality::mesh_quality(out.xyz.data(), static_cast<int64_t>(out.xyz.size() / 3),
                            out.tets.data(), static_cast<int64_t>(out.tets.size() / 4));
  report.nodes = mesh.node_count();
  report.tets = mesh.live_tet_count();
  report.max_wcn = q.wcn.max;
  report.min_dihedral_deg = q.min_dihedral_deg;
  report.volume = mesh.total_volume();
  return out;
}

std::string unrecovered_message(const RecoveryStats& stats, const io::SurfaceData& surface) {
  std::string list;
  const size_t shown = std::min<size_t>(stats.unrecovered_triangles.size(), 5);
  for (size_t i = 0; i < shown; ++i) {
    const int32_t t = stats.unrecovered_triangles[i];
    const int32_t* n = &surface.tris[3 * static_cast<size_t>(t)];
    list += (i ? ", " : "") + std::string("triangle ") + std::to_string(t) + " (" +
            std::to_string(n[0]) + ", " + std::to_string(n[1]) + ", " + std::to_string(n[2]) + ")";
  }
  return std::to_string(stats.unrecovered) + " of " + std::to_string(stats.triangles) +
         " surface triangles could not be recovered: " + list +
         (stats.unrecovered_triangles.size() > shown ? ", ..." : "");
}

io::MeshData generate_tetgen(const io::SurfaceData& surface, const GenerateOptions& options,
                             GenerateReport& report, Stages& stages, const LogFn& log) {
#if TETMESH_HAVE_TETGEN
  stages.begin("tetgen", 0.0);
  io::MeshData tg = tetgen_tetrahedralize(surface, "pq1.414Y");
  TetMesh raw = TetMesh::from_arrays(std::move(tg.xyz), std::move(tg.tets), {});
  raw.set_boundary_triangles(surface.tris, tags_of(surface));
  const locate::SurfaceBvh bvh(surface.xyz.data(), surface.xyz.size() / 3, surface.tris.data(),
                               surface.tris.size() / 3);
  stages.begin("outside", 0.5);
  TetMesh mesh = carve(raw, bvh, options, 0, 0, surface);
  if (options.optimize) {
    stages.begin("optimize", 0.6);
    run_optimizer(mesh, options, report, stages, 0.6, 1.0, log);
  }
  stages.end();
  return output_of(mesh, surface, report);
#else
  (void)surface;
  (void)options;
  (void)report;
  (void)stages;
  (void)log;
  fail(Status::kUnsupported, "this build of tetmesh has no TetGen (TETMESH_WITH_TETGEN=OFF)");
#endif
}

// The triangles of the shells that face into their own interior (cavities such as S07's
// sphere), as one triangle list over the surface's nodes.
std::vector<int32_t> hole_shell_triangles(const io::SurfaceData& surface,
                                          const surface::SurfaceInfo& info) {
  std::vector<int32_t> tris;
  for (size_t t = 0; t < info.shell_of_triangle.size(); ++t)
    if (info.shell_volume[info.shell_of_triangle[t]] < 0)
      tris.insert(tris.end(), &surface.tris[3 * t], &surface.tris[3 * t] + 3);
  return tris;
}

// Tiling points: inserted into a mesh that no later step repairs, so a point that would make
// a tet flat in floating point (S12: two zero-volume tets among domain points) stays out.
void insert_points(TetMesh& mesh, const std::vector<double>& xyz, uint32_t seed,
                   int64_t* inserted) {
  const int32_t count = static_cast<int32_t>(xyz.size() / 3);
  if (count == 0) return;
  const int32_t first = mesh.add_nodes(xyz.data(), count);
  std::vector<int32_t> nodes(count);
  for (int32_t i = 0; i < count; ++i) nodes[i] = first + i;
  mesh.reserve_tet_slots(int64_t{mesh.tet_slot_count()} + 7 * int64_t{count});  // ~6.5 a point
  PointInserter inserter(mesh);
  inserter.require_float_positive = true;
  for (int32_t v : brio_order(mesh, nodes, seed))
    if (inserter.insert_bowyer_watson(v).status == InsertStatus::kInserted && inserted) ++*inserted;
}

io::MeshData generate_seed(const io::SurfaceData& surface, const surface::SurfaceInfo& info,
                           const sizing::SizingField* sizing, const GenerateOptions& options,
                           GenerateReport& report, Stages& stages, const LogFn& log) {
  const int32_t surface_nodes = static_cast<int32_t>(surface.xyz.size() / 3);
  const size_t ntris = surface.tris.size() / 3;
  std::shared_ptr<const sizing::VdbSizing> default_field;
  if (!sizing) {
    stages.begin("sizing", 0.02);
    sizing::SizingParams params;
    params.hgrad = 1.3;
    params.threads = options.optimize_options.threads;
    default_field = sizing::VdbSizing::from_surface(surface.xyz.data(), surface.xyz.size() / 3,
                                                    surface.tris.data(), ntris, params);
    sizing = default_field.get();
  }

  stages.begin("box", 0.05);
  // With a cavity, the box goes far from the surface (margin 1: three times its extent).
  // With the thin gap (0.1) the box corners saw a convex outer shell's large triangles from
  // so close that edges from the corners to the cavity's nodes pierced them: a cube around
  // a fine sphere (S07) lost all 12 of its triangles and needed Steiner points. Far corners
  // leave such hull triangles Delaunay, so recovery only flips their diagonals. Without a
  // cavity the gap stays 0.1: margin 1 made S00 end with a flat tet (WCN 1.2e7).
  const std::vector<int32_t> hole_tris = hole_shell_triangles(surface, info);
  TetMesh mesh = bounding_box_mesh(surface.xyz, hole_tris.empty() ? 0.1 : 1.0);
  std::vector<uint8_t> used(surface_nodes, 0);
  for (int32_t v : surface.tris) used[v] = 1;
  std::vector<int32_t> boundary_nodes;
  for (int32_t v = 0; v < surface_nodes; ++v)
    if (used[v]) boundary_nodes.push_back(kBoxCornerCount + v);

  stages.begin("boundary nodes", 0.1);
  {
    mesh.reserve_tet_slots(int64_t{mesh.tet_slot_count()} +
                           7 * static_cast<int64_t>(boundary_nodes.size()));
    PointInserter inserter(mesh);
    for (int32_t v : brio_order(mesh, boundary_nodes, options.seed)) {
      const InsertResult r = inserter.insert_bowyer_watson(v);
      if (r.status == InsertStatus::kDuplicate)
        fail(Status::kInvalidMesh, "surface nodes " + std::to_string(v - kBoxCornerCount) +
                                       " and " + std::to_string(r.duplicate_of - kBoxCornerCount) +
                                       " have the same coordinates");
      if (r.status != InsertStatus::kInserted)
        fail(Status::kInternal,
             "surface node " + std::to_string(v - kBoxCornerCount) + " could not be inserted");
    }
  }

  // The pseudo-tiling points away from the surface, on both sides of it. Those in a cavity
  // go in before recovery: a cavity's Delaunay mesh of surface nodes alone is a heap of
  // slivers across it when its nodes are nearly cospherical (S07's sphere), and a surface
  // triangle that is not a hull face there crosses dozens of them. Points inside the cavity
  // make that mesh local, so flips recover such triangles; the cavity is carved away later.
  // The domain's points go in after recovery, as the seed's constrained insertion.
  stages.begin("tiling", 0.15);
  const locate::SurfaceBvh bvh(surface.xyz.data(), surface.xyz.size() / 3, surface.tris.data(),
                               ntris);
  std::unique_ptr<locate::SurfaceBvh> hole_bvh;
  if (!hole_tris.empty())
    hole_bvh = std::make_unique<locate::SurfaceBvh>(surface.xyz.data(), surface.xyz.size() / 3,
                                                    hole_tris.data(), hole_tris.size() / 3);
  std::vector<double> domain_points, hole_points;
  {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = surface.xyz[k];
    for (size_t i = 0; i < surface.xyz.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], surface.xyz[i]);
      hi[i % 3] = std::max(hi[i % 3], surface.xyz[i]);
    }
    const SizingFunction h = [sizing](const double p[3]) { return sizing->size_at(p); };
    const KeepFunction keep_domain = keep_inside_away_from_surface(
        [&bvh](const double p[3]) { return bvh.classify(p) == locate::Side::kInside; },
        [&bvh](const double p[3]) { return bvh.closest(p).distance; }, h, 0.5);
    const KeepFunction keep_hole =
        hole_bvh ? keep_inside_away_from_surface(
                       [&hole_bvh](const double p[3]) {
                         return hole_bvh->classify(p) == locate::Side::kInside;
                       },
                       [&bvh](const double p[3]) { return bvh.closest(p).distance; }, h, 0.5)
                 : KeepFunction();
    // The keep filter only answers inside-and-away (it caches its last distance, so it is
    // called from one thread); the kept points are sorted into the domain's and the cavities'
    // afterwards (the two sets are disjoint: a cavity's inside is outside
    // the whole surface).
    const KeepFunction keep = [&](const double p[3]) {
      return keep_domain(p) || (keep_hole && keep_hole(p));
    };
    PseudoTilingOptions tiling_options;
    const PseudoTiling tiling = pseudo_tiling(lo, hi, h, keep, tiling_options);
    for (size_t i = 0; i < tiling.xyz.size(); i += 3) {
      const double* p = &tiling.xyz[i];
      const bool in_hole = hole_bvh && hole_bvh->classify(p) == locate::Side::kInside;
      std::vector<double>& to = in_hole ? hole_points : domain_points;
      to.insert(to.end(), p, p + 3);
    }
  }
  insert_points(mesh, hole_points, options.seed, nullptr);

  stages.begin("recovery", 0.2);
  std::vector<int32_t> mesh_tris(surface.tris);
  for (int32_t& v : mesh_tris) v += kBoxCornerCount;
  const RecoveryStats rec = recover_boundary(mesh, mesh_tris);
  report.recovered_by_flips = rec.recovered_by_flips;
  report.steiner_points = rec.steiner_points;
  report.missing_after_insertion = rec.missing_after_insertion;
  report.recovered_with_steiner = rec.recovered_with_steiner;
  if (rec.unrecovered > 0) fail(Status::kInvalidMesh, unrecovered_message(rec, surface));
  mesh.set_boundary_triangles(mesh_tris, tags_of(surface));
  if (log)
    log(LogLevel::kInfo, "recovery: " + std::to_string(rec.missing_after_insertion) +
                             " triangles missing after insertion, " +
                             std::to_string(rec.recovered_by_flips) + " by flips, " +
                             std::to_string(rec.recovered_with_steiner) + " with " +
                             std::to_string(rec.steiner_points) + " Steiner points");

  stages.begin("tiling", 0.35);  // its second part: the domain points
  insert_points(mesh, domain_points, options.seed, &report.interior_points);

  stages.begin("outside", 0.5);
  mesh = carve(mesh, bvh, options, kBoxCornerCount, kBoxCornerCount, surface);

  // The sizing-driven edge refinement (seed §2.5.4, with h(x) in place of the seed's two
  // fixed rules): interior edges longer than sqrt(2) h are split by LSOI; the surface stays.
  stages.begin("refinement", 0.55);
  {
    const int32_t before = mesh.node_count();
    adapt::RefineOptions refine;
    refine.split_boundary = false;
    refine.cycle.threads = options.optimize_options.threads;
    const adapt::RefineReport r = adapt::refine_to_size(mesh, *sizing, refine);
    report.refinement_points = mesh.node_count() - before;
    if (log)
      log(LogLevel::kInfo,
          "refinement: " + std::to_string(r.splits) + " splits in " + std::to_string(r.passes) +
              " passes (" + adapt::refine_stop_name(r.stop) + "), long edges left " +
              std::to_string(r.long_left) + " (" + std::to_string(r.protected_left) +
              " protected), max L " + std::to_string(r.max_ratio_before) + " -> " +
              std::to_string(r.max_ratio_after));
  }

  stages.begin("simply partitioned", 0.6);
  report.simply_partitioned_removed = remove_simply_partitioned(mesh);
  if (report.simply_partitioned_removed > 0) mesh = compacted(mesh, surface);

  if (options.optimize) {
    stages.begin("optimize", 0.65);
    run_optimizer(mesh, options, report, stages, 0.65, 0.94, log, true);
    stages.begin("apex points", 0.95);
    const ApexInsertionReport apex = insert_boundary_apexes(mesh);
    report.apex_points = apex.kept;
    if (log)
      log(LogLevel::kInfo,
          "apex points: " + std::to_string(apex.kept) + " kept of " + std::to_string(apex.tried) +
              " tried (" + std::to_string(apex.candidates) + " candidates; " +
              std::to_string(apex.interior_kept) + " of " + std::to_string(apex.interior_tried) +
              " in second passes, " + std::to_string(apex.rounds) +
              " rounds), tets above WCN 2: " + std::to_string(apex.above_before) + " -> " +
              std::to_string(apex.above_after) + ", max WCN " +
              std::to_string(apex.max_wcn_before) + " -> " + std::to_string(apex.max_wcn_after));
  }
  stages.end();
  return output_of(mesh, surface, report);
}

}  // namespace

io::MeshData generate_mesh(const io::SurfaceData& surface, const sizing::SizingField* sizing,
                           const GenerateOptions& options, GenerateReport* report,
                           const GenerateProgressFn& progress, const LogFn& log) {
  validate_options(options);
  GenerateReport local;
  GenerateReport& r = report ? *report : local;
  r = GenerateReport{};
  Stages stages(r, progress);
  stages.begin("check", 0.0);
  surface::CheckOptions check;
  check.feature_angle_deg = options.feature_angle_deg;
  const surface::SurfaceInfo info = surface::check_surface(surface, check);
  r.surface_nodes = static_cast<int64_t>(surface.xyz.size() / 3);
  r.surface_triangles = static_cast<int64_t>(surface.tris.size() / 3);
  if (!surface.tri_tags.empty() && surface.tri_tags.size() != surface.tris.size() / 3)
    fail(Status::kInvalidArgument, "surface has " + std::to_string(surface.tri_tags.size()) +
                                       " tags for " + std::to_string(surface.tris.size() / 3) +
                                       " triangles");
  io::MeshData out = options.mesher == Mesher::kTetGen
                         ? generate_tetgen(surface, options, r, stages, log)
                         : generate_seed(surface, info, sizing, options, r, stages, log);
  r.seconds = stages.total();
  stages.poll(1.0);
  return out;
}

}  // namespace tetmesh::generation
