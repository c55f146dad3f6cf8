// The `tetmesh` command-line tool. Built on the public C API only (tetmesh.h), so whatever a
// CLI user can do a solver linking libtetmesh.so can do too. All formatting lives here.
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

struct MeshDeleter {
  void operator()(tetmesh_t* m) const { tetmesh_destroy(m); }
};
struct OptionsDeleter {
  void operator()(tetmesh_options_t* o) const { tetmesh_options_destroy(o); }
};
using Mesh = std::unique_ptr<tetmesh_t, MeshDeleter>;
using Options = std::unique_ptr<tetmesh_options_t, OptionsDeleter>;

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
  std::map<std::string, std::string> values;  // flag -> value ("" for switches), the last one
  std::vector<std::string> sets;              // every --set KEY=VALUE, in order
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
        if (a == "--set") args.sets.push_back(args.values[a]);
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
    "  stats MESH [--json] [--histogram FILE.svg] [--vtu FILE.vtu]\n"
    "                                 quality table of a mesh\n"
    "  convert IN OUT                 convert between .mesh, .meshb, .node/.ele, .vtu, .msh,\n"
    "                                 .su2, .ugrid/.b8.ugrid/.lb8.ugrid, .cgns\n"
    "  demo [--out DIR] [--surface FILE] [--quiet]\n"
    "                                 TetGen mesh of the bunny, optimized, with plots\n"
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
    "(defaults and bounds of every option: tetmesh optimize --help)\n";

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
  for (const std::string& kv : a.sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos) throw CliError("option '--set': expected KEY=VALUE", 2);
    set_option(options.get(), kv.substr(0, eq), "--set", kv.substr(eq + 1));
  }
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

  const std::string base = (std::filesystem::path(dir) / "bunny").string();
  write_mesh(mesh.get(), base + ".mesh");
  write_mesh(mesh.get(), base + ".vtu");
  write_file(base + "_wcn.svg",
             tetmesh_cli::histogram_svg(
                 {{"TetGen", kGrey, wcn_before}, {"optimized", kBlue, wcn_values(mesh.get())}},
                 "Bunny: WCN relative frequency"));
  std::printf("wrote %s.mesh, %s.vtu, %s_wcn.svg\n", base.c_str(), base.c_str(), base.c_str());
  return run.status == TETMESH_CANCELLED ? 130 : 0;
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
    if (command == "stats") return cmd_stats(argc, argv);
    if (command == "convert") return cmd_convert(argc, argv);
    if (command == "demo") return cmd_demo(argc, argv);
    throw CliError("unknown command '" + command + "' (see tetmesh --help)", 2);
  } catch (const CliError& e) {
    std::fprintf(stderr, "tetmesh: %s\n", e.what());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tetmesh: %s\n", e.what());
    return 1;
  }
}
