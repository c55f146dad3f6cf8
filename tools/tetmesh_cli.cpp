// The `tetmesh` command-line tool. Built on the public C API only (tetmesh.h), so whatever a
// CLI user can do a solver linking libtetmesh.so can do too. All formatting lives here.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "histogram_svg.hpp"
#include "table.hpp"
#include "tetmesh.h"
#include "vtu_fields.hpp"

#ifndef TETMESH_SOURCE_DIR
#define TETMESH_SOURCE_DIR "."
#endif

namespace {

using tetmesh_cli::HistogramSeries;

// A failure to report on stderr with exit code `code` (1: runtime error, 2: usage error).
struct CliError : std::runtime_error {
  CliError(const std::string& message, int exit_code = 1)
      : std::runtime_error(message), code(exit_code) {}
  int code;
};

// Throws the library's message when a call fails; partial success (> 0) is fine.
tetmesh_status check(tetmesh_status status) {
  if (status < 0) {
    const char* message = tetmesh_last_error();
    throw CliError(message && *message ? message : tetmesh_status_string(status));
  }
  return status;
}

struct SizingDeleter {
  void operator()(tetmesh_sizing_t* s) const { tetmesh_sizing_destroy(s); }
};
struct MeshDeleter {
  void operator()(tetmesh_t* m) const { tetmesh_destroy(m); }
};
struct OptionsDeleter {
  void operator()(tetmesh_options_t* o) const { tetmesh_options_destroy(o); }
};
using Mesh = std::unique_ptr<tetmesh_t, MeshDeleter>;
using Options = std::unique_ptr<tetmesh_options_t, OptionsDeleter>;
using Sizing = std::unique_ptr<tetmesh_sizing_t, SizingDeleter>;

Mesh read_mesh(const std::string& path) {
  tetmesh_t* raw = nullptr;
  check(tetmesh_read(path.c_str(), &raw));
  return Mesh(raw);
}

void write_mesh(const tetmesh_t* mesh, const std::string& path) {
  check(tetmesh_write(mesh, path.c_str()));
}

tetmesh_quality_stats quality(const tetmesh_t* mesh) {
  tetmesh_quality_stats s;
  std::memset(&s, 0, sizeof s);
  s.struct_size = sizeof s;
  check(tetmesh_quality(mesh, &s));
  return s;
}

std::vector<double> wcn_values(const tetmesh_t* mesh) {
  int64_t nnodes = 0, ntets = 0;
  check(tetmesh_get_sizes(mesh, &nnodes, &ntets));
  std::vector<double> v(static_cast<size_t>(ntets));
  check(tetmesh_tet_measure(mesh, TETMESH_MEASURE_WCN, ntets, v.data()));
  return v;
}

void write_file(const std::string& path, const std::string& text) {
  if (!tetmesh_cli::write_text_file(path, text))
    throw CliError("cannot write '" + path + "': " + std::strerror(errno));
}

// ---- command-line parsing ----

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;            // flag -> value ("" for switches)
  std::map<std::string, std::vector<std::string>> all;  // flag -> every value, in order
  bool has(const std::string& flag) const { return values.count(flag) != 0; }
  std::string get(const std::string& flag, const std::string& fallback = "") const {
    auto it = values.find(flag);
    return it == values.end() ? fallback : it->second;
  }
};

// flags: name -> true if it takes a value. Rejects unknown flags by name.
Args parse(const std::string& command, int argc, char** argv, int first,
           const std::map<std::string, bool>& flags) {
  Args args;
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-') {
      auto it = flags.find(a);
      if (it == flags.end())
        throw CliError(command + ": unknown option '" + a + "' (see --help)", 2);
      if (it->second) {
        if (i + 1 >= argc) throw CliError(command + ": option '" + a + "' needs a value", 2);
        args.values[a] = argv[++i];
        args.all[a].push_back(args.values[a]);
      } else {
        args.values[a] = "";
      }
    } else {
      args.positional.push_back(a);
    }
  }
  return args;
}

