// A memo of exact orientation signs by node ids, for a search that tests the same node
// quadruples many times while no node moves (boundary recovery's flip search: apply,
// collect, undo, collect again). Only the quadruples the floating-point filter cannot decide
// are stored: for them geometry::orient3d falls through to exact arithmetic (the exactly
// coplanar points of CAD surfaces), and a table probe is far cheaper; the filter's own fast
// path is kept as it is, since a probe costs about as much as the filter.
#pragma once

#include <cstdint>
#include <vector>

#include "geometry/predicates.hpp"

namespace tetmesh::generation {

class OrientationMemo {
 public:
  // 2^log2_slots direct-mapped slots (24 bytes each): a colliding quadruple replaces the
  // older one, so the memo never grows and a lost entry only costs its exact recomputation.
  explicit OrientationMemo(int log2_slots = 16);

  // geometry::orient3d(pa, pb, pc, pd) for the nodes a, b, c, d at those coordinates. The
  // caller must call forget_all() whenever a node's coordinates change.
  int orient3d(int32_t a, int32_t b, int32_t c, int32_t d, const double* pa, const double* pb,
               const double* pc, const double* pd) {
    const int fast = geometry::orient3d_filtered(pa, pb, pc, pd);
    return fast != 2 ? fast : exact_orient3d(a, b, c, d, pa, pb, pc, pd);
  }

  // Drops every entry in O(1) (a new epoch).
  void forget_all();

  // Exact evaluations saved (hits) and made (misses), for tests and profiling.
  int64_t hits = 0, misses = 0;

 private:
  // The memo proper, for a quadruple the filter could not decide (inline above: the
  // filtered calls, nearly all of them, pay no extra call).
  int exact_orient3d(int32_t a, int32_t b, int32_t c, int32_t d, const double* pa, const double* pb,
                     const double* pc, const double* pd);

  struct Slot {
    int32_t ids[4];  // sorted ascending
    uint32_t epoch;  // the slot is valid only in the current epoch
    int8_t sign;     // orientation of the sorted order
  };
  std::vector<Slot> slots_;
  int shift_;
  uint32_t epoch_ = 1;
};

}  // namespace tetmesh::generation
