/* tetmesh: tetrahedral mesh optimization behind a stable C ABI (C99, usable from C++).
 *
 * Conventions
 *  - Every function that can fail returns tetmesh_status: 0 ok, > 0 partial success (the
 *    mesh is valid), < 0 error. On error tetmesh_last_error() holds a message naming the
 *    function and the offending argument or element, and the handle is left exactly as it
 *    was before the call (one documented exception: TETMESH_CANCELLED from tetmesh_optimize
 *    keeps the valid, no-worse partial result).
 *  - Nothing is printed, nothing exits, no global mutable state: different handles may be
 *    used from different threads at the same time; one handle from one thread at a time.
 *  - Node and tet indices are int32_t in the index base of the handle (0 or 1). Coordinates
 *    are 3 doubles per node, tets 4 node ids per tet, triangles 3 node ids per triangle.
 *    Tets are positively oriented: det(v1-v0, v2-v0, v3-v0) > 0.
 *  - Structs the library fills start with size_t struct_size: the caller sets it to
 *    sizeof(the struct it was compiled with), the library fills only what fits, so old
 *    callers keep working when fields are appended.
 */
#ifndef TETMESH_H_
#define TETMESH_H_

#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__) || defined(__clang__)
#define TETMESH_API __attribute__((visibility("default")))
#else
#define TETMESH_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define TETMESH_VERSION_MAJOR 0
#define TETMESH_VERSION_MINOR 1
#define TETMESH_VERSION_PATCH 0
/* MAJOR * 10000 + MINOR * 100 + PATCH, the value tetmesh_version() returns. */
#define TETMESH_VERSION_NUMBER \
  (TETMESH_VERSION_MAJOR * 10000 + TETMESH_VERSION_MINOR * 100 + TETMESH_VERSION_PATCH)

/* True (1) when this library can be used by a program compiled against this header. */
#define TETMESH_VERSION_IS_COMPATIBLE() (tetmesh_version_compatible(TETMESH_VERSION_NUMBER))

/* Values match tetmesh::Status in core/common/status.hpp. */
typedef enum tetmesh_status {
  TETMESH_OK = 0,
  TETMESH_STOPPED_EARLY = 1, /* partial success: mesh valid, optimizer ran out of cycles */
  TETMESH_ERROR_INVALID_ARGUMENT = -1,
  TETMESH_ERROR_INVALID_MESH = -2,
  TETMESH_ERROR_IO = -3,
  TETMESH_ERROR_OUT_OF_MEMORY = -4,
  TETMESH_CANCELLED = -5,
  TETMESH_ERROR_UNSUPPORTED = -6,
  TETMESH_ERROR_INTERNAL = -7
} tetmesh_status;

/* Why tetmesh_optimize stopped (tetmesh_report.stop_reason). */
typedef enum tetmesh_stop_reason {
  TETMESH_STOP_CONVERGED = 0,      /* no tet above the threshold left, nothing more to do */
  TETMESH_STOP_NO_IMPROVEMENT = 1, /* a cycle lowered the max cost less than min_improvement */
  TETMESH_STOP_CYCLE_LIMIT = 2,    /* ran all cycles */
  TETMESH_STOP_CANCELLED = 3       /* the progress callback asked to stop */
} tetmesh_stop_reason;

/* Per-tet measures for tetmesh_tet_measure. */
typedef enum tetmesh_measure {
  TETMESH_MEASURE_WCN = 0,          /* weighted condition number, +inf when inverted */
  TETMESH_MEASURE_COST = 1,         /* cost c_W = 1 - 1/WCN (>= 1 when inverted) */
  TETMESH_MEASURE_ASPECT_RATIO = 2, /* r_c / (3 r_i), +inf when inverted */
  TETMESH_MEASURE_MIN_DIHEDRAL = 3, /* smallest dihedral angle, degrees */
  TETMESH_MEASURE_MAX_DIHEDRAL = 4, /* largest dihedral angle, degrees */
  TETMESH_MEASURE_VOLUME = 5,       /* signed volume */
  TETMESH_MEASURE_REGION = 6        /* region reference, as a double */
} tetmesh_measure;

/* Log message levels (values match tetmesh::LogLevel); a higher level is more verbose. */
typedef enum tetmesh_log_level {
  TETMESH_LOG_ERROR = 0,
  TETMESH_LOG_WARNING = 1,
  TETMESH_LOG_INFO = 2,
  TETMESH_LOG_DEBUG = 3
} tetmesh_log_level;

/* Receives one log line (level: tetmesh_log_level; message valid only during the call), on
 * the thread running the call that logs (tetmesh_optimize). */
typedef void (*tetmesh_log_fn)(int level, const char* message, void* user_data);

typedef struct tetmesh_handle tetmesh_t;          /* opaque: mesh, index base, log sink */
typedef struct tetmesh_options tetmesh_options_t; /* opaque: optimizer options by key */

