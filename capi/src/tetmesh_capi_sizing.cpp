// C API: sizing fields (core/sizing) behind an immutable, registered handle.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "capi_internal.hpp"
#include "capi_sizing.hpp"
#include "common/format.hpp"
#include "sizing/sizing_field.hpp"
#include "sizing/vdb_sizing.hpp"

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::params_from;
using tetmesh::capi::publish_sizing;
using tetmesh::capi::require;
using tetmesh::capi::require_sizing;

namespace tetmesh::capi {

std::shared_ptr<const sizing::SizingField> sizing_field(const tetmesh_sizing_t* sizing) {
  return require_sizing(sizing).field;
}

sizing::SizingParams sizing_params(const tetmesh_options_t* options) {
  return params_from(options);
}

}  // namespace tetmesh::capi

extern "C" {

tetmesh_status tetmesh_sizing_create_uniform(double h, const tetmesh_options_t* params,
                                             tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_uniform", [&] {
    require(out, "out");
    *out = nullptr;
    params_from(params);
    if (!std::isfinite(h) || h <= 0)
      invalid("h = " + tetmesh::format_g(h) + " must be finite and > 0");
    auto s = std::make_unique<tetmesh_sizing>();
    s->field = std::make_shared<const tetmesh::sizing::UniformSizing>(h);
    *out = publish_sizing(std::move(s));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_create_surface(int index_base, int64_t nnodes, const double* xyz,
                                             int64_t ntri, const int32_t* tri,
                                             const tetmesh_options_t* params,
                                             tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_surface", [&] {
    require(out, "out");
    *out = nullptr;
    tetmesh::capi::check_base(index_base);
    tetmesh::capi::check_count(nnodes, "nnodes", 3, std::numeric_limits<int32_t>::max());
    tetmesh::capi::check_count(ntri, "ntri", 1, std::numeric_limits<int32_t>::max() / 3);
    require(xyz, "xyz");
    require(tri, "tri");
    for (int64_t i = 0; i < 3 * nnodes; ++i)
      if (!std::isfinite(xyz[i]))
        invalid("xyz: node " + std::to_string(i / 3 + index_base) + " coordinate " +
                std::to_string(i % 3) + " is not finite");
    const std::vector<int32_t> tris = tetmesh::capi::indices_from_base(
        tri, ntri, 3, index_base, static_cast<int32_t>(nnodes), "triangle", "node");
    for (int64_t t = 0; t < ntri; ++t) {
      const int32_t* v = &tris[static_cast<size_t>(3 * t)];
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
        invalid("tri: triangle " + std::to_string(t + index_base) + " repeats a node");
    }
    const tetmesh::sizing::SizingParams p = params_from(params);
    auto s = std::make_unique<tetmesh_sizing>();
    s->grid = tetmesh::sizing::VdbSizing::from_surface(xyz, static_cast<size_t>(nnodes),
                                                       tris.data(), static_cast<size_t>(ntri), p);
    s->field = s->grid;
    *out = publish_sizing(std::move(s));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_create_vdb(const char* path, const tetmesh_options_t* params,
                                         tetmesh_sizing_t** out) {
  return guarded("tetmesh_sizing_create_vdb", [&] {
    require(out, "out");
    *out = nullptr;
    require(path, "path");
    const tetmesh::sizing::SizingParams p = params_from(params);
    auto s = std::make_unique<tetmesh_sizing>();
    s->grid = tetmesh::sizing::VdbSizing::read(path, p);
    s->field = s->grid;
    *out = publish_sizing(std::move(s));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_write_vdb(const tetmesh_sizing_t* sizing, const char* path) {
  return guarded("tetmesh_sizing_write_vdb", [&] {
    const tetmesh_sizing& s = require_sizing(sizing);
    require(path, "path");
    if (!s.grid)
      tetmesh::fail(tetmesh::Status::kUnsupported,
                    "sizing is uniform and has no grid to write to " + std::string(path));
    s.grid->write(path);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_sizing_evaluate(const tetmesh_sizing_t* sizing, int64_t n, const double* xyz,
                                       double* h) {
  return guarded("tetmesh_sizing_evaluate", [&] {
    const tetmesh_sizing& s = require_sizing(sizing);
    if (n < 0) invalid("n = " + std::to_string(n) + " must not be negative");
    if (n == 0) return TETMESH_OK;
    require(xyz, "xyz");
    require(h, "h");
    s.field->evaluate(static_cast<size_t>(n), xyz, h);
    return TETMESH_OK;
  });
}

void tetmesh_sizing_destroy(tetmesh_sizing_t* sizing) {
  if (!sizing) return;
  if (!tetmesh::capi::unregister_live(tetmesh::capi::Kind::kSizing, sizing)) {
    tetmesh::capi::set_error(TETMESH_ERROR_INVALID_ARGUMENT, "tetmesh_sizing_destroy",
                             "sizing is not a live sizing handle (destroyed already?); ignored");
    return;
  }
  delete sizing;
}

}  // extern "C"
