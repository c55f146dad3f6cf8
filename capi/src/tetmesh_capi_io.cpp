// C API: files (through core/io) and mesh generation (through the TetGen adapter).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "capi_internal.hpp"
#include "io/mesh_io.hpp"
#ifdef TETMESH_HAVE_TETGEN
#include "generation/tetgen_adapter.hpp"
#endif

using tetmesh::capi::guarded;
using tetmesh::capi::require;
using tetmesh::capi::require_mesh;

namespace {

// Arrays of a file become a mesh; what is wrong with them is the file's fault, so argument
// errors of the engine are reported as an invalid mesh naming the file.
tetmesh::TetMesh mesh_from_data(tetmesh::io::MeshData data, const std::string& source) {
  try {
    tetmesh::TetMesh mesh = tetmesh::TetMesh::from_arrays(std::move(data.xyz), std::move(data.tets),
                                                          std::move(data.tet_refs));
    if (!data.tris.empty()) mesh.set_boundary_triangles(data.tris, data.tri_tags);
    if (!data.fixed_nodes.empty()) mesh.set_fixed_nodes(data.fixed_nodes);
    return mesh;
  } catch (const tetmesh::Error& e) {
    const tetmesh::Status s = e.status() == tetmesh::Status::kInvalidArgument
                                  ? tetmesh::Status::kInvalidMesh
                                  : e.status();
    throw tetmesh::Error(s, source + ": " + e.what());
  }
}

tetmesh_t* new_handle(tetmesh::TetMesh mesh) {
  auto handle = std::make_unique<tetmesh_handle>();
  mesh.compact();
  tetmesh::capi::set_mesh(*handle, std::move(mesh));
  handle->base = 0;
  return tetmesh::capi::publish(std::move(handle));
}

tetmesh::io::MeshData to_data(const tetmesh::TetMesh& mesh) {
  tetmesh::io::MeshData data;
  data.xyz = mesh.coordinates();
  data.tets = mesh.live_tet_nodes();
  data.tet_refs = mesh.live_tet_regions();
  mesh.boundary_faces(data.tris, data.tri_tags);
  for (int32_t v = 0; v < mesh.node_count(); ++v)
    if (mesh.node_fixed(v)) data.fixed_nodes.push_back(v);
  return data;
}

}  // namespace

extern "C" {

tetmesh_status tetmesh_read(const char* path, tetmesh_t** out) {
  return guarded("tetmesh_read", [&] {
    require(out, "out");
    *out = nullptr;
    require(path, "path");
    const std::string p(path);
    *out = new_handle(mesh_from_data(tetmesh::io::read_mesh(p), p));
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_write(const tetmesh_t* mesh, const char* path) {
  return guarded("tetmesh_write", [&] {
    const tetmesh_handle& h = require_mesh(mesh);
    require(path, "path");
    const std::string p(path);
    const tetmesh::io::MeshData data = to_data(h.mesh);
    // Unknown extensions are the io layer's to report.
    if (tetmesh::io::format_from_path(p) != tetmesh::io::Format::kVtu) {
      tetmesh::io::write_mesh(p, data);
      return TETMESH_OK;
    }
    // Per-tet fields for finding the worst elements in ParaView (the writer adds "region").
    std::vector<std::pair<std::string, std::vector<double>>> fields;
    const std::pair<const char*, int> measures[] = {{"wcn", TETMESH_MEASURE_WCN},
                                                    {"cost", TETMESH_MEASURE_COST},
                                                    {"aspect_ratio", TETMESH_MEASURE_ASPECT_RATIO},
                                                    {"min_dihedral", TETMESH_MEASURE_MIN_DIHEDRAL}};
    for (const auto& m : measures)
      fields.emplace_back(m.first, tetmesh::capi::tet_measure(h.mesh, m.second));
    tetmesh::io::write_vtu(p, data, fields);
    return TETMESH_OK;
  });
}

tetmesh_status tetmesh_generate_tetgen(const char* surface_path, const char* switches,
                                       tetmesh_t** out) {
  return guarded("tetmesh_generate_tetgen", [&]() -> tetmesh_status {
    require(out, "out");
    *out = nullptr;
    require(surface_path, "surface_path");
    require(switches, "switches");
#ifdef TETMESH_HAVE_TETGEN
    const std::string p(surface_path);
    const tetmesh::io::SurfaceData surface = tetmesh::io::read_surface(p);
    *out = new_handle(mesh_from_data(tetmesh::generation::tetgen_tetrahedralize(surface, switches),
                                     p + " (TetGen)"));
    return TETMESH_OK;
#else
    tetmesh::fail(tetmesh::Status::kUnsupported, "this library was built without TetGen");
#endif
  });
}

}  // extern "C"