/* Result of tetmesh_optimize (from the engine's OptimizeReport). */
typedef struct tetmesh_report {
  size_t struct_size; /* set by the caller: sizeof(tetmesh_report) */
  double initial_max_cost, final_max_cost;
  double initial_max_wcn, final_max_wcn;
  int64_t flips_2_3, flips_3_2, flips_4_4;
  int64_t edge_removals;  /* edge rings of 5 and more tets removed */
  int64_t boundary_flips; /* boundary 2-2 and boundary edge flips */
  int64_t node_moves;     /* accepted node moves, summed over sweeps */
  int cycles_run;
  int stop_reason; /* tetmesh_stop_reason */
  double seconds;
} tetmesh_report;

/* Passed to the progress callback; struct_size is set by the library. */
typedef struct tetmesh_progress {
  size_t struct_size;
  const char* stage; /* "topology", "smoothing", "cycle" (a cycle ended), "final topology" */
  int cycle, cycles;
  double fraction; /* of the whole run, [0, 1] */
  double max_cost;
  int64_t flips, node_moves;
  double seconds;
} tetmesh_progress;

/* Called from inside tetmesh_optimize on the calling thread; return non-zero to cancel. */
typedef int (*tetmesh_progress_fn)(const tetmesh_progress* info, void* user_data);

/* The seed's statistics table. Distributions are over tets with positive volume, in the
 * order min, 20th, 40th percentile, median, 60th, 80th percentile, max (nearest rank). */
typedef struct tetmesh_quality_stats {
  size_t struct_size; /* set by the caller: sizeof(tetmesh_quality_stats) */
  int64_t node_count, tet_count;
  double wcn[7];
  double aspect_ratio[7];
  double min_dihedral_deg, max_dihedral_deg;
  double max_cost;
  int64_t wcn_at_least_2; /* tets with WCN >= 2, inverted ones included */
  int64_t inverted;       /* tets with volume <= 0 */
} tetmesh_quality_stats;

/* ---- version, status, errors ---- */

/* Run-time version, TETMESH_VERSION_NUMBER of the library actually loaded. */
TETMESH_API int tetmesh_version(void);
/* 1 if a program built against header_version (TETMESH_VERSION_NUMBER) can use this library
 * (same major, same minor while major is 0, library not older), else 0. */
TETMESH_API int tetmesh_version_compatible(int header_version);
/* Static name of a status code, e.g. "invalid argument"; never NULL. */
TETMESH_API const char* tetmesh_status_string(tetmesh_status status);
/* Static name of a stop reason, e.g. "converged"; never NULL. */
TETMESH_API const char* tetmesh_stop_reason_string(int stop_reason);
/* Message of the last failed call on this thread ("" if none); valid until the next failure. */
TETMESH_API const char* tetmesh_last_error(void);

/* ---- handles ---- */

/* Builds a mesh from arrays in index base 0 or 1; validates indices, finite coordinates,
 * positive volumes and manifold faces. tet_refs (region per tet) may be NULL (all 0). */
TETMESH_API tetmesh_status tetmesh_create(tetmesh_t** out, int index_base, int64_t nnodes,
                                          const double* xyz, int64_t ntets, const int32_t* tets,
                                          const int32_t* tet_refs);
/* Frees a handle; NULL is fine. */
TETMESH_API void tetmesh_destroy(tetmesh_t* mesh);
/* Deep copy of a handle, index base included. */
TETMESH_API tetmesh_status tetmesh_clone(const tetmesh_t* mesh, tetmesh_t** out);
/* Changes the index base (0 or 1) used by all later calls on this handle. */
TETMESH_API tetmesh_status tetmesh_set_index_base(tetmesh_t* mesh, int index_base);
/* The handle's index base. */
TETMESH_API tetmesh_status tetmesh_get_index_base(const tetmesh_t* mesh, int* index_base);
/* Per-handle log sink (copied by tetmesh_clone; default none: silent): messages with level <=
 * max_level (a tetmesh_log_level) go to fn(level, message, user_data); fn NULL turns it off. */
TETMESH_API tetmesh_status tetmesh_set_log_callback(tetmesh_t* mesh, tetmesh_log_fn fn,
                                                    void* user_data, int max_level);

/* ---- files (by extension: .mesh .meshb .node/.ele .vtu) ---- */

/* Reads a volume mesh; the file's Triangles become the boundary, RequiredVertices fixed nodes.
 * The new handle has index base 0. */
TETMESH_API tetmesh_status tetmesh_read(const char* path, tetmesh_t** out);
/* Writes the mesh with its boundary and fixed nodes; .vtu gets per-tet cell data wcn, cost,
 * aspect_ratio, min_dihedral and region. */
TETMESH_API tetmesh_status tetmesh_write(const tetmesh_t* mesh, const char* path);
/* Volume mesh of a closed surface file (.off .stl .obj .mesh) by TetGen with the given switches
 * (e.g. "pq1.414Y"); TETMESH_ERROR_UNSUPPORTED when built without TetGen. Index base 0. */
TETMESH_API tetmesh_status tetmesh_generate_tetgen(const char* surface_path, const char* switches,
                                                   tetmesh_t** out);

/* ---- constraints ---- */

/* Declares boundary triangles (faces of the mesh, any winding) with tags (NULL: all 0); they
 * are added to the hull and region-interface faces, which are always boundary, and retag
 * them where they coincide. All triangles are checked before any is applied. */
