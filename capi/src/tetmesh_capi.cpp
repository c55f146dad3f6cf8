// C API: errors, handles, constraints and array access. Every entry point runs inside
// capi::guarded, validates its arguments before touching the handle, and converts indices
// between the handle's base and the engine's 0-based arrays.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "capi_internal.hpp"
#include "common/geometry.hpp"
#include "quality/quality.hpp"
#include "quality/statistics.hpp"

namespace tetmesh::capi {

namespace {

// The only mutable state of the library: per thread, so threads never share it.
thread_local std::string t_last_error;
// Used when recording the message itself runs out of memory.
thread_local const char* t_fallback_error = nullptr;

// Never destroyed: handles may still be destroyed from atexit handlers or static destructors.
struct Registry {
  std::mutex mutex;
  std::unordered_set<const void*> live[4];  // by Kind
};

Registry& registry() {
  static Registry* const r = new Registry();
  return *r;
}

constexpr int64_t kMaxNodes = std::numeric_limits<int32_t>::max();
// Neighbor codes are 4 * tet + face in an int32_t.
constexpr int64_t kMaxTets = std::numeric_limits<int32_t>::max() / 4;

}  // namespace

void register_live(Kind kind, const void* pointer) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.live[static_cast<int>(kind)].insert(pointer);
}

bool unregister_live(Kind kind, const void* pointer) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.live[static_cast<int>(kind)].erase(pointer) == 1;
}

bool is_live(Kind kind, const void* pointer) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.live[static_cast<int>(kind)].count(pointer) == 1;
}

tetmesh_t* publish(std::unique_ptr<tetmesh_handle> handle) {
  register_live(Kind::kMesh, handle.get());  // may throw bad_alloc: the handle is freed then
  return handle.release();
}

void set_mesh(tetmesh_handle& handle, TetMesh mesh) {
  handle.mesh = std::move(mesh);
  if (handle.mesh.reoriented())
    handle.notes.push_back("reoriented: all " + std::to_string(handle.mesh.live_tet_count()) +
                           " tets were negatively oriented (det(v1-v0, v2-v0, v3-v0) < 0), "
                           "nodes 2 and 3 of every tet were swapped");
}

void create_mesh(tetmesh_t** out, int index_base, int64_t nnodes, const double* xyz, int64_t ntets,
                 const int32_t* tets, const int32_t* tet_refs, bool allow_inverted) {
  require(out, "out");
  *out = nullptr;
  check_base(index_base);
  check_count(nnodes, "nnodes", 1, kMaxNodes);
  check_count(ntets, "ntets", 1, kMaxTets);
  require(xyz, "xyz");
  require(tets, "tets");
  // Everything else about the arrays is checked once, by the engine, in the caller's base.
  std::vector<double> coords(xyz, xyz + 3 * nnodes);
  std::vector<int32_t> tet_nodes(tets, tets + 4 * ntets);
  std::vector<int32_t> refs;
  if (tet_refs) refs.assign(tet_refs, tet_refs + ntets);
  auto handle = std::make_unique<tetmesh_handle>();
  set_mesh(*handle, TetMesh::from_arrays(std::move(coords), std::move(tet_nodes), std::move(refs),
                                         index_base, allow_inverted));
  handle->base = index_base;
  *out = publish(std::move(handle));
}

tetmesh_status set_error(tetmesh_status status, const char* function,
                         const char* message) noexcept {
  try {
    t_last_error.assign(function);
    t_last_error.append(": ");
    t_last_error.append(message ? message : "");
    t_fallback_error = nullptr;
  } catch (...) {
    t_fallback_error = "out of memory while recording an error message";
  }
  return status;
}

