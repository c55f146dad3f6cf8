// `tetmesh adapt`: refine/coarsen a mesh toward a sizing field.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli_commands.hpp"

namespace tetmesh_cli {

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

}  // namespace tetmesh_cli
