// Per-triangle tag files (.tags of the shared data): one integer per line, in the
// triangle order of the surface file they accompany.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tetmesh::surface {

// Reads exactly `triangles` tags. Throws Error(kIoError) when the file cannot be read or is
// not a regular file, Error(kInvalidMesh) for a bad token or a count that does not match,
// naming the file and line.
std::vector<int32_t> read_tags(const std::string& path, size_t triangles);

}  // namespace tetmesh::surface
