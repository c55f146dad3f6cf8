// libFuzzer target for tetmesh_create from raw arrays, the path a solver takes without files.
// Input layout (missing bytes read as 0):
//   byte 0  flags: 1 index base 1, 2 pass tet refs, 4 pass nnodes = -1, 8 pass NULL arrays,
//           16 raw coordinates (8-byte doubles) instead of small integers
//   byte 1  node count, byte 2 tet count (0-255 each)
//   byte 3  decimal exponent e (signed, times 2): small-integer coordinates are x * 10^e,
//           which reaches 1e-256 to 1e254, the scales issue 6 found broken
//   then    3 coordinates a node (1 signed byte each, or 8 bytes raw), 4 node ids a tet
//           (1 signed byte each, so out-of-range and negative ids occur), 1 ref byte a tet.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "tetmesh.h"
#include "volume_mesh_session.hpp"

namespace {

class ByteSource {
 public:
  ByteSource(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  double raw_double() {
    uint8_t b[8];
    for (uint8_t& x : b) x = byte();
    double d;
    std::memcpy(&d, b, sizeof d);
    return d;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ByteSource in(data, size);
  const uint8_t flags = in.byte();
  const int64_t nnodes = in.byte();
  const int64_t ntets = in.byte();
  const double scale = std::pow(10.0, 2.0 * static_cast<int8_t>(in.byte()));
  std::vector<double> xyz(static_cast<size_t>(3 * nnodes));
  for (double& x : xyz) x = (flags & 16) ? in.raw_double() : static_cast<int8_t>(in.byte()) * scale;
  std::vector<int32_t> tets(static_cast<size_t>(4 * ntets));
  for (int32_t& v : tets) v = static_cast<int8_t>(in.byte());
  std::vector<int32_t> refs(static_cast<size_t>(ntets));
  for (int32_t& r : refs) r = static_cast<int8_t>(in.byte());

  const bool null_arrays = (flags & 8) != 0;
  tetmesh_t* mesh = nullptr;
  const tetmesh_status status = tetmesh_create(
      &mesh, (flags & 1) ? 1 : 0, (flags & 4) ? -1 : nnodes, null_arrays ? nullptr : xyz.data(),
      ntets, null_arrays ? nullptr : tets.data(), (flags & 2) ? refs.data() : nullptr);
  if (status == TETMESH_OK) tetmesh_fuzz::exercise_mesh(mesh);
  tetmesh_destroy(mesh);
  return 0;
}
