// Mesh generation from a closed triangulated surface: the seed's pipeline (§2.5) and TetGen
// behind one call. This header is the contract between the pipeline (generate.cpp) and its
// callers (C API, CLI, bindings, bench).
//
// Output (both meshers): 0-based MeshData whose first nodes are the surface's nodes in input
// order with bit-identical coordinates (no Steiner point on the surface), tets positively
// oriented, tris/tri_tags exactly the input triangles with their tags (plus nothing else),
// tet_refs the region refs (0 unless regions are given).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/mesh_io.hpp"
#include "optimize/optimize.hpp"
#include "sizing/sizing_field.hpp"

namespace tetmesh::generation {

enum class Mesher : int { kSeed = 0, kTetGen = 1 };

struct RegionSeed {
  double point[3] = {0, 0, 0};
  int32_t ref = 0;
};

struct GenerateOptions {
  Mesher mesher = Mesher::kSeed;
  // The connected part (between boundary triangles) holding a hole point gets no tets.
  std::vector<std::array<double, 3>> holes;
  // The connected part holding a region point gets that ref; other parts keep ref 0.
  std::vector<RegionSeed> regions;
  double feature_angle_deg = 30.0;  // ridges: dihedral angle more than this off flat
  bool optimize = true;             // run the convergence cycle at the end
  OptimizeOptions optimize_options;
  // After a max-only final optimizer (optimize_options.objective 1), this many rounds of the
  // local cycle's distribution smoothing over the whole mesh (0: none), as adapt does.
  int final_distribution_rounds = 4;
  uint32_t seed = 1;  // insertion order (BRIO); the result is deterministic for a seed
  GenerateOptions() { optimize_options.objective = static_cast<int>(OptimizeObjective::kMaxOnly); }
};

struct GenerateStage {
  std::string name;  // "check", "box", "tiling", "boundary nodes", "recovery", "outside",
                     // "refinement", "simply partitioned", "optimize", "tetgen"
  double seconds = 0;
  double cpu_seconds = 0;  // of the process (all threads), for profiling on a busy machine
};

struct GenerateReport {
  int64_t surface_nodes = 0, surface_triangles = 0;
  int64_t recovered_by_flips = 0;       // surface triangles missing after insertion, recovered
  int64_t steiner_points = 0;           // interior Steiner points added by the recovery
  int64_t missing_after_insertion = 0;  // surface triangles not faces once the nodes are in
  int64_t recovered_with_steiner = 0;   // of those, recovered only after Steiner points
  int64_t interior_points = 0;          // pseudo-tiling points kept
  int64_t refinement_points = 0;        // points added by the sizing-driven refinement
  int64_t apex_points = 0;              // kept best-apex points of bad boundary tets
  int64_t apex_moves = 0;               // kept apex moves (line searches and plateau moves)
  int64_t simply_partitioned_removed = 0;
  int64_t nodes = 0, tets = 0;
  double max_wcn = 0, min_dihedral_deg = 0;
  double volume = 0;  // sum of the tet volumes
  OptimizeReport optimize;
  std::vector<GenerateStage> stages;
  double seconds = 0;
};

struct GenerateProgress {
  const char* stage;  // as GenerateStage::name
  double fraction;    // of the whole run, [0, 1]
};
// Return true to cancel: the call throws Error(Status::kCancelled) at the next safe point.
using GenerateProgressFn = std::function<bool(const GenerateProgress&)>;

// sizing == nullptr: the default field from the surface (sizing::VdbSizing::from_surface with
// hgrad 1.3). Throws Error(kInvalidMesh) for a surface that surface::check_surface refuses and
// for triangles that cannot be recovered (naming the first few and the count),
// Error(kInvalidArgument) for bad options, Error(kUnsupported) for kTetGen in a build without
// TetGen, Error(kCancelled) when progress asks.
io::MeshData generate_mesh(const io::SurfaceData& surface, const sizing::SizingField* sizing,
                           const GenerateOptions& options, GenerateReport* report = nullptr,
                           const GenerateProgressFn& progress = {}, const LogFn& log = {});

}  // namespace tetmesh::generation
