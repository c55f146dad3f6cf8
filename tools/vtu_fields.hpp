// A VTK XML unstructured grid (ASCII) of a tet mesh with per-tet cell data and per-node
// point data, for `tetmesh generate --vtu`: the library's own .vtu writer has cell data only,
// and the sizing field sampled at the nodes is point data.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace tetmesh_cli {

using NamedValues = std::vector<std::pair<std::string, std::vector<double>>>;

// xyz: 3 per node, tets: 4 0-based ids per tet; every cell field has one value a tet, every
// point field one a node. False (errno set) when the file cannot be written.
bool write_vtu_with_fields(const std::string& path, const std::vector<double>& xyz,
                           const std::vector<int32_t>& tets, const NamedValues& cell_fields,
                           const NamedValues& point_fields);

}  // namespace tetmesh_cli
