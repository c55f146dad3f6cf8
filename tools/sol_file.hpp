// Medit / MMG .sol files (ASCII, Dimension 3, SolAtVertices) for `tetmesh adapt --fields`:
// the CLI sees only the C API, which reads a .sol as a size map but has no field reader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tetmesh_cli {

struct SolFile {
  int64_t vertices = 0;
  std::vector<int> types;      // per field: 1 scalar, 2 vector (3 values), 3 sym. tensor (6)
  std::vector<double> values;  // vertex-major: every field's values of vertex 0, then vertex 1...
  int components() const;      // values per vertex
};

// Throws CliError naming the file and line on a malformed file.
SolFile read_sol_file(const std::string& path);
// Throws CliError when the file cannot be written.
void write_sol_file(const std::string& path, const SolFile& sol);

}  // namespace tetmesh_cli
