// 3D Morton (Z-order) codes, shared by the mesh reordering and the insertion order.
#pragma once

#include <cstdint>

namespace tetmesh {

// Spreads the low 21 bits of x so that two zero bits follow each: interleaving three of
// these (shifted by 0, 1, 2) gives a 63-bit Morton code.
inline uint64_t morton_spread_bits(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

// A position t in [0, 1] along one axis as 21 bits; values below 0, NaN included, give 0 and
// values above 1 give the last cell, so no out-of-range double reaches the integer cast.
inline uint64_t morton_quantize(double t) {
  if (!(t > 0)) return 0;
  if (t > 1) t = 1;
  return static_cast<uint64_t>(t * 2097151.0);
}

}  // namespace tetmesh
