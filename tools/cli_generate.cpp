// `tetmesh generate`: a volume mesh of a closed surface.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_commands.hpp"
#include "histogram_svg.hpp"
#include "table.hpp"
#include "vtu_fields.hpp"

namespace tetmesh_cli {

struct GenerateProgressState {
  bool quiet = false;
  bool tty = false;
  std::string stage;
  double last_print = -1;
};

// "[##########----------]  50%  recovery      3.2 s": redrawn in place on a terminal, one line
// a stage otherwise.
extern "C" int print_generate_progress(const tetmesh_progress* p, void* user_data) {
  GenerateProgressState& state = *static_cast<GenerateProgressState*>(user_data);
  if (!state.quiet) {
    const std::string stage = p->stage ? p->stage : "";
    const bool new_stage = stage != state.stage;
    if (new_stage || (state.tty && p->seconds - state.last_print >= 0.2)) {
      const int width = 30;
      double f = p->fraction < 0 ? 0 : (p->fraction > 1 ? 1 : p->fraction);
      const int filled = static_cast<int>(f * width + 0.5);
      std::string bar(static_cast<size_t>(filled), '#');
      bar.append(static_cast<size_t>(width - filled), '-');
      if (state.tty) {
        std::fprintf(stderr, "%s[%s] %3d%%  %-20s %7.1f s",
                     new_stage && !state.stage.empty() ? "\n" : "\r", bar.c_str(),
                     static_cast<int>(f * 100 + 0.5), stage.c_str(), p->seconds);
      } else {
        std::fprintf(stderr, "[%s] %3d%%  %-20s %7.1f s\n", bar.c_str(),
                     static_cast<int>(f * 100 + 0.5), stage.c_str(), p->seconds);
      }
      std::fflush(stderr);
      state.stage = stage;
      state.last_print = p->seconds;
    }
  }
  return g_interrupted ? 1 : 0;
}

// "X,Y,Z" (count 3) or "X,Y,Z,REF" (count 4).
std::vector<double> parse_tuple(const std::string& flag, const std::string& text, size_t count) {
  std::vector<double> v;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    v.push_back(parse_number(flag, text.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (v.size() != count)
    throw CliError("option '" + flag + "': '" + text + "' needs " + std::to_string(count) +
                       " comma-separated numbers",
                   2);
  return v;
}

Generated generate_file(const std::string& surface, const char* tags,
                        const tetmesh_sizing_t* sizing, const tetmesh_options_t* options,
                        bool quiet) {
  Generated g;
  std::memset(&g.report, 0, sizeof g.report);
  g.report.struct_size = sizeof g.report;
  GenerateProgressState state;
  state.quiet = quiet;
  state.tty = isatty(STDERR_FILENO) != 0;
  g_interrupted = 0;
  void (*previous)(int) = std::signal(SIGINT, on_sigint);
  tetmesh_t* raw = nullptr;
  const tetmesh_status status = tetmesh_generate_file(
      surface.c_str(), tags, sizing, options, &g.report, print_generate_progress, &state, &raw);
  std::signal(SIGINT, previous == SIG_ERR ? SIG_DFL : previous);
  if (!quiet && state.tty && !state.stage.empty()) std::fputc('\n', stderr);
  check(status);
  g.mesh.reset(raw);
  return g;
}

double surface_bound(const tetmesh_t* mesh) {
  int64_t nnodes = 0, ntets = 0, ntri = 0;
  check(tetmesh_get_sizes(mesh, &nnodes, &ntets));
  check(tetmesh_get_boundary_sizes(mesh, &ntri));
  std::vector<double> xyz(static_cast<size_t>(3 * nnodes));
  std::vector<int32_t> tris(static_cast<size_t>(3 * ntri));
  check(tetmesh_get_nodes(mesh, nnodes, xyz.data()));
  check(tetmesh_get_boundary(mesh, ntri, tris.data(), nullptr));
  int base = 0;
  check(tetmesh_get_index_base(mesh, &base));
  double bound = 0;
  check(tetmesh_surface_wcn_bound(base, nnodes, xyz.data(), ntri, tris.data(), &bound, nullptr));
  return bound;
}

// sizing_seconds: the field built by the CLI before the call (not in the library's report).
std::string generate_report_text(const tetmesh_generate_report& r, double bound,
                                 double sizing_seconds) {
  char buf[160];
  std::string out = "generation report\n";
  const std::pair<const char*, int64_t> counts[] = {
      {"surface triangles", r.surface_triangles},
      {"recovered by flips", r.recovered_by_flips},
      {"steiner points", r.steiner_points},
      {"missing after insertion", r.missing_after_insertion},
      {"recovered with steiner", r.recovered_with_steiner},
      {"interior points", r.interior_points},
      {"refinement points", r.refinement_points},
      {"simply partitioned removed", r.simply_partitioned_removed},
      {"apex points", r.apex_points},
      {"apex moves", r.apex_moves},
      {"optimizer flips", r.optimize_flips},
      {"optimizer node moves", r.optimize_node_moves}};
  for (const auto& c : counts) {
    std::snprintf(buf, sizeof buf, "  %-28s %lld\n", c.first, static_cast<long long>(c.second));
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "  %-28s %.4f (surface bound %.4f)\n", "max WCN", r.max_wcn,
                bound);
  out += buf;
  std::snprintf(buf, sizeof buf, "  %-28s %.3f deg\n", "min dihedral", r.min_dihedral_deg);
  out += buf;
  std::snprintf(buf, sizeof buf, "  %-28s %.17g\n", "volume", r.volume);
  out += buf;
  const std::pair<const char*, double> stages[] = {
      {"sizing", sizing_seconds},
      {"check", r.seconds_check},
      {"box", r.seconds_box},
      {"tiling", r.seconds_tiling},
      {"boundary nodes", r.seconds_boundary_nodes},
      {"recovery", r.seconds_recovery},
      {"outside", r.seconds_outside},
      {"refinement", r.seconds_refinement},
      {"simply partitioned", r.seconds_simply_partitioned},
      {"tetgen", r.seconds_tetgen},
      {"optimize", r.seconds_optimize},
      {"apex points", r.seconds_apex_points},
      {"apex moves", r.seconds_apex_moves}};
  for (const auto& st : stages) {
    if (st.second <= 0) continue;
    std::snprintf(buf, sizeof buf, "  %-28s %.3f s\n", (std::string("time ") + st.first).c_str(),
                  st.second);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "  %-28s %.3f s (%.0f tets/s)\n", "time", r.seconds,
                r.seconds > 0 ? static_cast<double>(r.tets) / r.seconds : 0.0);
  out += buf;
  return out;
}

// The mesh with quality per tet and the sizing field at its nodes, as ASCII VTU.
void write_generated_vtu(const tetmesh_t* mesh, const tetmesh_sizing_t* sizing,
                         const std::string& path) {
  int64_t nnodes = 0, ntets = 0;
  check(tetmesh_get_sizes(mesh, &nnodes, &ntets));
  std::vector<double> xyz(static_cast<size_t>(3 * nnodes));
  std::vector<int32_t> tets(static_cast<size_t>(4 * ntets));
  std::vector<int32_t> refs(static_cast<size_t>(ntets));
  check(tetmesh_get_nodes(mesh, nnodes, xyz.data()));
  check(tetmesh_get_tets(mesh, ntets, tets.data(), refs.data()));
  int base = 0;
  check(tetmesh_get_index_base(mesh, &base));
  for (int32_t& v : tets) v -= base;
  tetmesh_cli::NamedValues cells, points;
  const std::pair<const char*, int> measures[] = {{"wcn", TETMESH_MEASURE_WCN},
                                                  {"cost", TETMESH_MEASURE_COST},
                                                  {"aspect_ratio", TETMESH_MEASURE_ASPECT_RATIO},
                                                  {"min_dihedral", TETMESH_MEASURE_MIN_DIHEDRAL},
                                                  {"region", TETMESH_MEASURE_REGION}};
  for (const auto& m : measures) {
    std::vector<double> v(static_cast<size_t>(ntets));
    check(tetmesh_tet_measure(mesh, m.second, ntets, v.data()));
    cells.emplace_back(m.first, std::move(v));
  }
  std::vector<double> h(static_cast<size_t>(nnodes));
  check(tetmesh_sizing_evaluate(sizing, nnodes, xyz.data(), h.data()));
  points.emplace_back("size", std::move(h));
  if (!tetmesh_cli::write_vtu_with_fields(path, xyz, tets, cells, points))
    throw CliError("cannot write '" + path + "': " + std::strerror(errno));
}

int cmd_generate(int argc, char** argv) {
  const Args a = parse("generate", argc, argv, 2,
                       {{"-o", true},
                        {"--output", true},
                        {"--tags", true},
                        {"--size", true},
                        {"--sizing", true},
                        {"--hgrad", true},
                        {"--hmin", true},
                        {"--hmax", true},
                        {"--mesher", true},
                        {"--hole", true},
                        {"--region", true},
                        {"--no-optimize", false},
                        {"--set", true},
                        {"--vtu", true},
                        {"--histogram", true},
                        {"--quiet", false},
                        {"--help", false},
                        {"-h", false}});
  if (print_help_if_asked(a, true)) return 0;
  single_positional(a, "generate", "surface file");
  const std::string surface = a.positional[0];
  const std::string out = output_path(a, "generate");
  if (a.has("--size") && a.has("--sizing"))
    throw CliError("generate: give --size or --sizing, not both", 2);

  tetmesh_options_t* raw_options = nullptr;
  check(tetmesh_options_create(&raw_options));
  Options options(raw_options);
  for (const char* key : {"hgrad", "hmin", "hmax"}) {
    const std::string flag = std::string("--") + key;
    if (a.has(flag)) set_option(options.get(), key, flag, a.get(flag));
  }
  if (a.has("--mesher")) {
    const std::string m = a.get("--mesher");
    if (m != "seed" && m != "tetgen")
      throw CliError("option '--mesher': '" + m + "' is not seed or tetgen", 2);
    check(tetmesh_options_set_int(options.get(), "mesher", m == "tetgen" ? 1 : 0));
  }
  if (a.has("--no-optimize")) check(tetmesh_options_set_int(options.get(), "generate_optimize", 0));
  apply_set_flags(options.get(), a);
  std::vector<double> holes, region_xyz;
  std::vector<int32_t> region_refs;
  if (a.all.count("--hole"))
    for (const std::string& t : a.all.at("--hole")) {
      const std::vector<double> p = parse_tuple("--hole", t, 3);
      holes.insert(holes.end(), p.begin(), p.end());
    }
  if (a.all.count("--region"))
    for (const std::string& t : a.all.at("--region")) {
      const std::vector<double> p = parse_tuple("--region", t, 4);
      if (p[3] != static_cast<int32_t>(p[3]))
        throw CliError("option '--region': ref '" + t + "' is not an integer", 2);
      region_xyz.insert(region_xyz.end(), p.begin(), p.begin() + 3);
      region_refs.push_back(static_cast<int32_t>(p[3]));
    }
  check(tetmesh_options_set_holes(options.get(), static_cast<int64_t>(holes.size() / 3),
                                  holes.data()));
  check(tetmesh_options_set_regions(options.get(), static_cast<int64_t>(region_refs.size()),
                                    region_xyz.data(), region_refs.data()));

  // The field is built here (not left to the library's default) so that --vtu can sample
  // exactly the field the mesh was made with.
  tetmesh_sizing_t* raw_sizing = nullptr;
  const auto sizing_start = std::chrono::steady_clock::now();
  if (a.has("--size"))
    check(tetmesh_sizing_create_uniform(parse_number("--size", a.get("--size")), options.get(),
                                        &raw_sizing));
  else if (a.has("--sizing"))
    check(tetmesh_sizing_create_vdb(a.get("--sizing").c_str(), options.get(), &raw_sizing));
  else
    check(tetmesh_sizing_create_surface_file(surface.c_str(), options.get(), &raw_sizing));
  Sizing sizing(raw_sizing);
  const double sizing_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sizing_start).count();

  const std::string tags = a.get("--tags");
  Generated g = generate_file(surface, a.has("--tags") ? tags.c_str() : nullptr, sizing.get(),
                              options.get(), a.has("--quiet"));
  // The CLI speaks 1-based node ids, like the files it writes.
  check(tetmesh_set_index_base(g.mesh.get(), 1));
  const tetmesh_quality_stats s = quality(g.mesh.get());
  std::printf("%s\n", tetmesh_cli::quality_table(s, "generated " + surface).c_str());
  std::printf("%s",
              generate_report_text(g.report, surface_bound(g.mesh.get()), sizing_seconds).c_str());
  write_mesh(g.mesh.get(), out);
  if (a.has("--vtu")) write_generated_vtu(g.mesh.get(), sizing.get(), a.get("--vtu"));
  if (a.has("--histogram")) {
    const std::string name = std::filesystem::path(surface).filename().string();
    write_file(a.get("--histogram"),
               tetmesh_cli::histogram_svg({{"generated", kBlue, wcn_values(g.mesh.get())}},
                                          "WCN relative frequency: " + name));
  }
  return 0;
}

}  // namespace tetmesh_cli
