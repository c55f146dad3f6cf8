#include "table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace tetmesh_cli {

namespace {

const char* const kColumns[7] = {"min", "20th", "40th", "median", "60th", "80th", "max"};
const char* const kJsonColumns[7] = {"min", "p20", "p40", "median", "p60", "p80", "max"};

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string row(const char* name, const double values[7]) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%-8s", name);
  std::string s = buf;
  for (int i = 0; i < 7; ++i) s += format(" %10.6f", values[i]);
  return s + "\n";
}

std::string count_line(const char* name, long long v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-20s %12lld\n", name, v);
  return buf;
}

std::string real_line(const char* name, double v, const char* unit) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-20s %12.4f%s\n", name, v, unit);
  return buf;
}

std::string distribution_json(const double values[7], int indent) {
  std::vector<std::pair<std::string, std::string>> m;
  for (int i = 0; i < 7; ++i) m.emplace_back(kJsonColumns[i], json_number(values[i]));
  return json_object(m, indent);
}

}  // namespace

std::string quality_table(const tetmesh_quality_stats& s, const std::string& title) {
  std::string out = title + ": " + std::to_string(s.tet_count) + " tetrahedra, " +
                    std::to_string(s.node_count) + " nodes\n";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%-8s", "");
  out += buf;
  for (const char* c : kColumns) {
    std::snprintf(buf, sizeof buf, " %10s", c);
    out += buf;
  }
  out += "\n";
  out += row("WCN", s.wcn);
  out += row("AR", s.aspect_ratio);
  out += count_line("nodes", s.node_count);
  out += count_line("tets", s.tet_count);
  out += real_line("min dihedral", s.min_dihedral_deg, " deg");
  out += real_line("max dihedral", s.max_dihedral_deg, " deg");
  out += count_line("tets with WCN >= 2", s.wcn_at_least_2);
  out += count_line("inverted", s.inverted);
  // Only shown when it happened: a mesh given with every tet negatively oriented.
  if (s.reoriented) out += count_line("reoriented", s.reoriented);
  return out;
}

std::string report_text(const tetmesh_report& r) {
  std::string out = "optimization report\n";
  out += real_line("max WCN before", r.initial_max_wcn, "");
  out += real_line("max WCN after", r.final_max_wcn, "");
  out += real_line("median WCN before", r.initial_median_wcn, "");
  out += real_line("median WCN after", r.final_median_wcn, "");
  out += real_line("p80 WCN before", r.initial_p80_wcn, "");
  out += real_line("p80 WCN after", r.final_p80_wcn, "");
  out += real_line("min dihedral before", r.initial_min_dihedral_deg, " deg");
  out += real_line("min dihedral after", r.final_min_dihedral_deg, " deg");
  out += real_line("max cost before", r.initial_max_cost, "");
  out += real_line("max cost after", r.final_max_cost, "");
  out += count_line("2-3 flips", r.flips_2_3);
  out += count_line("3-2 flips", r.flips_3_2);
  out += count_line("4-4 flips", r.flips_4_4);
  out += count_line("edge removals", r.edge_removals);
  out += count_line("boundary flips", r.boundary_flips);
  out += count_line("node moves", r.node_moves);
  out += count_line("distribution flips", r.distribution_flips);
  out += count_line("distribution moves", r.distribution_moves);
  // Only shown when it happened: the input was handed back to keep the distribution promise.
  if (r.distribution_fallback == 1) out += count_line("input restored", 1);
  if (r.distribution_fallback == 2) out += count_line("distribution worse, max lower: kept", 1);
  out += count_line("node move + flip", r.node_move_flips);
  out += count_line("multi-face removals", r.multi_face_removals);
  out += count_line("flip + flip", r.lookahead_flip_flips);
  out += count_line("2-ring smooth + flip", r.lookahead_smooth_flips);
  out += count_line("cycles", r.cycles_run);
  out += real_line("time", r.seconds, " s");
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-20s %12s\n", "stop reason",
                tetmesh_stop_reason_string(r.stop_reason));
  out += buf;
  static const char* const kMoves[] = {
      "none", "flip", "smoothing", "node move + flip", "flip + flip", "2-ring smooth + flip"};
  const int last = r.last_improvement;
  std::snprintf(buf, sizeof buf, "%-20s %12s\n", "last max lowered by",
                last >= 0 && last < 6 ? kMoves[last] : "?");
  return out + buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  // The shortest of 15..17 significant digits that reads back as the same double.
  for (int digits = 15; digits < 17; ++digits) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return format("%.17g", v);
}

