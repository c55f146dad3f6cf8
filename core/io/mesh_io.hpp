// Mesh file I/O: Medit .mesh (ASCII) and .meshb (binary GMF), TetGen .node/.ele/.face,
// VTK .vtu output, and closed surfaces (OFF, STL ascii/binary, OBJ, Medit triangles).
// All arrays 0-based. Errors throw tetmesh::Error(Status::kIoError, msg) where msg names
// the file, the line (ASCII) or record/byte offset (binary) and what was wrong.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tetmesh::io {

struct MeshData {
  std::vector<double> xyz;           // 3 per node
  std::vector<int32_t> tets;         // 4 per tet
  std::vector<int32_t> tet_refs;     // 1 per tet (same size as tets/4, 0 if the file has none)
  std::vector<int32_t> tris;         // 3 per boundary triangle
  std::vector<int32_t> tri_tags;     // 1 per triangle
  std::vector<int32_t> fixed_nodes;  // RequiredVertices (0-based)
};

enum class Format { kMedit, kMeditBinary, kTetgen, kVtu, kOff, kStl, kObj, kUnknown };

// By extension: .mesh, .meshb, .node/.ele/.face (any of the three names, or the base name
// with ".node"), .vtu, .off, .stl, .obj.
Format format_from_path(const std::string& path);

// Reads a volume mesh (.mesh, .meshb, TetGen). Node ids are validated to be in range;
// geometric validity is the mesh core's job.
MeshData read_mesh(const std::string& path);

// Writes .mesh, .meshb, TetGen (writes base.node, base.ele, base.face) or .vtu (no fields).
void write_mesh(const std::string& path, const MeshData& mesh);

// VTK XML unstructured grid of the tets with per-tet cell data arrays (name, values).
void write_vtu(const std::string& path, const MeshData& mesh,
               const std::vector<std::pair<std::string, std::vector<double>>>& cell_fields);

// Closed triangle surface: OFF, STL (ascii or binary; duplicate vertices merged exactly),
// OBJ (v/f, polygons fan-triangulated), or the Triangles of a .mesh.
struct SurfaceData {
  std::vector<double> xyz;
  std::vector<int32_t> tris;
  std::vector<int32_t> tri_tags;  // 0 if the file has none
};
SurfaceData read_surface(const std::string& path);

}  // namespace tetmesh::io
