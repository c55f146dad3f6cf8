// libFuzzer target for one closed-surface reader of the engine (OFF, STL or OBJ, chosen by the
// build's TETMESH_FUZZ_EXTENSION). Surfaces have no C API reader of their own apart from
// TetGen generation, so this calls core/io directly; a refused file throws tetmesh::Error,
// and any other exception escapes and is reported as a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/status.hpp"
#include "fuzz_input_file.hpp"
#include "io/mesh_io.hpp"

#ifndef TETMESH_FUZZ_EXTENSION
#error "TETMESH_FUZZ_EXTENSION must name the reader's file extension, e.g. \".off\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      tetmesh_fuzz::input_folder().write(std::string("input") + TETMESH_FUZZ_EXTENSION, data, size);
  if (path.empty()) return 0;
  try {
    const tetmesh::io::SurfaceData s = tetmesh::io::read_surface(path);
    // Every triangle must name a vertex that exists: the reader promises validated ids.
    const size_t nv = s.xyz.size() / 3;
    for (int32_t v : s.tris)
      if (v < 0 || static_cast<size_t>(v) >= nv) __builtin_trap();
    if (s.tri_tags.size() * 3 != s.tris.size()) __builtin_trap();
  } catch (const tetmesh::Error&) {
  }
  return 0;
}
