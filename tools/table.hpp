// Text and JSON formatting of the C API's quality statistics and optimizer report: the
// seed's percentile table (min, 20th, 40th, median, 60th, 80th, max of WCN and AR).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tetmesh.h"

namespace tetmesh_cli {

// The seed-style table of one mesh under a title line such as "input".
std::string quality_table(const tetmesh_quality_stats& stats, const std::string& title);

// Flip counts, node moves, cycles, time and stop reason, one item a line.
std::string report_text(const tetmesh_report& report);

// Minimal JSON building: values are already-serialized JSON text.
std::string json_string(const std::string& s);
std::string json_number(double v);  // non-finite -> null (JSON has no inf/NaN)
std::string json_object(const std::vector<std::pair<std::string, std::string>>& members,
                        int indent = 0);

std::string quality_json(const tetmesh_quality_stats& stats, int indent = 0);
std::string report_json(const tetmesh_report& report, int indent = 0);

}  // namespace tetmesh_cli