std::string json_object(const std::vector<std::pair<std::string, std::string>>& members,
                        int indent) {
  const std::string pad(2 * indent, ' '), inner(2 * indent + 2, ' ');
  std::string out = "{";
  for (size_t i = 0; i < members.size(); ++i) {
    out += i ? ",\n" : "\n";
    out += inner + json_string(members[i].first) + ": " + members[i].second;
  }
  return out + (members.empty() ? "}" : "\n" + pad + "}");
}

std::string quality_json(const tetmesh_quality_stats& s, int indent) {
  return json_object({{"nodes", std::to_string(s.node_count)},
                      {"tets", std::to_string(s.tet_count)},
                      {"wcn", distribution_json(s.wcn, indent + 1)},
                      {"aspect_ratio", distribution_json(s.aspect_ratio, indent + 1)},
                      {"min_dihedral_deg", json_number(s.min_dihedral_deg)},
                      {"max_dihedral_deg", json_number(s.max_dihedral_deg)},
                      {"max_cost", json_number(s.max_cost)},
                      {"wcn_at_least_2", std::to_string(s.wcn_at_least_2)},
                      {"inverted", std::to_string(s.inverted)},
                      {"reoriented", std::to_string(s.reoriented)}},
                     indent);
}

std::string report_json(const tetmesh_report& r, int indent) {
  return json_object({{"initial_max_cost", json_number(r.initial_max_cost)},
                      {"final_max_cost", json_number(r.final_max_cost)},
                      {"initial_max_wcn", json_number(r.initial_max_wcn)},
                      {"final_max_wcn", json_number(r.final_max_wcn)},
                      {"flips_2_3", std::to_string(r.flips_2_3)},
                      {"flips_3_2", std::to_string(r.flips_3_2)},
                      {"flips_4_4", std::to_string(r.flips_4_4)},
                      {"edge_removals", std::to_string(r.edge_removals)},
                      {"boundary_flips", std::to_string(r.boundary_flips)},
                      {"node_moves", std::to_string(r.node_moves)},
                      {"cycles_run", std::to_string(r.cycles_run)},
                      {"seconds", json_number(r.seconds)},
                      {"stop_reason", json_string(tetmesh_stop_reason_string(r.stop_reason))},
                      {"initial_median_wcn", json_number(r.initial_median_wcn)},
                      {"final_median_wcn", json_number(r.final_median_wcn)},
                      {"initial_p80_wcn", json_number(r.initial_p80_wcn)},
                      {"final_p80_wcn", json_number(r.final_p80_wcn)},
                      {"initial_min_dihedral_deg", json_number(r.initial_min_dihedral_deg)},
                      {"final_min_dihedral_deg", json_number(r.final_min_dihedral_deg)},
                      {"distribution_flips", std::to_string(r.distribution_flips)},
                      {"distribution_moves", std::to_string(r.distribution_moves)},
                      {"distribution_fallback", std::to_string(r.distribution_fallback)},
                      {"last_improvement", std::to_string(r.last_improvement)},
                      {"node_move_flips", std::to_string(r.node_move_flips)},
                      {"multi_face_removals", std::to_string(r.multi_face_removals)},
                      {"lookahead_flip_flips", std::to_string(r.lookahead_flip_flips)},
                      {"lookahead_smooth_flips", std::to_string(r.lookahead_smooth_flips)}},
                     indent);
}

}  // namespace tetmesh_cli
