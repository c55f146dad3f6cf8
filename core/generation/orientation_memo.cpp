// A direct-mapped memo of exact orientation signs (orientation_memo.hpp).
#include "generation/orientation_memo.hpp"

#include <cstddef>
#include <utility>

#include "geometry/predicates.hpp"

namespace tetmesh::generation {

OrientationMemo::OrientationMemo(int log2_slots)
    : slots_(size_t{1} << log2_slots, Slot{{0, 0, 0, 0}, 0, 0}), shift_(64 - log2_slots) {}

void OrientationMemo::forget_all() {
  if (++epoch_ != 0) return;
  // After 2^32 epochs an old slot could look current again: clear them all once.
  for (Slot& s : slots_) s.epoch = 0;
  epoch_ = 1;
}

int OrientationMemo::exact_orient3d(int32_t a, int32_t b, int32_t c, int32_t d, const double* pa,
                                    const double* pb, const double* pc, const double* pd) {
  // Sorting network on the ids; each swap is a transposition, which flips the sign.
  int32_t k[4] = {a, b, c, d};
  bool odd = false;
  const auto order = [&](int i, int j) {
    if (k[i] > k[j]) {
      std::swap(k[i], k[j]);
      odd = !odd;
    }
  };
  order(0, 1);
  order(2, 3);
  order(0, 2);
  order(1, 3);
  order(1, 2);
  const uint64_t lo =
      static_cast<uint64_t>(static_cast<uint32_t>(k[0])) << 32 | static_cast<uint32_t>(k[1]);
  const uint64_t hi =
      static_cast<uint64_t>(static_cast<uint32_t>(k[2])) << 32 | static_cast<uint32_t>(k[3]);
  uint64_t h = lo * 0x9E3779B97F4A7C15ull ^ hi * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  Slot& slot = slots_[h >> shift_];
  if (slot.epoch == epoch_ && slot.ids[0] == k[0] && slot.ids[1] == k[1] && slot.ids[2] == k[2] &&
      slot.ids[3] == k[3]) {
    ++hits;
    return odd ? -slot.sign : slot.sign;
  }
  ++misses;
  // Repeated ids give 0 in any order, so the parity of the sort does not matter for them.
  const int sign = geometry::orient3d(pa, pb, pc, pd);
  slot = Slot{{k[0], k[1], k[2], k[3]}, epoch_, static_cast<int8_t>(odd ? -sign : sign)};
  return sign;
}

}  // namespace tetmesh::generation
