// Numbers in error messages.
#pragma once

#include <cstdio>
#include <string>

namespace tetmesh {

// A double as %g: "-1.5e-07", not the fixed "-0.000000" of std::to_string.
inline std::string format_g(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

}  // namespace tetmesh
