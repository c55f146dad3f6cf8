// C API: optimizer options by key (over the engine's option table) and tetmesh_optimize.
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "capi_internal.hpp"
#include "common/thread_count.hpp"

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::require;

namespace {

const tetmesh::OptionSpec& find_spec(const char* key) {
  require(key, "key");
  int count = 0;
  const tetmesh::OptionSpec* specs = tetmesh::option_specs(&count);
  for (int i = 0; i < count; ++i)
    if (std::string(specs[i].key) == key) return specs[i];
  invalid(std::string("unknown option key '") + key + "'");
}

tetmesh_report to_c_report(const tetmesh::OptimizeReport& r) {
  tetmesh_report c{};
  c.struct_size = sizeof(c);
  c.initial_max_cost = r.initial_max_cost;
  c.final_max_cost = r.final_max_cost;
  c.initial_max_wcn = r.initial_max_wcn;
  c.final_max_wcn = r.final_max_wcn;
  c.flips_2_3 = r.flips_2_3;
  c.flips_3_2 = r.flips_3_2;
  c.flips_4_4 = r.flips_4_4;
  c.edge_removals = r.edge_removals;
  c.boundary_flips = r.boundary_flips;
  c.node_moves = r.node_moves;
  c.cycles_run = r.cycles_run;
  c.stop_reason = static_cast<int>(r.stop_reason);
  c.seconds = r.seconds;
  c.initial_median_wcn = r.initial_median_wcn;
  c.final_median_wcn = r.final_median_wcn;
  c.initial_p80_wcn = r.initial_p80_wcn;
  c.final_p80_wcn = r.final_p80_wcn;
  c.initial_min_dihedral_deg = r.initial_min_dihedral_deg;
  c.final_min_dihedral_deg = r.final_min_dihedral_deg;
  c.distribution_flips = r.distribution_flips;
  c.distribution_moves = r.distribution_moves;
  c.distribution_fallback = r.distribution_fallback;
  c.last_improvement = static_cast<int>(r.last_improvement);
  c.node_move_flips = r.node_move_flips;
  c.multi_face_removals = r.multi_face_removals;
  c.lookahead_flip_flips = r.lookahead_flip_flips;
  c.lookahead_smooth_flips = r.lookahead_smooth_flips;
  return c;
}

}  // namespace