TETMESH_API tetmesh_status tetmesh_set_boundary(tetmesh_t* mesh, int64_t ntri, const int32_t* tri,
                                                const int32_t* tags);
/* Replaces the set of fixed nodes (never moved by the optimizer); n == 0 clears it. */
TETMESH_API tetmesh_status tetmesh_set_fixed_nodes(tetmesh_t* mesh, int64_t n,
                                                   const int32_t* nodes);

/* ---- options (keys: cycles, sweeps, threshold, beta, tolerance, max_ring, boundary_flips,
 *      mode, min_improvement) ---- */

/* New option set holding the defaults. */
TETMESH_API tetmesh_status tetmesh_options_create(tetmesh_options_t** out);
/* Frees an option set; NULL is fine. */
TETMESH_API void tetmesh_options_destroy(tetmesh_options_t* options);
/* Sets an option; unknown keys and values outside the bounds are rejected. */
TETMESH_API tetmesh_status tetmesh_options_set_int(tetmesh_options_t* options, const char* key,
                                                   int64_t value);
/* Sets an option; integer options accept only integral values. */
TETMESH_API tetmesh_status tetmesh_options_set_real(tetmesh_options_t* options, const char* key,
                                                    double value);
/* Reads an option's current value (integer options as their exact value). */
TETMESH_API tetmesh_status tetmesh_options_get_real(const tetmesh_options_t* options,
                                                    const char* key, double* value);
/* Bounds and default of an option by key; any output pointer may be NULL. */
TETMESH_API tetmesh_status tetmesh_options_get_bounds(const char* key, double* min_value,
                                                      double* max_value, double* default_value);
/* Number of option keys, for enumeration with tetmesh_options_info. */
TETMESH_API int tetmesh_options_count(void);
/* Key, one-line doc and integer-ness of option index in [0, count); outputs may be NULL.
 * The strings are static. */
TETMESH_API tetmesh_status tetmesh_options_info(int index, const char** key, const char** doc,
                                                int* is_integer);

/* ---- optimization ---- */

/* Runs the mesh convergence cycle (flips + smoothing); never makes the max cost worse, keeps
 * the boundary, fixed nodes and the node count. options NULL: defaults. report and progress
 * may be NULL. Returns TETMESH_OK, TETMESH_STOPPED_EARLY (cycle limit reached; mesh valid and
 * improved), TETMESH_CANCELLED (progress returned non-zero; the mesh holds the valid partial
 * result and the report is filled) or an error (mesh unchanged). */
TETMESH_API tetmesh_status tetmesh_optimize(tetmesh_t* mesh, const tetmesh_options_t* options,
                                            tetmesh_report* report, tetmesh_progress_fn progress,
                                            void* user_data);

/* ---- quality ---- */

/* Cost c_W per tet (per_tet may be NULL, else ntets values) and the max cost. */
TETMESH_API tetmesh_status tetmesh_cost(const tetmesh_t* mesh, double* per_tet, double* max_cost);
/* One measure per tet, ntets values in tet order. */
TETMESH_API tetmesh_status tetmesh_tet_measure(const tetmesh_t* mesh, tetmesh_measure measure,
                                               double* per_tet);
/* The seed's statistics table of the mesh. */
TETMESH_API tetmesh_status tetmesh_quality(const tetmesh_t* mesh, tetmesh_quality_stats* stats);
/* Full validity check (positive volumes, adjacency, tags); TETMESH_ERROR_INVALID_MESH with the
 * message on failure, *bad_tet (nullable) = offending tet in the handle's base, or -1. */
TETMESH_API tetmesh_status tetmesh_check(const tetmesh_t* mesh, int64_t* bad_tet);

/* ---- arrays back ---- */

/* Node and live tet counts. */
TETMESH_API tetmesh_status tetmesh_get_sizes(const tetmesh_t* mesh, int64_t* nnodes,
                                             int64_t* ntets);
/* Copies 3 * nnodes coordinates. */
TETMESH_API tetmesh_status tetmesh_get_nodes(const tetmesh_t* mesh, double* xyz);
/* Copies 4 * ntets node ids (handle's base) and ntets region refs (refs may be NULL). */
TETMESH_API tetmesh_status tetmesh_get_tets(const tetmesh_t* mesh, int32_t* tets, int32_t* refs);
/* Number of boundary triangles (hull, region interfaces and declared ones). */
TETMESH_API tetmesh_status tetmesh_get_boundary_sizes(const tetmesh_t* mesh, int64_t* ntri);
/* Copies 3 * ntri node ids (outward winding, canonical order) and ntri tags (tags nullable). */
TETMESH_API tetmesh_status tetmesh_get_boundary(const tetmesh_t* mesh, int32_t* tris,
                                                int32_t* tags);
/* Number of user-fixed nodes. */
TETMESH_API tetmesh_status tetmesh_get_fixed_node_count(const tetmesh_t* mesh, int64_t* n);
/* Copies the user-fixed node ids in increasing order. */
TETMESH_API tetmesh_status tetmesh_get_fixed_nodes(const tetmesh_t* mesh, int32_t* nodes);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* TETMESH_H_ */