std::vector<int32_t> indices_from_base(const int32_t* in, int64_t count, int width, int base,
                                       int32_t limit, const char* element, const char* part) {
  std::vector<int32_t> out(static_cast<size_t>(count) * width);
  for (int64_t i = 0; i < count; ++i)
    for (int k = 0; k < width; ++k) {
      const int32_t given = in[i * width + k];
      const int64_t v = static_cast<int64_t>(given) - base;
      if (v < 0 || v >= limit) {
        std::string what = std::string(element) + " " + std::to_string(i + base);
        if (part) what += std::string(" ") + part + " " + std::to_string(k + base);
        invalid(what + " = " + std::to_string(given) + " out of range [" + std::to_string(base) +
                ", " + std::to_string(static_cast<int64_t>(limit) - 1 + base) + "]");
      }
      out[i * width + k] = static_cast<int32_t>(v);
    }
  return out;
}

std::vector<double> tet_measure(const TetMesh& mesh, int measure) {
  if (measure < TETMESH_MEASURE_WCN || measure > TETMESH_MEASURE_REGION)
    invalid("measure = " + std::to_string(measure) + " is out of range [" +
            std::to_string(TETMESH_MEASURE_WCN) + ", " + std::to_string(TETMESH_MEASURE_REGION) +
            "] (a tetmesh_measure)");
  std::vector<double> out;
  out.reserve(mesh.live_tet_count());
  const int32_t slots = mesh.tet_slot_count();
  for (int32_t t = 0; t < slots; ++t) {
    if (!mesh.tet_alive(t)) continue;
    const int32_t* n = mesh.tet(t);
    const double *a = mesh.node(n[0]), *b = mesh.node(n[1]), *c = mesh.node(n[2]),
                 *d = mesh.node(n[3]);
    double angles[6];
    switch (static_cast<tetmesh_measure>(measure)) {
      case TETMESH_MEASURE_WCN:
        out.push_back(quality::wcn(a, b, c, d));
        break;
      case TETMESH_MEASURE_COST:
        out.push_back(quality::cost(a, b, c, d));
        break;
      case TETMESH_MEASURE_ASPECT_RATIO:
        out.push_back(quality::aspect_ratio(a, b, c, d));
        break;
      case TETMESH_MEASURE_MIN_DIHEDRAL:
        quality::dihedral_angles(a, b, c, d, angles);
        out.push_back(*std::min_element(angles, angles + 6));
        break;
      case TETMESH_MEASURE_MAX_DIHEDRAL:
        quality::dihedral_angles(a, b, c, d, angles);
        out.push_back(*std::max_element(angles, angles + 6));
        break;
      case TETMESH_MEASURE_VOLUME:
        out.push_back(tetmesh::tet_volume(a, b, c, d));
        break;
      case TETMESH_MEASURE_REGION:
        out.push_back(mesh.region(t));
        break;
    }
  }
  return out;
}

}  // namespace tetmesh::capi

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::require;
using tetmesh::capi::require_mesh;

