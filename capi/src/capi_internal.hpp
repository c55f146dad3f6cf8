// Shared pieces of the C API implementation: the handle structs, the exception barrier and
// argument validation. Nothing here is exported; only tetmesh_* functions are.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "mesh/tet_mesh.hpp"
#include "optimize/optimize.hpp"
#include "tetmesh.h"

// The tag is not `struct tetmesh`: that name is the engine's namespace, and a class and a
// namespace of one name cannot share the global scope in C++.
// Live handles are known by address to the registry below, which every entry point asks
// before it dereferences a pointer.
struct tetmesh_handle {
  tetmesh::TetMesh mesh;  // always compacted: tet slot i is the i-th tet of the C arrays
  int base = 0;
  // Log sink (tetmesh_set_log_callback): none by default, so the library is silent.
  tetmesh_log_fn log_fn = nullptr;
  void* log_user_data = nullptr;
  int log_max_level = TETMESH_LOG_INFO;
  // INFO notes from building the mesh (e.g. it was reoriented), passed to the log callback
  // when one is set: a new handle has none yet.
  std::vector<std::string> notes;
  // Input node of each node for a handle made by tetmesh_adapt (-1: a new node); empty
  // otherwise (every node is its own origin).
  std::vector<int32_t> node_origin;
};

struct tetmesh_options {
  tetmesh::OptimizeOptions options;
  // The keys the caller set, in order: tetmesh_adapt takes these (and only these) over its
  // own final-optimizer defaults, which differ from the optimizer's.
  std::vector<std::string> keys_set;
  // Generation only (tetmesh_options_set_holes / _set_regions): 3 coordinates a point.
  std::vector<double> hole_points;
  std::vector<double> region_points;
  std::vector<int32_t> region_refs;
};

namespace tetmesh::sizing {
class SizingField;
struct SizingParams;
}  // namespace tetmesh::sizing