double parse_number(const std::string& flag, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw CliError("option '" + flag + "': '" + text + "' is not a number", 2);
  return v;
}

// 1-based node ids separated by whitespace.
std::vector<int32_t> read_fixed_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CliError("cannot open fixed-node file '" + path + "': " + std::strerror(errno));
  std::vector<int32_t> ids;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(token.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE || v < INT32_MIN || v > INT32_MAX)
      throw CliError("fixed-node file '" + path + "': '" + token + "' is not a node id");
    ids.push_back(static_cast<int32_t>(v));
  }
  return ids;
}

// ---- progress ----

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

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

struct RunResult {
  tetmesh_status status;
  tetmesh_report report;
};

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

const char* const kGrey = "#808080";
const char* const kBlue = "#1f5fbf";

// ---- commands ----

const char* const kUsage =
    "usage: tetmesh <command> [options]\n"
    "\n"
    "commands:\n"
    "  optimize IN -o OUT [options]   improve a tet mesh (flips + node smoothing)\n"
    "  adapt IN -o OUT (--size H | --sizing FILE.vdb | --nodal-size FILE.sol)\n"
    "        [--hgrad G] [--hmin H] [--hmax H] [--hausd D] [--passes N] [--quiet]\n"
    "                                 refine/coarsen toward edge lengths |e| / h in\n"
    "                                 [1/sqrt2, sqrt2], then optimize\n"
    "  stats MESH [--json] [--histogram FILE.svg] [--vtu FILE.vtu]\n"
    "                                 quality table of a mesh\n"
    "  convert IN OUT                 convert between .mesh, .meshb, .node/.ele, .vtu, .msh,\n"
    "                                 .su2, .ugrid/.b8.ugrid/.lb8.ugrid, .cgns\n"
    "  demo [--out DIR] [--surface FILE] [--quiet]\n"
    "                                 the bunny meshed by TetGen + optimize and by both\n"
    "                                 meshers of `generate`, side by side, with plots\n"
    "  generate SURFACE -o OUT [options]\n"
    "                                 volume mesh of a closed surface (.off .stl .obj .mesh)\n"
    "  version                        print the library version\n"
    "\n"
    "optimize options:\n"
    "  -o, --output OUT      output mesh (required)\n"
    "  --fixed FILE          whitespace-separated 1-based ids of nodes that must not move\n"
    "  --cycles N            convergence cycles\n"
    "  --sweeps N            smoothing sweeps per cycle\n"
    "  --threshold C         cost threshold of the topological pass\n"
    "  --beta B              smoothing step multiplier\n"
    "  --boundary-flips      allow flips that retriangulate the boundary surface\n"
    "  --mode seed|default   the seed's algorithms as published, or the improved ones\n"
    "  --set KEY=VALUE       any optimizer option by key, repeatable (see `tetmesh optimize "
    "--help`)\n"
    "  --report FILE.json    write the report and before/after statistics as JSON\n"
    "  --histogram FILE.svg  relative-frequency plot of WCN before and after\n"
    "  --vtu FILE.vtu        the optimized mesh with per-tet quality for ParaView\n"
    "  --quiet               no progress on stderr\n"
    "(defaults and bounds of every option: tetmesh optimize --help)\n"
    "\n"
    "generate options:\n"
    "  -o, --output OUT      output mesh with its boundary triangles and tags (required)\n"
    "  --tags FILE           per-triangle tags, one integer a line\n"
    "  --size H              uniform target edge length\n"
    "  --sizing FILE.vdb     target edge lengths from a float grid named \"size\"\n"
    "  --hgrad G             gradation of the sizing field (default 1.3)\n"
    "  --hmin H, --hmax H    floor and cap of the sizing field\n"
    "  --mesher seed|tetgen  the seed's pipeline (default) or TetGen, then refinement\n"
    "  --hole X,Y,Z          a point of a hole (repeatable)\n"
    "  --region X,Y,Z,REF    a point of a region and its ref (repeatable)\n"
    "  --no-optimize         skip the final convergence cycle\n"
    "  --set KEY=VALUE       any option by key (see `tetmesh optimize --help`)\n"
    "  --vtu FILE.vtu        the mesh with per-tet quality and the sizing field at the nodes\n"
    "  --histogram FILE.svg  relative-frequency plot of WCN\n"
    "  --quiet               no progress on stderr\n";

