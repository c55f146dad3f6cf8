// C API: point location (an immutable, registered locator) and field transfer between two
// meshes (core/locate, core/transfer).
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "capi_internal.hpp"
#include "common/format.hpp"
#include "locate/mesh_locator.hpp"
#include "transfer/field_transfer.hpp"

// A snapshot of a mesh, immutable after construction: locate() only reads, so one locator
// may serve several threads at once, and it outlives changes to (or the end of) its mesh.
struct tetmesh_locator {
  std::unique_ptr<const tetmesh::locate::MeshLocator> locator;
  int base = 0;  // the mesh's index base when the locator was made
};

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::require;

namespace {

const tetmesh_locator& require_locator(const tetmesh_locator_t* locator) {
  require(locator, "locator");
  if (!tetmesh::capi::is_live(tetmesh::capi::Kind::kLocator, locator))
    invalid(
        "locator is not a live locator handle (destroyed, or not made by "
        "tetmesh_locator_create)");
  return *locator;
}

// Every value finite, else an error naming the array, the item and the component.
void check_finite(const double* values, int64_t count, int width, const char* array,
                  const char* item, int base) {
  for (int64_t i = 0; i < count * width; ++i)
    if (!std::isfinite(values[i]))
      invalid(std::string(array) + ": " + item + " " + std::to_string(i / width + base) +
              " component " + std::to_string(i % width) + " = " + tetmesh::format_g(values[i]) +
              " is not finite");
}

void check_ncomp(int ncomp) {
  if (ncomp < 1 || ncomp > 1 << 20)
    invalid("ncomp = " + std::to_string(ncomp) + " is out of range [1, 1048576]");
}

// The number of values a field array must hold, checked against the caller's count.
void check_field_count(int64_t count, int ncomp, int64_t items, const char* name,
                       const char* what) {
  const int64_t needed = ncomp * items;
  if (count != needed)
    invalid(std::string(name) + " = " + std::to_string(count) +
            " values, but ncomp = " + std::to_string(ncomp) + " times " + std::to_string(items) +
            " " + what + " is " + std::to_string(needed));
}

void check_dst_capacity(int64_t capacity, int ncomp, int64_t items, const char* what) {
  if (capacity < 0) invalid("dst_capacity = " + std::to_string(capacity) + " must not be negative");
  const int64_t needed = ncomp * items;
  if (capacity < needed)
    tetmesh::fail(tetmesh::Status::kBufferTooSmall,
                  "dst_capacity = " + std::to_string(capacity) +
                      " values is too small, ncomp = " + std::to_string(ncomp) + " times " +
                      std::to_string(items) + " " + what + " needs " + std::to_string(needed));
}

}  // namespace

extern "C" {

tetmesh_status tetmesh_locator_create(const tetmesh_t* mesh, tetmesh_locator_t** out) {
  return guarded("tetmesh_locator_create", [&] {
    require(out, "out");
    *out = nullptr;
    const tetmesh_handle& h = tetmesh::capi::require_mesh(mesh);
    auto loc = std::make_unique<tetmesh_locator>();
    loc->locator = std::make_unique<const tetmesh::locate::MeshLocator>(h.mesh);
    loc->base = h.base;
    tetmesh::capi::register_live(tetmesh::capi::Kind::kLocator, loc.get());
    *out = loc.release();
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_locate(const tetmesh_locator_t* locator, int64_t n, const double* xyz,
                              int32_t* tet, double* bary, double* distance) {
  return guarded("tetmesh_locate", [&] {
    const tetmesh_locator& l = require_locator(locator);
    if (n < 0) invalid("n = " + std::to_string(n) + " must not be negative");
    if (n == 0) return TETMESH_OK;
    if (n > std::numeric_limits<int64_t>::max() / 4)
      invalid("n = " + std::to_string(n) + " is too large");
    require(xyz, "xyz");
    require(tet, "tet");
    check_finite(xyz, n, 3, "xyz", "point", l.base);
    std::vector<tetmesh::locate::Location> found(static_cast<size_t>(n));
    l.locator->locate_many(found.size(), xyz, found.data());
    for (size_t i = 0; i < found.size(); ++i) {
      tet[i] = found[i].tet + l.base;
      if (bary)
        for (int j = 0; j < 4; ++j) bary[4 * i + j] = found[i].bary[j];
      if (distance) distance[i] = found[i].distance;
    }
    return TETMESH_OK;
  });
}

void tetmesh_locator_destroy(tetmesh_locator_t* locator) {
  if (!locator) return;
  if (!tetmesh::capi::unregister_live(tetmesh::capi::Kind::kLocator, locator)) {
    tetmesh::capi::set_error(TETMESH_ERROR_INVALID_ARGUMENT, "tetmesh_locator_destroy",
                             "locator is not a live locator handle (destroyed already?); ignored");
    return;
  }
  delete locator;
}

tetmesh_status tetmesh_transfer_nodal(const tetmesh_t* from, const tetmesh_t* to, int ncomp,
                                      int64_t src_count, const double* src, int64_t dst_capacity,
                                      double* dst, int64_t* n_outside) {
  return guarded("tetmesh_transfer_nodal", [&] {
    require(from, "from");
    require(to, "to");
    const tetmesh_handle& a = tetmesh::capi::require_mesh(from);
    const tetmesh_handle& b = tetmesh::capi::require_mesh(to);
    check_ncomp(ncomp);
    check_field_count(src_count, ncomp, a.mesh.node_count(), "src_count", "nodes of from");
    check_dst_capacity(dst_capacity, ncomp, b.mesh.node_count(), "nodes of to");
    require(src, "src");
    require(dst, "dst");
    check_finite(src, a.mesh.node_count(), ncomp, "src", "node", a.base);
    const tetmesh::locate::MeshLocator old(a.mesh, true);
    const int64_t outside = tetmesh::transfer::transfer_nodal(old, b.mesh, ncomp, src, dst);
    if (n_outside) *n_outside = outside;
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_transfer_cell(const tetmesh_t* from, const tetmesh_t* to, int ncomp,
                                     int64_t src_count, const double* src, int64_t dst_capacity,
                                     double* dst) {
  return guarded("tetmesh_transfer_cell", [&] {
    require(from, "from");
    require(to, "to");
    const tetmesh_handle& a = tetmesh::capi::require_mesh(from);
    const tetmesh_handle& b = tetmesh::capi::require_mesh(to);
    check_ncomp(ncomp);
    check_field_count(src_count, ncomp, a.mesh.live_tet_count(), "src_count", "tets of from");
    check_dst_capacity(dst_capacity, ncomp, b.mesh.live_tet_count(), "tets of to");
    require(src, "src");
    require(dst, "dst");
    check_finite(src, a.mesh.live_tet_count(), ncomp, "src", "tet", a.base);
    const tetmesh::locate::MeshLocator old(a.mesh);
    tetmesh::transfer::transfer_cell(old, b.mesh, ncomp, src, dst);
    return TETMESH_OK;
  });
}

}  // extern "C"
