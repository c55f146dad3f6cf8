// `tetmesh optimize`: improve a tet mesh (flips + node smoothing).
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_commands.hpp"
#include "histogram_svg.hpp"
#include "table.hpp"

namespace tetmesh_cli {

struct ProgressState {
  bool quiet = false;
  double last_print = -1;
  std::string last_stage;
};

// "cycle 3/10  max WCN 1.734  flips 1234  moves 5678  2.1 s", at most twice a second.
extern "C" int print_progress(const tetmesh_progress* p, void* user_data) {
  ProgressState& state = *static_cast<ProgressState*>(user_data);
  if (!state.quiet) {
    const std::string stage = p->stage ? p->stage : "";
    const bool new_stage = stage != state.last_stage && stage == "final topology";
    if (new_stage || state.last_print < 0 || p->seconds - state.last_print >= 0.5) {
      char wcn[48];
      if (p->max_cost < 1)
        std::snprintf(wcn, sizeof wcn, "max WCN %.3f", 1 / (1 - p->max_cost));
      else
        std::snprintf(wcn, sizeof wcn, "max cost %.3f (inverted)", p->max_cost);
      // The engine counts finished cycles during a cycle's topological pass.
      const bool final_pass = stage == "final topology";
      int cycle = stage == "topology" ? p->cycle + 1 : p->cycle;
      if (cycle > p->cycles) cycle = p->cycles;
      char where[48];
      if (final_pass)
        std::snprintf(where, sizeof where, "final pass");
      else
        std::snprintf(where, sizeof where, "cycle %d/%d", cycle, p->cycles);
      std::fprintf(stderr, "%s  %s  flips %lld  moves %lld  %.1f s\n", where, wcn,
                   static_cast<long long>(p->flips), static_cast<long long>(p->node_moves),
                   p->seconds);
      state.last_print = p->seconds;
    }
    state.last_stage = stage;
  }
  return g_interrupted ? 1 : 0;  // Ctrl-C stops at a safe point, the result is still written
}

RunResult run_optimize(tetmesh_t* mesh, const tetmesh_options_t* options, bool quiet) {
  RunResult r;
  std::memset(&r.report, 0, sizeof r.report);
  r.report.struct_size = sizeof r.report;
  ProgressState state;
  state.quiet = quiet;
  g_interrupted = 0;
  void (*previous)(int) = std::signal(SIGINT, on_sigint);
  r.status = tetmesh_optimize(mesh, options, &r.report, print_progress, &state);
  std::signal(SIGINT, previous == SIG_ERR ? SIG_DFL : previous);
  // tetmesh_optimize runs the full mesh check on its result and fails (input restored)
  // rather than report success with an invalid mesh, so nothing invalid is written with exit 0.
  if (r.status != TETMESH_CANCELLED) check(r.status);
  return r;
}

std::string options_json(const tetmesh_options_t* options, int indent) {
  std::vector<std::pair<std::string, std::string>> members;
  for (int i = 0; i < tetmesh_options_count(); ++i) {
    const char* key = nullptr;
    check(tetmesh_options_info(i, &key, nullptr, nullptr));
    double v = 0;
    check(tetmesh_options_get_real(options, key, &v));
    members.emplace_back(key, tetmesh_cli::json_number(v));
  }
  return tetmesh_cli::json_object(members, indent);
}

int cmd_optimize(int argc, char** argv) {
  const Args a = parse("optimize", argc, argv, 2,
                       {{"-o", true},
                        {"--output", true},
                        {"--fixed", true},
                        {"--cycles", true},
                        {"--sweeps", true},
                        {"--threshold", true},
                        {"--beta", true},
                        {"--boundary-flips", false},
                        {"--mode", true},
                        {"--set", true},
                        {"--report", true},
                        {"--histogram", true},
                        {"--vtu", true},
                        {"--quiet", false},
                        {"--help", false},
                        {"-h", false}});
  if (print_help_if_asked(a, true)) return 0;
  single_positional(a, "optimize", "input mesh");
  const std::string out = output_path(a, "optimize");

  tetmesh_options_t* raw_options = nullptr;
  check(tetmesh_options_create(&raw_options));
  Options options(raw_options);
  for (const char* key : {"cycles", "sweeps", "threshold", "beta"}) {
    const std::string flag = std::string("--") + key;
    if (a.has(flag)) set_option(options.get(), key, flag, a.get(flag));
  }
  if (a.has("--boundary-flips")) check(tetmesh_options_set_int(options.get(), "boundary_flips", 1));
  if (a.has("--mode")) {
    const std::string m = a.get("--mode");
    if (m != "seed" && m != "default")
      throw CliError("option '--mode': '" + m + "' is not seed or default", 2);
    check(tetmesh_options_set_int(options.get(), "mode", m == "seed" ? 1 : 0));
  }
  apply_set_flags(options.get(), a);
  const bool quiet = a.has("--quiet");

  Mesh mesh = read_mesh(a.positional[0]);
  // The CLI speaks 1-based node ids, like the files it reads.
  check(tetmesh_set_index_base(mesh.get(), 1));
  if (a.has("--fixed")) {
    int64_t n = 0;
    check(tetmesh_get_fixed_node_count(mesh.get(), &n));
    std::vector<int32_t> ids(static_cast<size_t>(n));
    check(tetmesh_get_fixed_nodes(mesh.get(), n, ids.data()));
    const std::vector<int32_t> extra = read_fixed_file(a.get("--fixed"));
    ids.insert(ids.end(), extra.begin(), extra.end());  // file's RequiredVertices stay fixed
    check(tetmesh_set_fixed_nodes(mesh.get(), static_cast<int64_t>(ids.size()), ids.data()));
  }

  const tetmesh_quality_stats before = quality(mesh.get());
  std::vector<double> wcn_before;
  if (a.has("--histogram")) wcn_before = wcn_values(mesh.get());
  std::printf("%s\n", tetmesh_cli::quality_table(before, "input " + a.positional[0]).c_str());
  std::fflush(stdout);

  const RunResult run = run_optimize(mesh.get(), options.get(), quiet);
  const tetmesh_quality_stats after = quality(mesh.get());
  std::printf("%s\n", tetmesh_cli::quality_table(after, "optimized").c_str());
  std::printf("%s", tetmesh_cli::report_text(run.report).c_str());

  write_mesh(mesh.get(), out);
  if (a.has("--vtu")) write_mesh(mesh.get(), a.get("--vtu"));
  if (a.has("--histogram"))
    write_file(a.get("--histogram"),
               tetmesh_cli::histogram_svg(
                   {{"before", kGrey, wcn_before}, {"after", kBlue, wcn_values(mesh.get())}},
                   "WCN relative frequency: " +
                       std::filesystem::path(a.positional[0]).filename().string()));
  if (a.has("--report"))
    write_file(a.get("--report"),
               tetmesh_cli::json_object(
                   {{"input", tetmesh_cli::json_string(a.positional[0])},
                    {"output", tetmesh_cli::json_string(out)},
                    {"status", tetmesh_cli::json_string(tetmesh_status_string(run.status))},
                    {"options", options_json(options.get(), 1)},
                    {"before", tetmesh_cli::quality_json(before, 1)},
                    {"after", tetmesh_cli::quality_json(after, 1)},
                    {"report", tetmesh_cli::report_json(run.report, 1)}}) +
                   "\n");
  if (run.status == TETMESH_CANCELLED) {
    std::fprintf(stderr, "tetmesh: interrupted; wrote the partial (valid) result to %s\n",
                 out.c_str());
    return 130;
  }
  return 0;
}

}  // namespace tetmesh_cli