void print_option_keys() {
  std::printf("\noptimizer option keys (--set KEY=VALUE):\n");
  for (int i = 0; i < tetmesh_options_count(); ++i) {
    const char *key = nullptr, *doc = nullptr;
    int is_int = 0;
    check(tetmesh_options_info(i, &key, &doc, &is_int));
    double lo = 0, hi = 0, def = 0;
    check(tetmesh_options_get_bounds(key, &lo, &hi, &def));
    std::printf("  %-16s %s [%g, %g], default %g: %s\n", key, is_int ? "int " : "real", lo, hi, def,
                doc);
  }
}

void set_option(tetmesh_options_t* options, const std::string& key, const std::string& flag,
                const std::string& text) {
  check(tetmesh_options_set_real(options, key.c_str(), parse_number(flag, text)));
}

// Every --set KEY=VALUE of the command line, in order.
void apply_set_flags(tetmesh_options_t* options, const Args& a) {
  const auto it = a.all.find("--set");
  if (it == a.all.end()) return;
  for (const std::string& kv : it->second) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos) throw CliError("option '--set': expected KEY=VALUE", 2);
    set_option(options, kv.substr(0, eq), "--set", kv.substr(eq + 1));
  }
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
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    print_option_keys();
    return 0;
  }
  if (a.positional.size() != 1)
    throw CliError("optimize: expected one input mesh, got " + std::to_string(a.positional.size()) +
                       " (see --help)",
                   2);
  const std::string out = a.get("-o", a.get("--output"));
  if (out.empty()) throw CliError("optimize: missing -o OUT", 2);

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

int cmd_stats(int argc, char** argv) {
  const Args a = parse("stats", argc, argv, 2,
                       {{"--json", false},
                        {"--histogram", true},
                        {"--vtu", true},
                        {"--help", false},
                        {"-h", false}});
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a.positional.size() != 1)
    throw CliError(
        "stats: expected one mesh, got " + std::to_string(a.positional.size()) + " (see --help)",
        2);
  const std::string& path = a.positional[0];
  Mesh mesh = read_mesh(path);
  const tetmesh_quality_stats s = quality(mesh.get());
  if (a.has("--json"))
    std::printf("%s\n", tetmesh_cli::json_object({{"mesh", tetmesh_cli::json_string(path)},
                                                  {"quality", tetmesh_cli::quality_json(s, 1)}})
                            .c_str());
  else
    std::printf("%s", tetmesh_cli::quality_table(s, path).c_str());
  if (a.has("--histogram")) {
    const std::string name = std::filesystem::path(path).filename().string();
    write_file(a.get("--histogram"),
               tetmesh_cli::histogram_svg({{name, kBlue, wcn_values(mesh.get())}},
                                          "WCN relative frequency: " + name));
  }
  if (a.has("--vtu")) write_mesh(mesh.get(), a.get("--vtu"));
  return 0;
}

int cmd_convert(int argc, char** argv) {
  const Args a = parse("convert", argc, argv, 2, {{"--help", false}, {"-h", false}});
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a.positional.size() != 2)
    throw CliError("convert: expected IN OUT, got " + std::to_string(a.positional.size()) +
                       " arguments (see --help)",
                   2);
  Mesh mesh = read_mesh(a.positional[0]);
  write_mesh(mesh.get(), a.positional[1]);
  return 0;
}

// ---- generate ----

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

struct Generated {
  Mesh mesh;
  tetmesh_generate_report report;
};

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

// The surface's WCN bound, from the generated mesh: its boundary is the input surface.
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

