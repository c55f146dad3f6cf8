// C API: tangled meshes and moving boundaries. Creating or reading a tangled mesh
// (TETMESH_ALLOW_INVERTED), moving the nodes of a live handle (which may invert tets), and
// displacing the boundary as far as the mesh can follow (tetmesh_displace).
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "capi_internal.hpp"
#include "common/format.hpp"
#include "io/mesh_io.hpp"
#include "smoothing/displace.hpp"

using tetmesh::capi::guarded;
using tetmesh::capi::invalid;
using tetmesh::capi::require;

namespace {

bool allow_inverted(int flags) {
  if ((flags & ~TETMESH_ALLOW_INVERTED) != 0)
    invalid("flags = " + std::to_string(flags) +
            " has unknown bits (known: TETMESH_ALLOW_INVERTED = " +
            std::to_string(TETMESH_ALLOW_INVERTED) + ")");
  return (flags & TETMESH_ALLOW_INVERTED) != 0;
}

}  // namespace

extern "C" {

tetmesh_status tetmesh_create_flags(tetmesh_t** out, int index_base, int64_t nnodes,
                                    const double* xyz, int64_t ntets, const int32_t* tets,
                                    const int32_t* tet_refs, int flags) {
  return guarded("tetmesh_create_flags", [&] {
    using namespace tetmesh::capi;
    require(out, "out");
    *out = nullptr;
    const bool tangled = allow_inverted(flags);
    create_mesh(out, index_base, nnodes, xyz, ntets, tets, tet_refs, tangled);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_read_flags(const char* path, int flags, tetmesh_t** out) {
  return guarded("tetmesh_read_flags", [&] {
    require(out, "out");
    *out = nullptr;
    const bool tangled = allow_inverted(flags);
    require(path, "path");
    const std::string p(path);
    tetmesh::io::MeshData data = tetmesh::io::read_mesh(p);
    tetmesh::TetMesh mesh;
    try {  // what is wrong with the arrays of a file is the file's fault
      mesh = tetmesh::TetMesh::from_arrays(std::move(data.xyz), std::move(data.tets),
                                           std::move(data.tet_refs), 0, tangled);
      if (!data.tris.empty()) mesh.set_boundary_triangles(data.tris, data.tri_tags);
      if (!data.fixed_nodes.empty()) mesh.set_fixed_nodes(data.fixed_nodes);
    } catch (const tetmesh::Error& e) {
      const tetmesh::Status s = e.status() == tetmesh::Status::kInvalidArgument
                                    ? tetmesh::Status::kInvalidMesh
                                    : e.status();
      throw tetmesh::Error(s, p + ": " + e.what());
    }
    mesh.compact();
    auto handle = std::make_unique<tetmesh_handle>();
    tetmesh::capi::set_mesh(*handle, std::move(mesh));
    *out = tetmesh::capi::publish(std::move(handle));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_set_nodes(tetmesh_t* mesh, int64_t nnodes, const double* xyz) {
  return guarded("tetmesh_set_nodes", [&] {
    tetmesh_handle& h = tetmesh::capi::require_mesh(mesh);
    const int64_t have = h.mesh.node_count();
    if (nnodes != have)
      invalid("nnodes = " + std::to_string(nnodes) + " does not match the mesh's " +
              std::to_string(have) + " nodes");
    require(xyz, "xyz");
    for (int64_t i = 0; i < 3 * nnodes; ++i)
      if (!std::isfinite(xyz[i]))
        invalid("xyz: node " + std::to_string(i / 3 + h.base) + " coordinate " +
                std::to_string(i % 3) + " = " + tetmesh::format_g(xyz[i]) + " is not finite");
    h.mesh.set_coordinates(xyz);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_displace(tetmesh_t* mesh, int64_t nnodes, const double* disp,
                                const tetmesh_options_t* options, double* achieved) {
  return guarded("tetmesh_displace", [&] {
    tetmesh_handle& h = tetmesh::capi::require_mesh(mesh);
    if (achieved) *achieved = 0;
    const int64_t have = h.mesh.node_count();
    if (nnodes != have)
      invalid("nnodes = " + std::to_string(nnodes) + " does not match the mesh's " +
              std::to_string(have) + " nodes");
    require(disp, "disp");
    tetmesh::DisplaceOptions o;
    if (options) {
      tetmesh::capi::require_live(options);
      o.smoothing.sweeps = options->options.sweeps;
      o.smoothing.beta = options->options.beta;
    }
    for (int64_t i = 0; i < 3 * nnodes; ++i)
      if (!std::isfinite(disp[i]))
        invalid("disp: node " + std::to_string(i / 3 + h.base) + " component " +
                std::to_string(i % 3) + " = " + tetmesh::format_g(disp[i]) + " is not finite");
    const int64_t inverted = h.mesh.inverted_count();
    if (inverted > 0)
      tetmesh::fail(tetmesh::Status::kInvalidMesh,
                    "mesh has " + std::to_string(inverted) +
                        " inverted tets; untangle it first (tetmesh_optimize)");
    tetmesh::TetMesh backup = h.mesh;  // strong guarantee if the engine throws midway
    tetmesh::DisplaceResult r;
    try {
      r = tetmesh::displace(h.mesh, disp, o, h.base);
    } catch (...) {
      h.mesh = std::move(backup);
      throw;
    }
    if (achieved) *achieved = r.achieved;
    return r.achieved == 1.0 ? TETMESH_OK : TETMESH_STOPPED_EARLY;
  });
}

}  // extern "C"