namespace tetmesh::capi {

// The engine's enums and the header's, value for value.
static_assert(static_cast<int>(Status::kOk) == TETMESH_OK);
static_assert(static_cast<int>(Status::kStoppedEarly) == TETMESH_STOPPED_EARLY);
static_assert(static_cast<int>(Status::kInvalidArgument) == TETMESH_ERROR_INVALID_ARGUMENT);
static_assert(static_cast<int>(Status::kInvalidMesh) == TETMESH_ERROR_INVALID_MESH);
static_assert(static_cast<int>(Status::kIoError) == TETMESH_ERROR_IO);
static_assert(static_cast<int>(Status::kOutOfMemory) == TETMESH_ERROR_OUT_OF_MEMORY);
static_assert(static_cast<int>(Status::kCancelled) == TETMESH_CANCELLED);
static_assert(static_cast<int>(Status::kUnsupported) == TETMESH_ERROR_UNSUPPORTED);
static_assert(static_cast<int>(Status::kInternal) == TETMESH_ERROR_INTERNAL);
static_assert(static_cast<int>(Status::kBufferTooSmall) == TETMESH_ERROR_BUFFER_TOO_SMALL);
static_assert(static_cast<int>(StopReason::kConverged) == TETMESH_STOP_CONVERGED);
static_assert(static_cast<int>(StopReason::kNoImprovement) == TETMESH_STOP_NO_IMPROVEMENT);
static_assert(static_cast<int>(StopReason::kCycleLimit) == TETMESH_STOP_CYCLE_LIMIT);
static_assert(static_cast<int>(StopReason::kCancelled) == TETMESH_STOP_CANCELLED);
static_assert(static_cast<int>(LogLevel::kError) == TETMESH_LOG_ERROR);
static_assert(static_cast<int>(LogLevel::kWarning) == TETMESH_LOG_WARNING);
static_assert(static_cast<int>(LogLevel::kInfo) == TETMESH_LOG_INFO);
static_assert(static_cast<int>(LogLevel::kDebug) == TETMESH_LOG_DEBUG);

// Every defined status, for the guarded() barrier and tetmesh_status_string.
inline bool is_error_status(int code) {
  return code <= TETMESH_ERROR_INVALID_ARGUMENT && code >= TETMESH_ERROR_BUFFER_TOO_SMALL;
}

// The registry of live handles and option sets (mutex + set of addresses). A pointer is
// looked up before it is ever dereferenced, so a stale (destroyed) or foreign pointer is
// refused without reading freed memory. An address freed and then reused by a new object is
// live again: no registry of addresses can tell the two apart (docs/c-abi.md).
enum class Kind { kMesh, kOptions, kSizing, kLocator };
void register_live(Kind kind, const void* pointer);
// Removes the pointer; false if it was not live (then nothing is freed).
bool unregister_live(Kind kind, const void* pointer);
bool is_live(Kind kind, const void* pointer);

// Records the message of a failure for tetmesh_last_error() and returns status.
tetmesh_status set_error(tetmesh_status status, const char* function, const char* message) noexcept;

// An InvalidArgument error with "function: message".
[[noreturn]] inline void invalid(const std::string& message) {
  fail(Status::kInvalidArgument, message);
}

// The exception barrier every entry point runs its body in: the body returns a status (or
// throws), every exception becomes a status plus a thread-local message.
template <typename F>
tetmesh_status guarded(const char* function, F&& body) noexcept {
  try {
    return body();
  } catch (const Error& e) {
    int code = static_cast<int>(e.status());
    // An Error carrying a non-error status would read as success to the caller.
    if (!is_error_status(code)) code = TETMESH_ERROR_INTERNAL;
    return set_error(static_cast<tetmesh_status>(code), function, e.what());
  } catch (const std::bad_alloc&) {
    return set_error(TETMESH_ERROR_OUT_OF_MEMORY, function, "out of memory");
  } catch (const std::exception& e) {
    return set_error(TETMESH_ERROR_INTERNAL, function, e.what());
  } catch (...) {
    return set_error(TETMESH_ERROR_INTERNAL, function, "unknown exception");
  }
}

inline void require(const void* pointer, const char* name) {
  if (!pointer) invalid(std::string(name) + " is NULL");
}

inline void require_live(const tetmesh_handle* mesh) {
  require(mesh, "mesh");
  if (!is_live(Kind::kMesh, mesh))
    invalid(
        "mesh is not a live tetmesh handle (destroyed, or not made by tetmesh_create, "
        "tetmesh_read, tetmesh_generate_tetgen or tetmesh_clone)");
}

inline void require_live(const tetmesh_options* options) {
  require(options, "options");
  if (!is_live(Kind::kOptions, options))
    invalid("options is not a live option set (destroyed, or not made by tetmesh_options_create)");
}

inline void note_key_set(tetmesh_options& options, const char* key) {
  for (const std::string& k : options.keys_set)
    if (k == key) return;
  options.keys_set.emplace_back(key);
}

// A handle the registry knows, taking ownership; the pointer for the caller.
tetmesh_t* publish(std::unique_ptr<tetmesh_handle> handle);

// The caller's capacity (items) against the needed count: BUFFER_TOO_SMALL naming the
// function, the argument and the size, e.g. "capacity = 10 tets is too small, the mesh has
// 12 tets" (the barrier prefixes the function name).
inline void check_capacity(int64_t capacity, int64_t needed, const char* items) {
  if (capacity < 0) invalid("capacity = " + std::to_string(capacity) + " must not be negative");
  if (capacity < needed)
    fail(Status::kBufferTooSmall, "capacity = " + std::to_string(capacity) + " " + items +
                                      " is too small, the mesh has " + std::to_string(needed) +
                                      " " + items);
}

inline const tetmesh_handle& require_mesh(const tetmesh_t* mesh) {
  require_live(mesh);
  return *mesh;
}

inline tetmesh_handle& require_mesh(tetmesh_t* mesh) {
  require_live(mesh);
  return *mesh;
}

inline void check_base(int base) {
  if (base != 0 && base != 1) invalid("index_base = " + std::to_string(base) + " must be 0 or 1");
}

// A count given by the caller: in [min_value, max_value], named in the message.
inline void check_count(int64_t value, const char* name, int64_t min_value, int64_t max_value) {
  if (value < min_value || value > max_value)
    invalid(std::string(name) + " = " + std::to_string(value) + " is out of range [" +
            std::to_string(min_value) + ", " + std::to_string(max_value) + "]");
}

// Converts `count` groups of `width` indices from `base` to 0-based, checking each against
// [base, base + limit). Names the element in the caller's base: "triangle 17 node 3 = 0 out
// of range [1, 500]".
std::vector<int32_t> indices_from_base(const int32_t* in, int64_t count, int width, int base,
                                       int32_t limit, const char* element, const char* part);

// 0-based indices to the caller's base, into a caller buffer.
inline void indices_to_base(const std::vector<int32_t>& in, int base, int32_t* out) {
  for (size_t i = 0; i < in.size(); ++i) out[i] = in[i] + base;
}

// Copies a filled struct into a caller struct whose first member is its size, leaving out
// what does not fit (older callers) and keeping the caller's struct_size.
template <typename T>
void copy_sized(const T& full, T* out, const char* name) {
  require(out, name);
  const size_t size = out->struct_size;
  if (size < sizeof(size_t))
    invalid(std::string(name) + "->struct_size = " + std::to_string(size) +
            " is too small (set it to sizeof the struct)");
  const size_t n = size < sizeof(T) ? size : sizeof(T);
  std::memcpy(reinterpret_cast<char*>(out) + sizeof(size_t),
              reinterpret_cast<const char*>(&full) + sizeof(size_t), n - sizeof(size_t));
}

// Per-tet values of one measure over the live tets, in compacted order. `measure` is the
// caller's int, range-checked before any cast to the enum.
std::vector<double> tet_measure(const TetMesh& mesh, int measure);

// The field of a live sizing handle (shared: the handle may be destroyed while it is used on
// another thread only against the ABI's rules, but the field outlives the call either way).
std::shared_ptr<const sizing::SizingField> sizing_field(const tetmesh_sizing_t* sizing);
// hmin, hmax, hgrad of an option set (NULL: defaults), validated.
sizing::SizingParams sizing_params(const tetmesh_options_t* options);

// Builds a handle's mesh through TetMesh::from_arrays (the one validation path), recording
// the INFO note of a reorientation.
void set_mesh(tetmesh_handle& handle, TetMesh mesh);
// The body of tetmesh_create and tetmesh_create_flags: validates the counts and pointers,
// copies the arrays and publishes a new handle into *out (NULL on failure). Throws.
void create_mesh(tetmesh_t** out, int index_base, int64_t nnodes, const double* xyz, int64_t ntets,
                 const int32_t* tets, const int32_t* tet_refs, bool allow_inverted);

}  // namespace tetmesh::capi
