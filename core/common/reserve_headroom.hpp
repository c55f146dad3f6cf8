// Capacity for arrays that live from one call to the next and grow with the mesh (a workspace's
// per-slot and per-node arrays): resize() past the capacity doubles it, so such an array could
// hold up to twice the mesh's size for the rest of the run. Reserving an eighth more than needed
// once the capacity is short keeps the growth geometric (copies amortized) with less slack.
#pragma once

#include <cstddef>
#include <vector>

namespace tetmesh {

template <class T>
void reserve_with_headroom(std::vector<T>& v, size_t size) {
  if (v.capacity() < size) v.reserve(size + size / 8);
}

}  // namespace tetmesh
