// What a solver does with a mesh it has just read or built, as one fuzz step: validate it,
// take its quality table, optimize it briefly, validate again, and write and re-read it.
// Only a crash or a sanitizer report is a finding here; every refusal is a correct answer.
#pragma once

#include <cstdint>
#include <string>

#include "fuzz_input_file.hpp"
#include "tetmesh.h"

namespace tetmesh_fuzz {

inline void exercise_mesh(tetmesh_t* mesh) {
  int64_t bad_tet = -1;
  tetmesh_check(mesh, &bad_tet);
  tetmesh_quality_stats stats;
  stats.struct_size = sizeof stats;
  tetmesh_quality(mesh, &stats);

  // One short cycle: enough to reach the flips and the smoother on the fuzzer's geometry.
  tetmesh_options_t* options = nullptr;
  if (tetmesh_options_create(&options) == TETMESH_OK) {
    tetmesh_options_set_int(options, "cycles", 1);
    tetmesh_options_set_int(options, "sweeps", 1);
    tetmesh_report report;
    report.struct_size = sizeof report;
    if (tetmesh_optimize(mesh, options, &report, nullptr, nullptr) >= 0)
      tetmesh_check(mesh, &bad_tet);
    tetmesh_options_destroy(options);
  }

  // What we write we must be able to read (issue 6: hull triangles at a pinched vertex).
  const std::string out = input_folder().scratch("written_back.mesh");
  if (!out.empty() && tetmesh_write(mesh, out.c_str()) == TETMESH_OK) {
    tetmesh_t* again = nullptr;
    if (tetmesh_read(out.c_str(), &again) == TETMESH_OK) tetmesh_check(again, &bad_tet);
    tetmesh_destroy(again);
  }
}

}  // namespace tetmesh_fuzz
