// Shared pieces of the C API implementation: the handle structs, the exception barrier and
// argument validation. Nothing here is exported; only tetmesh_* functions are.
#pragma once

#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "mesh/tet_mesh.hpp"
#include "optimize/optimize.hpp"
#include "tetmesh.h"

// The tag is not `struct tetmesh`: that name is the engine's namespace, and a class and a
// namespace of one name cannot share the global scope in C++.
struct tetmesh_handle {
  // Set while the handle lives: catches a pointer that never came from tetmesh_create and
  // (as far as freed memory still reads back) a handle used after tetmesh_destroy.
  static constexpr uint64_t kLiveMagic = 0x7465746d65736831ULL;  // "tetmesh1"
  uint64_t magic = kLiveMagic;
  tetmesh::TetMesh mesh;  // always compacted: tet slot i is the i-th tet of the C arrays
  int base = 0;
  // Log sink (tetmesh_set_log_callback): none by default, so the library is silent.
  tetmesh_log_fn log_fn = nullptr;
  void* log_user_data = nullptr;
  int log_max_level = TETMESH_LOG_INFO;
};

struct tetmesh_options {
  tetmesh::OptimizeOptions options;
};

namespace tetmesh::capi {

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
    if (code >= 0 || code < TETMESH_ERROR_INTERNAL) code = TETMESH_ERROR_INTERNAL;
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
  if (mesh->magic != tetmesh_handle::kLiveMagic)
    invalid(
        "mesh is not a live tetmesh handle (destroyed, or not made by tetmesh_create, tetmesh_read "
        "or "
        "tetmesh_clone)");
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
// [base, base + limit). Names the element in the caller's base: "tet 17 node 3 = 0 out of
// range [1, 500]".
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

// Per-tet values of one measure over the live tets, in compacted order.
std::vector<double> tet_measure(const TetMesh& mesh, tetmesh_measure measure);

}  // namespace tetmesh::capi
