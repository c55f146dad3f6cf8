// The .tags reader. See surface_tags.hpp.
#include "surface/surface_tags.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/status.hpp"

namespace tetmesh::surface {

std::vector<int32_t> read_tags(const std::string& path, size_t triangles) {
  std::error_code ec;
  // Not a regular file (a FIFO, /dev/zero): refused, so that reading is bounded by the size.
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail(Status::kIoError, path + ": not a regular file");
  }
  std::ifstream in(path);
  if (!in) fail(Status::kIoError, path + ": cannot open");
  std::vector<int32_t> tags;
  tags.reserve(triangles);
  std::string line;
  size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const char* p = line.c_str();
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
      if (*p == '\0' || *p == '#') break;
      char* end = nullptr;
      errno = 0;
      const long v = std::strtol(p, &end, 10);
      const bool separated = *end == '\0' || *end == ' ' || *end == '\t' || *end == '\r';
      if (end == p || !separated || errno == ERANGE || v < INT32_MIN || v > INT32_MAX) {
        fail(Status::kInvalidMesh,
             path + ":" + std::to_string(lineno) + ": expected an integer tag, got \"" +
                 std::string(p, p + std::min<size_t>(std::strlen(p), 20)) + "\"");
      }
      if (tags.size() == triangles) {
        fail(Status::kInvalidMesh, path + ":" + std::to_string(lineno) + ": more tags than the " +
                                       std::to_string(triangles) + " triangles");
      }
      tags.push_back(static_cast<int32_t>(v));
      p = end;
    }
  }
  if (in.bad()) fail(Status::kIoError, path + ": read error");
  if (tags.size() != triangles) {
    fail(Status::kInvalidMesh, path + ": " + std::to_string(tags.size()) + " tags for " +
                                   std::to_string(triangles) + " triangles");
  }
  return tags;
}

}  // namespace tetmesh::surface