std::string generate_report_text(const tetmesh_generate_report& r, double bound) {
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
      {"check", r.seconds_check},           {"box", r.seconds_box},
      {"tiling", r.seconds_tiling},         {"boundary nodes", r.seconds_boundary_nodes},
      {"recovery", r.seconds_recovery},     {"outside", r.seconds_outside},
      {"refinement", r.seconds_refinement}, {"simply partitioned", r.seconds_simply_partitioned},
      {"tetgen", r.seconds_tetgen},         {"optimize", r.seconds_optimize}};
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
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    print_option_keys();
    return 0;
  }
  if (a.positional.size() != 1)
    throw CliError("generate: expected one surface file, got " +
                       std::to_string(a.positional.size()) + " (see --help)",
                   2);
  const std::string surface = a.positional[0];
  const std::string out = a.get("-o", a.get("--output"));
  if (out.empty()) throw CliError("generate: missing -o OUT", 2);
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
  if (a.has("--size"))
    check(tetmesh_sizing_create_uniform(parse_number("--size", a.get("--size")), options.get(),
                                        &raw_sizing));
  else if (a.has("--sizing"))
    check(tetmesh_sizing_create_vdb(a.get("--sizing").c_str(), options.get(), &raw_sizing));
  else
    check(tetmesh_sizing_create_surface_file(surface.c_str(), options.get(), &raw_sizing));
  Sizing sizing(raw_sizing);

  const std::string tags = a.get("--tags");
  Generated g = generate_file(surface, a.has("--tags") ? tags.c_str() : nullptr, sizing.get(),
                              options.get(), a.has("--quiet"));
  // The CLI speaks 1-based node ids, like the files it writes.
  check(tetmesh_set_index_base(g.mesh.get(), 1));
  const tetmesh_quality_stats s = quality(g.mesh.get());
  std::printf("%s\n", tetmesh_cli::quality_table(s, "generated " + surface).c_str());
  std::printf("%s", generate_report_text(g.report, surface_bound(g.mesh.get())).c_str());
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

std::string ratio_line(const char* label, const tetmesh_ratio_stats& s) {
  char line[256];
  std::snprintf(line, sizeof line,
                "%-7s %lld edges, L = |e|/h: min %.3f  q10 %.3f  median %.3f  q90 %.3f  max %.3f,"
                " within [1/sqrt2, sqrt2]: %.3f",
                label, static_cast<long long>(s.edges), s.min, s.q10, s.median, s.q90, s.max,
                s.within);
  return line;
}

extern "C" int print_adapt_progress(const tetmesh_progress* p, void* user_data) {
  if (!*static_cast<bool*>(user_data))
    std::fprintf(stderr, "pass %d/%d  splits + collapses %lld  %.1f s\n", p->cycle, p->cycles,
                 static_cast<long long>(p->flips), p->seconds);
  return g_interrupted ? 1 : 0;
}