extern "C" {

tetmesh_status tetmesh_options_create(tetmesh_options_t** out) {
  return guarded("tetmesh_options_create", [&] {
    require(out, "out");
    *out = nullptr;
    auto options = std::make_unique<tetmesh_options>();
    tetmesh::capi::register_live(tetmesh::capi::Kind::kOptions, options.get());
    *out = options.release();
    return TETMESH_OK;
  });
}

void tetmesh_options_destroy(tetmesh_options_t* options) {
  // Destroying twice, or a pointer that never was an option set, is a harmless no-op.
  if (!options) return;
  if (!tetmesh::capi::unregister_live(tetmesh::capi::Kind::kOptions, options)) {
    tetmesh::capi::set_error(TETMESH_ERROR_INVALID_ARGUMENT, "tetmesh_options_destroy",
                             "options is not a live option set (destroyed already?); ignored");
    return;
  }
  delete options;
}

tetmesh_status tetmesh_options_set_int(tetmesh_options_t* options, const char* key, int64_t value) {
  return guarded("tetmesh_options_set_int", [&] {
    tetmesh::capi::require_live(options);
    require(key, "key");
    // int64 -> double is exact for every in-bounds value; huge ones fail the bounds check.
    tetmesh::set_option(options->options, key, static_cast<double>(value));
    tetmesh::capi::note_key_set(*options, key);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_options_set_real(tetmesh_options_t* options, const char* key, double value) {
  return guarded("tetmesh_options_set_real", [&] {
    tetmesh::capi::require_live(options);
    require(key, "key");
    tetmesh::set_option(options->options, key, value);
    tetmesh::capi::note_key_set(*options, key);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_options_get_real(const tetmesh_options_t* options, const char* key,
                                        double* value) {
  return guarded("tetmesh_options_get_real", [&] {
    tetmesh::capi::require_live(options);
    require(key, "key");
    require(value, "value");
    *value = tetmesh::get_option(options->options, key);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_options_get_bounds(const char* key, double* min_value, double* max_value,
                                          double* default_value) {
  return guarded("tetmesh_options_get_bounds", [&] {
    const tetmesh::OptionSpec& s = find_spec(key);
    if (min_value) *min_value = s.min_value;
    if (max_value) *max_value = s.max_value;
    if (default_value) *default_value = s.default_value;
    return TETMESH_OK;
  });
}

int tetmesh_options_count(void) {
  int count = 0;
  tetmesh::option_specs(&count);
  return count;
}

tetmesh_status tetmesh_options_info(int index, const char** key, const char** doc,
                                    int* is_integer) {
  return guarded("tetmesh_options_info", [&] {
    int count = 0;
    const tetmesh::OptionSpec* specs = tetmesh::option_specs(&count);
    tetmesh::capi::check_count(index, "index", 0, count - 1);
    if (key) *key = specs[index].key;
    if (doc) *doc = specs[index].doc;
    if (is_integer) *is_integer = specs[index].is_integer ? 1 : 0;
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_optimize(tetmesh_t* mesh, const tetmesh_options_t* options,
                                tetmesh_report* report, tetmesh_progress_fn progress,
                                void* user_data) {
  return guarded("tetmesh_optimize", [&]() -> tetmesh_status {
    tetmesh::capi::require_mesh(mesh);
    if (options) tetmesh::capi::require_live(options);
    if (report && report->struct_size < sizeof(size_t))
      invalid("report->struct_size = " + std::to_string(report->struct_size) +
              " is too small (set it to sizeof(tetmesh_report))");
    const tetmesh::OptimizeOptions opts = options ? options->options : tetmesh::OptimizeOptions();
    tetmesh::ProgressFn hook;
    if (progress)
      hook = [progress, user_data](const tetmesh::ProgressInfo& p) {
        tetmesh_progress info{};
        info.struct_size = sizeof(info);
        info.stage = p.stage;
        info.cycle = p.cycle;
        info.cycles = p.cycles;
        info.fraction = p.fraction;
        info.max_cost = p.max_cost;
        info.flips = p.flips;
        info.node_moves = p.node_moves;
        info.seconds = p.seconds;
        return progress(&info, user_data) != 0;
      };
    // No sink: no LogFn at all, so the engine does not even format its messages. The C
    // callback cannot throw; the lambda only filters by level and passes the text on.
    tetmesh::LogFn log;
    if (mesh->log_fn) {
      const tetmesh_log_fn fn = mesh->log_fn;
      void* const log_user_data = mesh->log_user_data;
      const int max_level = mesh->log_max_level;
      log = [fn, log_user_data, max_level](tetmesh::LogLevel level, const std::string& message) {
        const int l = static_cast<int>(level);
        if (l <= max_level) fn(l, message.c_str(), log_user_data);
      };
    }
    // Strong guarantee: the engine works in place, so keep the input to put back if it throws,
    // as a snapshot the engine's own fallbacks share (one kept input, not two copies).
    mesh->mesh.compact();  // a handle's mesh is compact already: nothing moves
    tetmesh::TetMeshSnapshot input = mesh->mesh.snapshot();
    // tetmesh_get_tet_origin afterwards names the tets of this call's input; on an error the
    // previous origins come back with the rest. (An empty snapshot origin list means origin t
    // at slot t: what reset_tet_origins gives, and what the engine is passed.)
    std::vector<int32_t> previous_origins = std::move(input.tet_origin);
    input.tet_origin.clear();
    mesh->mesh.reset_tet_origins();
    tetmesh::OptimizeReport r;
    try {
      r = tetmesh::optimize(mesh->mesh, opts, hook, log, &input);
      // Tet i of the C arrays is slot i, also for tetmesh_check's bad_tet.
      mesh->mesh.compact();
      // Never report success with an invalid mesh: the full check, then the input back. Tets
      // left inverted by the untangling are reported by TETMESH_INVERTED_LEFT, the rest holds.
      const tetmesh::MeshCheck c = mesh->mesh.check(r.final_inverted == 0, mesh->base,
                                                    tetmesh::resolve_thread_count(opts.threads));
      if (!c.ok)
        tetmesh::fail(tetmesh::Status::kInternal,
                      "the optimized mesh fails the check, the input is restored: " + c.message);
    } catch (...) {
      input.tet_origin = std::move(previous_origins);
      // The restore allocates the adjacency again (about 40 bytes a tet): release the failed
      // state first, so that after an out-of-memory error it has that memory to reuse.
      mesh->mesh = tetmesh::TetMesh();
      mesh->mesh.restore(std::move(input));
      throw;
    }
    const tetmesh_report full = to_c_report(r);
    if (report) tetmesh::capi::copy_sized(full, report, "report");
    switch (r.stop_reason) {
      case tetmesh::StopReason::kCancelled:
        return tetmesh::capi::set_error(TETMESH_CANCELLED, "tetmesh_optimize",
                                        "cancelled by the progress callback");
      case tetmesh::StopReason::kCycleLimit:
        return r.final_inverted > 0 ? static_cast<tetmesh_status>(TETMESH_INVERTED_LEFT)
                                    : TETMESH_STOPPED_EARLY;
      default:
        return r.final_inverted > 0 ? static_cast<tetmesh_status>(TETMESH_INVERTED_LEFT)
                                    : TETMESH_OK;
    }
  });
}

}  // extern "C"
