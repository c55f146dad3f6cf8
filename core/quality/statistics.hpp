// The seed's quality table over a whole mesh (WCN and aspect-ratio percentiles, dihedral
// extremes, counts of poor and inverted tets) and per-tet values for output.
#pragma once

#include <cstdint>
#include <vector>

namespace tetmesh::quality {

// The seed's statistics table. Percentiles use the nearest-rank method on the sorted values.
struct Distribution {
  double min = 0, p20 = 0, p40 = 0, median = 0, p60 = 0, p80 = 0, max = 0;
};

struct MeshQuality {
  int64_t node_count = 0;
  int64_t tet_count = 0;
  Distribution wcn;           // over tets with J > 0
  Distribution aspect_ratio;  // over tets with J > 0
  double min_dihedral_deg = 0;
  double max_dihedral_deg = 0;
  double max_cost = 0;
  int64_t wcn_at_least_2 = 0;  // tets with WCN >= 2 (inverted tets included)
  int64_t inverted = 0;        // tets with J <= 0
};

// tets: 4 node ids per tet (0-based); a tet whose first id is negative is skipped (dead slot).
// threads >= 2 scans a large mesh's two halves at once; the result is the same for any value.
MeshQuality mesh_quality(const double* xyz, int64_t node_count, const int32_t* tets,
                         int64_t tet_slots, int threads = 1);

// Per-tet values for output (dead slots get NaN).
void per_tet_wcn(const double* xyz, const int32_t* tets, int64_t tet_slots,
                 std::vector<double>& out);

}  // namespace tetmesh::quality
