// Shared pieces of the `tetmesh` CLI commands (see cli_common.hpp).
#include "cli_common.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "histogram_svg.hpp"

namespace tetmesh_cli {

tetmesh_status check(tetmesh_status status) {
  if (status < 0) {
    const char* message = tetmesh_last_error();
    throw CliError(message && *message ? message : tetmesh_status_string(status));
  }
  return status;
}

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

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

const char* const kUsage =
    "usage: tetmesh <command> [options]\n"
    "\n"
    "commands:\n"
    "  optimize IN -o OUT [options]   improve a tet mesh (flips + node smoothing)\n"
    "  adapt IN -o OUT (--size H | --sizing FILE.vdb | --nodal-size FILE.sol)\n"
    "        [--hgrad G] [--hmin H] [--hmax H] [--hausd D] [--passes N] [--fields FILE.sol]\n"
    "        [--vtu FILE.vtu] [--quiet]\n"
    "                                 refine/coarsen toward edge lengths |e| / h in\n"
    "                                 [1/sqrt2, sqrt2], then optimize; --fields moves the\n"
    "                                 nodal fields of a .sol onto OUT (written as OUT's .sol),\n"
    "                                 --vtu shows L per tet (max/min of its edges) and them\n"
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

bool print_help_if_asked(const Args& a, bool with_option_keys) {
  if (!a.has("--help") && !a.has("-h")) return false;
  std::fputs(kUsage, stdout);
  if (with_option_keys) print_option_keys();
  return true;
}

const std::string& single_positional(const Args& a, const std::string& command,
                                     const std::string& what) {
  if (a.positional.size() != 1)
    throw CliError(command + ": expected one " + what + ", got " +
                       std::to_string(a.positional.size()) + " (see --help)",
                   2);
  return a.positional[0];
}

std::string output_path(const Args& a, const std::string& command) {
  const std::string out = a.get("-o", a.get("--output"));
  if (out.empty()) throw CliError(command + ": missing -o OUT", 2);
  return out;
}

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

}  // namespace tetmesh_cli