extern "C" {

int tetmesh_version(void) { return TETMESH_VERSION_NUMBER; }

int tetmesh_version_compatible(int header_version) {
  if (header_version < 0) return 0;
  const int major = header_version / 10000;
  const int minor = header_version / 100 % 100;
  // The rule of the CMake package (SameMinorVersion) and of the SOVERSION MAJOR.MINOR: same
  // major and minor, and a library patch level not older than the header's.
  if (major != TETMESH_VERSION_MAJOR || minor != TETMESH_VERSION_MINOR) return 0;
  return TETMESH_VERSION_NUMBER >= header_version ? 1 : 0;
}

const char* tetmesh_status_string(int status) {
  if (status == TETMESH_INVERTED_LEFT) return "inverted tets left";
  if (status < TETMESH_ERROR_BUFFER_TOO_SMALL || status > TETMESH_STOPPED_EARLY)
    return "unknown status";
  switch (static_cast<tetmesh_status>(status)) {
    case TETMESH_OK:
      return "ok";
    case TETMESH_STOPPED_EARLY:
      return "stopped early";
    case TETMESH_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case TETMESH_ERROR_INVALID_MESH:
      return "invalid mesh";
    case TETMESH_ERROR_IO:
      return "i/o error";
    case TETMESH_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case TETMESH_CANCELLED:
      return "cancelled";
    case TETMESH_ERROR_UNSUPPORTED:
      return "unsupported";
    case TETMESH_ERROR_INTERNAL:
      return "internal error";
    case TETMESH_ERROR_BUFFER_TOO_SMALL:
      return "buffer too small";
  }
  return "unknown status";
}

const char* tetmesh_stop_reason_string(int stop_reason) {
  // The engine's table is the only one; range-checked before the cast.
  if (stop_reason < TETMESH_STOP_CONVERGED || stop_reason > TETMESH_STOP_CANCELLED)
    return "unknown";
  return tetmesh::stop_reason_name(static_cast<tetmesh::StopReason>(stop_reason));
}

const char* tetmesh_last_error(void) {
  using namespace tetmesh::capi;
  return t_fallback_error ? t_fallback_error : t_last_error.c_str();
}

tetmesh_status tetmesh_create(tetmesh_t** out, int index_base, int64_t nnodes, const double* xyz,
                              int64_t ntets, const int32_t* tets, const int32_t* tet_refs) {
  return guarded("tetmesh_create", [&] {
    tetmesh::capi::create_mesh(out, index_base, nnodes, xyz, ntets, tets, tet_refs, false);
    return TETMESH_OK;
  });
}

void tetmesh_destroy(tetmesh_t* mesh) {
  // NULL is fine; a pointer that is not a live handle (destroyed already, or foreign) is
  // never dereferenced: the call records why in last_error and does nothing.
  if (!mesh) return;
  if (!tetmesh::capi::unregister_live(tetmesh::capi::Kind::kMesh, mesh)) {
    tetmesh::capi::set_error(TETMESH_ERROR_INVALID_ARGUMENT, "tetmesh_destroy",
                             "mesh is not a live tetmesh handle (destroyed already?); ignored");
    return;
  }
  delete mesh;
}

tetmesh_status tetmesh_clone(const tetmesh_t* mesh, tetmesh_t** out) {
  return guarded("tetmesh_clone", [&] {
    require(out, "out");
    *out = nullptr;
    const tetmesh_handle& h = require_mesh(mesh);
    *out = tetmesh::capi::publish(std::make_unique<tetmesh_handle>(h));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_set_index_base(tetmesh_t* mesh, int index_base) {
  return guarded("tetmesh_set_index_base", [&] {
    require_mesh(mesh);
    tetmesh::capi::check_base(index_base);
    mesh->base = index_base;
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_index_base(const tetmesh_t* mesh, int* index_base) {
  return guarded("tetmesh_get_index_base", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(index_base, "index_base");
    *index_base = h.base;
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_set_log_callback(tetmesh_t* mesh, tetmesh_log_fn fn, void* user_data,
                                        int max_level) {
  return guarded("tetmesh_set_log_callback", [&] {
    require_mesh(mesh);
    if (max_level < TETMESH_LOG_ERROR || max_level > TETMESH_LOG_DEBUG)
      invalid("max_level = " + std::to_string(max_level) + " is out of range [" +
              std::to_string(TETMESH_LOG_ERROR) + ", " + std::to_string(TETMESH_LOG_DEBUG) +
              "] (a tetmesh_log_level)");
    mesh->log_fn = fn;
    mesh->log_user_data = fn ? user_data : nullptr;
    mesh->log_max_level = max_level;
    // Notes of the handle's construction go to the first sink that takes INFO, once.
    if (fn && max_level >= TETMESH_LOG_INFO) {
      std::vector<std::string> notes = std::move(mesh->notes);
      mesh->notes.clear();
      for (const std::string& note : notes) fn(TETMESH_LOG_INFO, note.c_str(), user_data);
    }
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_set_boundary(tetmesh_t* mesh, int64_t ntri, const int32_t* tri,
                                    const int32_t* tags) {
  return guarded("tetmesh_set_boundary", [&] {
    using namespace tetmesh::capi;
    require_mesh(mesh);
    // Every triangle is a face of a tet, so there are at most 4 per tet.
    check_count(ntri, "ntri", 0, 4 * static_cast<int64_t>(mesh->mesh.live_tet_count()));
    if (ntri > 0) require(tri, "tri");
    std::vector<int32_t> tris =
        indices_from_base(tri, ntri, 3, mesh->base, mesh->mesh.node_count(), "triangle", "node");
    std::vector<int32_t> tag_values;
    if (tags && ntri > 0) tag_values.assign(tags, tags + ntri);
    // The engine finds every face before changing anything (strong guarantee).
    mesh->mesh.set_boundary_triangles(tris, tag_values, mesh->base);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_set_fixed_nodes(tetmesh_t* mesh, int64_t n, const int32_t* nodes) {
  return guarded("tetmesh_set_fixed_nodes", [&] {
    using namespace tetmesh::capi;
    require_mesh(mesh);
    check_count(n, "n", 0, kMaxNodes);
    if (n > 0) require(nodes, "nodes");
    std::vector<int32_t> ids =
        indices_from_base(nodes, n, 1, mesh->base, mesh->mesh.node_count(), "fixed node", nullptr);
    mesh->mesh.set_fixed_nodes(ids);  // ids are range-checked above
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_cost(const tetmesh_t* mesh, int64_t capacity, double* per_tet,
                            double* max_cost) {
  return guarded("tetmesh_cost", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(max_cost, "max_cost");
    if (per_tet) tetmesh::capi::check_capacity(capacity, h.mesh.live_tet_count(), "tets");
    const std::vector<double> cost = tetmesh::capi::tet_measure(h.mesh, TETMESH_MEASURE_COST);
    double worst = 0;
    for (double c : cost) worst = std::max(worst, c);
    if (per_tet) std::copy(cost.begin(), cost.end(), per_tet);
    *max_cost = worst;
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_tet_measure(const tetmesh_t* mesh, int measure, int64_t capacity,
                                   double* per_tet) {
  return guarded("tetmesh_tet_measure", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(per_tet, "per_tet");
    tetmesh::capi::check_capacity(capacity, h.mesh.live_tet_count(), "tets");
    const std::vector<double> values = tetmesh::capi::tet_measure(h.mesh, measure);
    std::copy(values.begin(), values.end(), per_tet);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_quality(const tetmesh_t* mesh, tetmesh_quality_stats* stats) {
  return guarded("tetmesh_quality", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(stats, "stats");
    const tetmesh::TetMesh& m = h.mesh;
    const tetmesh::quality::MeshQuality q = tetmesh::quality::mesh_quality(
        m.coordinates().data(), m.node_count(), m.tet(0), m.tet_slot_count());
    tetmesh_quality_stats full{};
    full.struct_size = sizeof(full);
    full.node_count = q.node_count;
    full.tet_count = q.tet_count;
    const tetmesh::quality::Distribution* d[2] = {&q.wcn, &q.aspect_ratio};
    double* dst[2] = {full.wcn, full.aspect_ratio};
    for (int i = 0; i < 2; ++i) {
      const double v[7] = {d[i]->min, d[i]->p20, d[i]->p40, d[i]->median,
                           d[i]->p60, d[i]->p80, d[i]->max};
      std::copy(v, v + 7, dst[i]);
    }
    full.min_dihedral_deg = q.min_dihedral_deg;
    full.max_dihedral_deg = q.max_dihedral_deg;
    full.max_cost = q.max_cost;
    full.wcn_at_least_2 = q.wcn_at_least_2;
    full.inverted = q.inverted;
    full.reoriented = m.reoriented() ? 1 : 0;
    tetmesh::capi::copy_sized(full, stats, "stats");
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_check(const tetmesh_t* mesh, int64_t* bad_tet) {
  return guarded("tetmesh_check", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    const tetmesh::MeshCheck c = h.mesh.check(true, h.base);
    if (bad_tet) *bad_tet = c.ok || c.tet < 0 ? -1 : static_cast<int64_t>(c.tet) + h.base;
    if (c.ok) return TETMESH_OK;
    const std::string message = c.message.empty() ? "mesh check failed" : c.message;
    return tetmesh::capi::set_error(TETMESH_ERROR_INVALID_MESH, "tetmesh_check", message.c_str());
  });
}

tetmesh_status tetmesh_get_sizes(const tetmesh_t* mesh, int64_t* nnodes, int64_t* ntets) {
  return guarded("tetmesh_get_sizes", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(nnodes, "nnodes");
    require(ntets, "ntets");
    *nnodes = h.mesh.node_count();
    *ntets = h.mesh.live_tet_count();
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_nodes(const tetmesh_t* mesh, int64_t capacity, double* xyz) {
  return guarded("tetmesh_get_nodes", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(xyz, "xyz");
    tetmesh::capi::check_capacity(capacity, h.mesh.node_count(), "nodes");
    const std::vector<double>& c = h.mesh.coordinates();
    std::copy(c.begin(), c.end(), xyz);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_tets(const tetmesh_t* mesh, int64_t capacity, int32_t* tets,
                                int32_t* refs) {
  return guarded("tetmesh_get_tets", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(tets, "tets");
    tetmesh::capi::check_capacity(capacity, h.mesh.live_tet_count(), "tets");
    // Both arrays are computed before either is written, so a failure writes nothing.
    const std::vector<int32_t> nodes = h.mesh.live_tet_nodes();
    std::vector<int32_t> regions;
    if (refs) regions = h.mesh.live_tet_regions();
    tetmesh::capi::indices_to_base(nodes, h.base, tets);
    if (refs) std::copy(regions.begin(), regions.end(), refs);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_boundary_sizes(const tetmesh_t* mesh, int64_t* ntri) {
  return guarded("tetmesh_get_boundary_sizes", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(ntri, "ntri");
    std::vector<int32_t> tris, tags;
    h.mesh.boundary_faces(tris, tags);
    *ntri = static_cast<int64_t>(tags.size());
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_boundary(const tetmesh_t* mesh, int64_t capacity, int32_t* tris,
                                    int32_t* tags) {
  return guarded("tetmesh_get_boundary", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(tris, "tris");
    std::vector<int32_t> faces, face_tags;
    h.mesh.boundary_faces(faces, face_tags);
    tetmesh::capi::check_capacity(capacity, static_cast<int64_t>(face_tags.size()), "triangles");
    tetmesh::capi::indices_to_base(faces, h.base, tris);
    if (tags) std::copy(face_tags.begin(), face_tags.end(), tags);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_fixed_node_count(const tetmesh_t* mesh, int64_t* n) {
  return guarded("tetmesh_get_fixed_node_count", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(n, "n");
    int64_t count = 0;
    for (int32_t v = 0; v < h.mesh.node_count(); ++v) count += h.mesh.node_fixed(v);
    *n = count;
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_get_fixed_nodes(const tetmesh_t* mesh, int64_t capacity, int32_t* nodes) {
  return guarded("tetmesh_get_fixed_nodes", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    int64_t count = 0;
    for (int32_t v = 0; v < h.mesh.node_count(); ++v) count += h.mesh.node_fixed(v);
    tetmesh::capi::check_capacity(capacity, count, "nodes");
    if (count > 0) require(nodes, "nodes");  // only needed when there is something to copy
    int64_t k = 0;
    for (int32_t v = 0; v < h.mesh.node_count(); ++v)
      if (h.mesh.node_fixed(v)) nodes[k++] = v + h.base;
    return TETMESH_OK;
  });
}

}  // extern "C"
