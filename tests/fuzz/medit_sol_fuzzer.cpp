// libFuzzer target for the Medit / MMG .sol reader (nodal fields, not a mesh, so no C API
// reader): the bytes become a file, io::read_sol reads it. A refused file throws
// tetmesh::Error; any other exception escapes and is reported as a finding. A file that reads
// must be self-consistent, and must survive a write and re-read unchanged in shape.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/status.hpp"
#include "fuzz_input_file.hpp"
#include "io/mesh_io.hpp"

namespace {

void check_shape(const tetmesh::io::SolData& sol) {
  if (sol.num_vertices < 0 || sol.fields.empty()) __builtin_trap();
  for (const tetmesh::io::SolField& f : sol.fields) {
    const int c = tetmesh::io::sol_components(f.type);
    if (c == 0 || f.values.size() != static_cast<size_t>(sol.num_vertices) * c) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tetmesh_fuzz::InputFolder& folder = tetmesh_fuzz::input_folder();
  const std::string path = folder.write("input.sol", data, size);
  if (path.empty()) return 0;
  tetmesh::io::SolData sol;
  try {
    sol = tetmesh::io::read_sol(path);
  } catch (const tetmesh::Error&) {
    return 0;
  }
  check_shape(sol);
  // A read file may still hold non-finite values, which the writer refuses: that is fine.
  const std::string copy = folder.scratch("copy.sol");
  try {
    tetmesh::io::write_sol(copy, sol);
  } catch (const tetmesh::Error&) {
    return 0;
  }
  try {
    const tetmesh::io::SolData again = tetmesh::io::read_sol(copy);
    check_shape(again);
    if (again.num_vertices != sol.num_vertices || again.fields.size() != sol.fields.size())
      __builtin_trap();
  } catch (const tetmesh::Error&) {
    __builtin_trap();  // what we write, we must read back
  }
  return 0;
}
