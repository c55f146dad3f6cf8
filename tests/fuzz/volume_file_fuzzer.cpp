// libFuzzer target for one volume-mesh reader of the C API, chosen by the file extension the
// build gives (TETMESH_FUZZ_EXTENSION, e.g. ".mesh" or ".meshb"): the bytes become a file,
// tetmesh_read reads it, and a readable mesh goes through exercise_mesh.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input_file.hpp"
#include "tetmesh.h"
#include "volume_mesh_session.hpp"

#ifndef TETMESH_FUZZ_EXTENSION
#error "TETMESH_FUZZ_EXTENSION must name the reader's file extension, e.g. \".mesh\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      tetmesh_fuzz::input_folder().write(std::string("input") + TETMESH_FUZZ_EXTENSION, data, size);
  if (path.empty()) return 0;
  tetmesh_t* mesh = nullptr;
  if (tetmesh_read(path.c_str(), &mesh) == TETMESH_OK) tetmesh_fuzz::exercise_mesh(mesh);
  tetmesh_destroy(mesh);
  return 0;
}
