// libFuzzer target for the TetGen reader, which reads up to three files of one base name. The
// input holds them in order, .node, .ele and optionally .face, separated by a form feed
// (byte 0x0c) at the start of a line; a form feed elsewhere belongs to the text.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input_file.hpp"
#include "tetmesh.h"
#include "volume_mesh_session.hpp"

namespace {

// The parts between "\n\f" separators (or a leading "\f"), at most three.
std::vector<std::string> split_parts(const uint8_t* data, size_t size) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < size; ++i) {
    const bool line_start = i == 0 || data[i - 1] == '\n';
    if (data[i] == '\f' && line_start && parts.size() < 3) {
      parts.emplace_back();
      if (i + 1 < size && data[i + 1] == '\n') ++i;  // the separator's own line end
      continue;
    }
    parts.back().push_back(static_cast<char>(data[i]));
  }
  return parts;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kNames[] = {"input.node", "input.ele", "input.face"};
  const std::vector<std::string> parts = split_parts(data, size);
  tetmesh_fuzz::InputFolder& folder = tetmesh_fuzz::input_folder();
  std::string node_path;
  for (size_t k = 0; k < 3; ++k) {
    if (k >= parts.size()) {  // no such part: a file left by the previous input must go
      folder.remove(kNames[k]);
      continue;
    }
    const std::string p =
        folder.write(kNames[k], reinterpret_cast<const uint8_t*>(parts[k].data()), parts[k].size());
    if (p.empty()) return 0;
    if (k == 0) node_path = p;
  }
  tetmesh_t* mesh = nullptr;
  if (tetmesh_read(node_path.c_str(), &mesh) == TETMESH_OK) tetmesh_fuzz::exercise_mesh(mesh);
  tetmesh_destroy(mesh);
  return 0;
}
