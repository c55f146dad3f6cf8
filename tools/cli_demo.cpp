// `tetmesh demo`: the bunny by TetGen + optimize and by both meshers of generate.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli_commands.hpp"
#include "histogram_svg.hpp"
#include "table.hpp"

namespace tetmesh_cli {

#ifndef TETMESH_SOURCE_DIR
#define TETMESH_SOURCE_DIR "."
#endif

int cmd_demo(int argc, char** argv) {
  const Args a = parse(
      "demo", argc, argv, 2,
      {{"--out", true}, {"--surface", true}, {"--quiet", false}, {"--help", false}, {"-h", false}});
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!a.positional.empty())
    throw CliError("demo: unexpected argument '" + a.positional[0] + "'", 2);
  const std::string dir = a.get("--out", "tetmesh-demo");
  std::string surface = a.get("--surface", TETMESH_SOURCE_DIR "/data/bunny.off");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CliError("cannot create directory '" + dir + "': " + ec.message());

  std::printf("generating a volume mesh of %s with TetGen (pq1.414Y)\n", surface.c_str());
  tetmesh_t* raw = nullptr;
  check(tetmesh_generate_tetgen(surface.c_str(), "pq1.414Y", &raw));
  Mesh mesh(raw);
  const tetmesh_quality_stats before = quality(mesh.get());
  const std::vector<double> wcn_before = wcn_values(mesh.get());
  std::printf("%s\n", tetmesh_cli::quality_table(before, "TetGen mesh").c_str());
  std::fflush(stdout);

  const RunResult run = run_optimize(mesh.get(), nullptr, a.has("--quiet"));
  const tetmesh_quality_stats after = quality(mesh.get());
  std::printf("%s\n", tetmesh_cli::quality_table(after, "optimized").c_str());
  std::printf("%s\n", tetmesh_cli::report_text(run.report).c_str());

  // The surface meshed by tetmesh_generate, with both meshers, beside TetGen + optimize.
  struct Run {
    std::string label, color;
    Mesh mesh;
    tetmesh_generate_report report{};
    std::string error;
  };
  std::vector<Run> runs;
  runs.push_back({"seed mesher", "#d0402b", nullptr, {}, ""});
  runs.push_back({"tetgen mesher", "#2b9d3c", nullptr, {}, ""});
  for (size_t i = 0; i < runs.size(); ++i) {
    tetmesh_options_t* raw_options = nullptr;
    check(tetmesh_options_create(&raw_options));
    Options options(raw_options);
    check(tetmesh_options_set_int(options.get(), "mesher", static_cast<int64_t>(i)));
    std::printf("generating with the %s\n", runs[i].label.c_str());
    std::fflush(stdout);
    try {
      Generated g = generate_file(surface, nullptr, nullptr, options.get(), a.has("--quiet"));
      runs[i].mesh = std::move(g.mesh);
      runs[i].report = g.report;
      std::printf("%s\n",
                  tetmesh_cli::quality_table(quality(runs[i].mesh.get()), runs[i].label).c_str());
    } catch (const CliError& e) {
      runs[i].error = e.what();
      std::fprintf(stderr, "tetmesh: %s failed: %s\n", runs[i].label.c_str(), e.what());
    }
  }
  // Side by side: one column a mesher; a mesher that failed shows "failed" (its message went
  // to stderr above).
  auto row = [&](const char* name, const char* format, double first, double (*value)(const Run&)) {
    char cell[32];
    std::printf("%-22s", name);
    std::snprintf(cell, sizeof cell, format, first);
    std::printf(" %16s", cell);
    for (const Run& r : runs) {
      if (r.mesh)
        std::snprintf(cell, sizeof cell, format, value(r));
      else
        std::snprintf(cell, sizeof cell, "failed");
      std::printf(" %16s", cell);
    }
    std::printf("\n");
  };
  std::printf("%-22s %16s", "", "TetGen+optimize");
  for (const Run& r : runs) std::printf(" %16s", r.label.c_str());
  std::printf("\n");
  row("tets", "%.0f", static_cast<double>(after.tet_count),
      [](const Run& r) { return static_cast<double>(r.report.tets); });
  row("nodes", "%.0f", static_cast<double>(after.node_count),
      [](const Run& r) { return static_cast<double>(r.report.nodes); });
  row("max WCN", "%.4f", after.wcn[6], [](const Run& r) { return r.report.max_wcn; });
  row("min dihedral (deg)", "%.3f", after.min_dihedral_deg,
      [](const Run& r) { return r.report.min_dihedral_deg; });
  row("seconds", "%.3f", run.report.seconds, [](const Run& r) { return r.report.seconds; });
  std::printf("%-22s %16.4f\n\n", "surface WCN bound", surface_bound(mesh.get()));

  const std::string base = (std::filesystem::path(dir) / "bunny").string();
  write_mesh(mesh.get(), base + ".mesh");
  write_mesh(mesh.get(), base + ".vtu");
  std::vector<HistogramSeries> series = {{"TetGen", kGrey, wcn_before},
                                         {"optimized", kBlue, wcn_values(mesh.get())}};
  for (const Run& r : runs)
    if (r.mesh) series.push_back({r.label, r.color, wcn_values(r.mesh.get())});
  write_file(base + "_wcn.svg",
             tetmesh_cli::histogram_svg(series, "Bunny: WCN relative frequency"));
  std::printf("wrote %s.mesh, %s.vtu, %s_wcn.svg", base.c_str(), base.c_str(), base.c_str());
  const char* const suffixes[] = {"_seed.mesh", "_tetgen_generated.mesh"};
  for (size_t i = 0; i < runs.size(); ++i)
    if (runs[i].mesh) {
      write_mesh(runs[i].mesh.get(), base + suffixes[i]);
      std::printf(", %s%s", base.c_str(), suffixes[i]);
    }
  std::printf("\n");
  // A mesher that failed is reported above and in the table; the demo's files are written.
  return run.status == TETMESH_CANCELLED ? 130 : 0;
}

}  // namespace tetmesh_cli