int cmd_adapt(int argc, char** argv) {
  const Args a = parse("adapt", argc, argv, 2,
                       {{"-o", true},
                        {"--output", true},
                        {"--size", true},
                        {"--sizing", true},
                        {"--nodal-size", true},
                        {"--hgrad", true},
                        {"--hmin", true},
                        {"--hmax", true},
                        {"--hausd", true},
                        {"--passes", true},
                        {"--quiet", false},
                        {"--help", false},
                        {"-h", false}});
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a.positional.size() != 1)
    throw CliError("adapt: expected one input mesh, got " + std::to_string(a.positional.size()) +
                       " (see --help)",
                   2);
  const std::string out = a.get("-o", a.get("--output"));
  if (out.empty()) throw CliError("adapt: missing -o OUT", 2);
  const int sources = a.has("--size") + a.has("--sizing") + a.has("--nodal-size");
  if (sources != 1)
    throw CliError("adapt: give exactly one of --size H, --sizing FILE.vdb, --nodal-size FILE.sol",
                   2);

  tetmesh_options_t* raw_options = nullptr;
  check(tetmesh_options_create(&raw_options));
  Options options(raw_options);
  for (const char* key : {"hgrad", "hmin", "hmax", "hausd"}) {
    const std::string flag = std::string("--") + key;
    if (a.has(flag)) set_option(options.get(), key, flag, a.get(flag));
  }
  if (a.has("--passes")) set_option(options.get(), "adapt_passes", "--passes", a.get("--passes"));

  Mesh mesh = read_mesh(a.positional[0]);
  tetmesh_sizing_t* raw_sizing = nullptr;
  if (a.has("--size"))
    check(tetmesh_sizing_create_uniform(parse_number("--size", a.get("--size")), options.get(),
                                        &raw_sizing));
  else if (a.has("--sizing"))
    check(tetmesh_sizing_create_vdb(a.get("--sizing").c_str(), options.get(), &raw_sizing));
  else
    check(tetmesh_sizing_create_nodal_sol(mesh.get(), a.get("--nodal-size").c_str(), options.get(),
                                          &raw_sizing));
  Sizing sizing(raw_sizing);

  bool quiet = a.has("--quiet");
  tetmesh_adapt_report r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  g_interrupted = 0;
  void (*previous)(int) = std::signal(SIGINT, on_sigint);
  tetmesh_t* raw_out = nullptr;
  const tetmesh_status status = tetmesh_adapt(mesh.get(), sizing.get(), options.get(), &r,
                                              print_adapt_progress, &quiet, &raw_out);
  std::signal(SIGINT, previous == SIG_ERR ? SIG_DFL : previous);
  if (status != TETMESH_CANCELLED) check(status);
  Mesh adapted(raw_out);
  write_mesh(adapted.get(), out);
  static const char* const kStops[] = {"converged", "stalled", "pass limit", "cancelled"};
  const char* stop = r.stop_reason >= 0 && r.stop_reason < 4 ? kStops[r.stop_reason] : "?";
  std::printf("%s\n%s\n", ratio_line("before", r.before).c_str(),
              ratio_line("after", r.after).c_str());
  std::printf(
      "tets %lld -> %lld, nodes %lld -> %lld; splits %lld (boundary %lld), collapses %lld "
      "(boundary %lld), flips %lld\nmax WCN %.3f -> %.3f; %d passes, %s; hausd %g; %.2f s\n"
      "wrote %s\n",
      static_cast<long long>(r.tets_before), static_cast<long long>(r.tets_after),
      static_cast<long long>(r.nodes_before), static_cast<long long>(r.nodes_after),
      static_cast<long long>(r.splits), static_cast<long long>(r.boundary_splits),
      static_cast<long long>(r.collapses), static_cast<long long>(r.boundary_collapses),
      static_cast<long long>(r.flips), r.max_wcn_before, r.max_wcn_after, r.passes, stop, r.hausd,
      r.seconds, out.c_str());
  return status == TETMESH_CANCELLED ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      std::fputs(kUsage, stderr);
      return 2;
    }
    const std::string command = argv[1];
    if (command == "--help" || command == "-h" || command == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (command == "version" || command == "--version") {
      const int v = tetmesh_version();
      std::printf("tetmesh %d.%d.%d\n", v / 10000, v / 100 % 100, v % 100);
      return 0;
    }
    if (command == "optimize") return cmd_optimize(argc, argv);
    if (command == "adapt") return cmd_adapt(argc, argv);
    if (command == "stats") return cmd_stats(argc, argv);
    if (command == "convert") return cmd_convert(argc, argv);
    if (command == "demo") return cmd_demo(argc, argv);
    if (command == "generate") return cmd_generate(argc, argv);
    throw CliError("unknown command '" + command + "' (see tetmesh --help)", 2);
  } catch (const CliError& e) {
    std::fprintf(stderr, "tetmesh: %s\n", e.what());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tetmesh: %s\n", e.what());
    return 1;
  }
}
