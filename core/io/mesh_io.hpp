// Mesh file I/O: Medit .mesh (ASCII) and .meshb (binary GMF), TetGen .node/.ele/.face,
// Gmsh .msh 2.2/4.1, SU2 .su2, AFLR3 .ugrid (ASCII, .b8 and .lb8), CGNS .cgns (optional),
// VTK .vtu, Medit .sol fields, and closed surfaces (OFF, STL ascii/binary, OBJ, Medit).
// All arrays 0-based. Errors throw tetmesh::Error(Status::kIoError, msg) where msg names
// the file, the line (ASCII) or record/byte offset (binary) and what was wrong.
#pragma once

#include <cstdint>
#include <map>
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
  // Names of boundary tags and regions where the format has them (Gmsh physical names, SU2
  // markers, AFLR3 .mapbc, CGNS BCs and zones); writers invent names for the others.
  std::map<int32_t, std::string> tag_names;
  std::map<int32_t, std::string> region_names;
};

enum class Format {
  kMedit,
  kMeditBinary,
  kTetgen,
  kVtu,
  kOff,
  kStl,
  kObj,
  kGmsh,
  kSu2,
  kUgrid,        // AFLR3 ASCII
  kUgridBig,     // AFLR3 .b8.ugrid: binary, big-endian, 8-byte reals, 4-byte ints
  kUgridLittle,  // AFLR3 .lb8.ugrid: the same, little-endian
  kCgns,
  kMeditSolution,  // .sol: nodal fields, not a mesh (read_sol / write_sol)
  kUnknown
};

// By extension: .mesh, .meshb, .node/.ele/.face (any of the three names, or the base name
// with ".node"), .vtu, .off, .stl, .obj, .msh, .su2, .ugrid / .b8.ugrid / .lb8.ugrid, .cgns,
// .sol.
Format format_from_path(const std::string& path);

// Reads a volume mesh (.mesh, .meshb, TetGen, .msh, .su2, .ugrid, .cgns, .vtu). Node ids are
// validated to be in range; geometric validity is the mesh core's job.
MeshData read_mesh(const std::string& path);

// Writes .mesh, .meshb, TetGen (writes base.node, base.ele, base.face), .vtu (no fields),
// .msh (Gmsh 4.1 ASCII), .su2, .ugrid (+ base.mapbc when tags are named), .cgns.
void write_mesh(const std::string& path, const MeshData& mesh);

// Gmsh .msh: reads 2.2 and 4.1, ASCII and binary (either byte order). Physical groups become
// triangle tags and tet regions (the first physical group of an entity in 4.1), physical
// names become tag_names / region_names. Elements other than triangles and tets are skipped.
MeshData read_gmsh(const std::string& path);
struct GmshWriteOptions {
  int version = 41;  // 22 or 41
  bool binary = false;
};
void write_gmsh(const std::string& path, const MeshData& mesh, const GmshWriteOptions& options);

// SU2 native mesh: NDIME= 3, tets (VTK type 10), markers of triangles (type 5). Marker i
// (1-based, in file order) becomes tag i named after MARKER_TAG; regions are 0. The writer
// writes one marker per distinct tag in increasing order.
MeshData read_su2(const std::string& path);
void write_su2(const std::string& path, const MeshData& mesh);

// AFLR3 .ugrid: ASCII, or binary stream (no Fortran records) with 4-byte ints and 8-byte
// reals, big-endian (.b8.ugrid) or little-endian (.lb8.ugrid). Tets and tagged triangles only.
// Tag names come from base.mapbc beside the file when it exists (base: the name without
// .ugrid / .b8.ugrid / .lb8.ugrid); the writer writes base.mapbc when tag_names is non-empty.
// Regions are not part of the format: they read as 0.
MeshData read_ugrid(const std::string& path);
void write_ugrid(const std::string& path, const MeshData& mesh);

// CGNS (HDF5 or ADF, through libcgns; Status::kUnsupported when built without it): the first
// unstructured zone of the first base. Each TETRA_4 section is a region named by the section;
// TRI_3 sections get the tags of the BCs listing them (PointRange/PointList of element ids at
// FaceCenter/CellCenter, or of nodes at Vertex), named by the BC; without BCs each TRI_3
// section is a tag. Volume elements other than TETRA_4 are refused. The writer writes one
// zone, one TETRA_4 section per region, one TRI_3 section and BCTypeUserDefined BC per tag,
// each with a "tetmesh_tag" Descriptor_t holding the tag value so that a round trip keeps it.
MeshData read_cgns(const std::string& path);
void write_cgns(const std::string& path, const MeshData& mesh);
bool cgns_supported();

// VTK XML UnstructuredGrid: tets (type 10) and triangles (type 5). Data arrays may be
// ascii, inline binary (base64) or appended (raw or base64), with UInt32 or UInt64 headers,
// uncompressed or zlib-compressed (vtkZLibDataCompressor, ParaView's default). Regions and
// tags come from the first integer cell array among "region", "gmsh:physical",
// "CellEntityIds", "MaterialIds", "tag".
MeshData read_vtu(const std::string& path);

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

// Medit / MMG .sol (ASCII, Dimension 3, SolAtVertices): nodal fields, e.g. MMG's size maps.
enum class SolType : int { kScalar = 1, kVector = 2, kSymmetricTensor = 3 };
struct SolField {
  SolType type = SolType::kScalar;
  // Per vertex 1, 3 or 6 values; a symmetric tensor in the file's (GMF) order
  // xx, xy, yy, xz, yz, zz.
  std::vector<double> values;
};
struct SolData {
  int64_t num_vertices = 0;
  std::vector<SolField> fields;
};
int sol_components(SolType type);  // 1, 3 or 6
SolData read_sol(const std::string& path);
void write_sol(const std::string& path, const SolData& sol);

}  // namespace tetmesh::io
