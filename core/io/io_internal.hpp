// Internal to core/io: the per-format readers and writers behind mesh_io.hpp's dispatch.
#pragma once

#include <new>
#include <string>
#include <string_view>

#include "common/status.hpp"
#include "io/mesh_io.hpp"

namespace tetmesh::io::detail {

// Medit ASCII. need_tets: a missing Tetrahedra section is an error (volume reading).
MeshData parse_medit_ascii(const std::string& path, std::string_view text, bool need_tets);
void write_medit_ascii(const std::string& path, const MeshData& mesh);

// Medit binary (GMF versions 1-4, either byte order).
MeshData parse_medit_binary(const std::string& path, std::string_view bytes, bool need_tets);
void write_medit_binary(const std::string& path, const MeshData& mesh);

// TetGen: path is base.node, base.ele, base.face or the base name itself.
MeshData read_tetgen(const std::string& path);
void write_tetgen(const std::string& path, const MeshData& mesh);

SurfaceData parse_off(const std::string& path, std::string_view text);
SurfaceData parse_stl(const std::string& path, std::string_view bytes);
SurfaceData parse_obj(const std::string& path, std::string_view text);

// In-memory parsers behind the path-based readers of mesh_io.hpp (fuzz targets call these);
// `path` only names the input in messages. parse_ugrid picks ASCII / big / little endian by
// the name's suffix as read_ugrid does, and reads no .mapbc.
MeshData parse_gmsh(const std::string& path, std::string_view bytes);
MeshData parse_su2(const std::string& path, std::string_view text);
MeshData parse_ugrid(const std::string& path, std::string_view bytes);
MeshData parse_vtu(const std::string& path, std::string_view text);
SolData parse_sol(const std::string& path, std::string_view text);

// Throws kInvalidArgument naming the path if the arrays are inconsistent (sizes, node
// indices out of range, non-finite coordinates), so that no writer emits a broken file.
void check_writable(const std::string& path, const MeshData& mesh);

// Runs f, turning std::bad_alloc into Error(kOutOfMemory) naming the path.
template <typename F>
auto out_of_memory_as_error(const std::string& path, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    throw Error(Status::kOutOfMemory, "out of memory while reading or writing '" + path + "'");
  }
}

// Lower-case extension of the file name, with the dot ("" if none).
std::string extension_of(const std::string& path);

}  // namespace tetmesh::io::detail
