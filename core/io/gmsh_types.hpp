// Internal to core/io: Gmsh element types (node count and dimension), which the binary
// reader needs to step over elements it does not keep.
#pragma once

#include <cstdint>

namespace tetmesh::io {

constexpr int kGmshTriangle = 2;
constexpr int kGmshTetrahedron = 4;

struct GmshType {
  int nodes;  // 0: unknown type
  int dim;
  const char* name;
};

inline GmshType gmsh_type(int64_t type) {
  switch (type) {
    case 1:
      return {2, 1, "line"};
    case 2:
      return {3, 2, "triangle"};
    case 3:
      return {4, 2, "quadrangle"};
    case 4:
      return {4, 3, "tetrahedron"};
    case 5:
      return {8, 3, "hexahedron"};
    case 6:
      return {6, 3, "prism"};
    case 7:
      return {5, 3, "pyramid"};
    case 8:
      return {3, 1, "second-order line"};
    case 9:
      return {6, 2, "second-order triangle"};
    case 10:
      return {9, 2, "second-order quadrangle"};
    case 11:
      return {10, 3, "second-order tetrahedron"};
    case 12:
      return {27, 3, "second-order hexahedron"};
    case 13:
      return {18, 3, "second-order prism"};
    case 14:
      return {14, 3, "second-order pyramid"};
    case 15:
      return {1, 0, "point"};
    case 16:
      return {8, 2, "serendipity quadrangle"};
    case 17:
      return {20, 3, "serendipity hexahedron"};
    case 18:
      return {15, 3, "serendipity prism"};
    case 19:
      return {13, 3, "serendipity pyramid"};
    case 20:
      return {9, 2, "incomplete third-order triangle"};
    case 21:
      return {10, 2, "third-order triangle"};
    case 22:
      return {12, 2, "incomplete fourth-order triangle"};
    case 23:
      return {15, 2, "fourth-order triangle"};
    case 24:
      return {15, 2, "incomplete fifth-order triangle"};
    case 25:
      return {21, 2, "fifth-order triangle"};
    case 26:
      return {4, 1, "third-order line"};
    case 27:
      return {5, 1, "fourth-order line"};
    case 28:
      return {6, 1, "fifth-order line"};
    case 29:
      return {20, 3, "third-order tetrahedron"};
    case 30:
      return {35, 3, "fourth-order tetrahedron"};
    case 31:
      return {56, 3, "fifth-order tetrahedron"};
    case 92:
      return {64, 3, "third-order hexahedron"};
    case 93:
      return {125, 3, "fourth-order hexahedron"};
    default:
      return {0, 0, "unknown"};
  }
}

}  // namespace tetmesh::io
