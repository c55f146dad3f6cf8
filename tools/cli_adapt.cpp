// `tetmesh adapt`: refine/coarsen a mesh toward a sizing field.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_commands.hpp"
#include "sol_file.hpp"
#include "vtu_fields.hpp"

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

// MMG's convention: the fields of out.mesh are in out.sol.
std::string sol_path_of(const std::string& mesh_path) {
  return std::filesystem::path(mesh_path).replace_extension(".sol").string();
}

// Every field of `fields` (on the nodes of `from`) onto the nodes of `to`, linearly.
SolFile transfer_fields(const tetmesh_t* from, const tetmesh_t* to, const SolFile& fields,
                        int64_t* n_outside) {
  int64_t nnodes = 0, ntets = 0;
  check(tetmesh_get_sizes(to, &nnodes, &ntets));
  SolFile moved;
  moved.vertices = nnodes;
  moved.types = fields.types;
  const int nc = fields.components();
  moved.values.resize(static_cast<size_t>(nnodes * nc));
  check(tetmesh_transfer_nodal(from, to, nc, static_cast<int64_t>(fields.values.size()),
                               fields.values.data(), static_cast<int64_t>(moved.values.size()),
                               moved.values.data(), n_outside));
  return moved;
}

// The adapted mesh for ParaView: per tet the max and min edge-length ratio L = |e| / h(mid)
// of its edges (a VTU of tets has no edge cells) and the WCN; per node the sizing field and
// the transferred fields, one scalar array a component ("field1", "field2_x", ...).
void write_adapted_vtu(const tetmesh_t* mesh, const tetmesh_sizing_t* sizing, const SolFile& fields,
                       const std::string& path) {
  int64_t nnodes = 0, ntets = 0;
  check(tetmesh_get_sizes(mesh, &nnodes, &ntets));
  std::vector<double> xyz(static_cast<size_t>(3 * nnodes));
  std::vector<int32_t> tets(static_cast<size_t>(4 * ntets));
  check(tetmesh_get_nodes(mesh, nnodes, xyz.data()));
  check(tetmesh_get_tets(mesh, ntets, tets.data(), nullptr));
  int base = 0;
  check(tetmesh_get_index_base(mesh, &base));
  for (int32_t& v : tets) v -= base;
  static const int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::vector<double> mid(static_cast<size_t>(18 * ntets)), len(static_cast<size_t>(6 * ntets));
  for (int64_t t = 0; t < ntets; ++t)
    for (int e = 0; e < 6; ++e) {
      const double* p =
          &xyz[static_cast<size_t>(3 * tets[static_cast<size_t>(4 * t + kEdges[e][0])])];
      const double* q =
          &xyz[static_cast<size_t>(3 * tets[static_cast<size_t>(4 * t + kEdges[e][1])])];
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        mid[static_cast<size_t>(18 * t + 3 * e + k)] = 0.5 * (p[k] + q[k]);
        d2 += (q[k] - p[k]) * (q[k] - p[k]);
      }
      len[static_cast<size_t>(6 * t + e)] = std::sqrt(d2);
    }
  std::vector<double> h(static_cast<size_t>(6 * ntets));
  check(tetmesh_sizing_evaluate(sizing, 6 * ntets, mid.data(), h.data()));
  std::vector<double> lmax(static_cast<size_t>(ntets)), lmin(static_cast<size_t>(ntets));
  for (size_t t = 0; t < lmax.size(); ++t) {
    lmax[t] = 0;
    lmin[t] = HUGE_VAL;
    for (size_t e = 0; e < 6; ++e) {
      const double l = len[6 * t + e] / h[6 * t + e];
      lmax[t] = std::max(lmax[t], l);
      lmin[t] = std::min(lmin[t], l);
    }
  }
  NamedValues cells, points;
  cells.emplace_back("L_max", std::move(lmax));
  cells.emplace_back("L_min", std::move(lmin));
  std::vector<double> wcn(static_cast<size_t>(ntets));
  check(tetmesh_tet_measure(mesh, TETMESH_MEASURE_WCN, ntets, wcn.data()));
  cells.emplace_back("wcn", std::move(wcn));
  std::vector<double> size(static_cast<size_t>(nnodes));
  check(tetmesh_sizing_evaluate(sizing, nnodes, xyz.data(), size.data()));
  points.emplace_back("size", std::move(size));
  const int nc = fields.components();
  int offset = 0;
  for (size_t f = 0; f < fields.types.size(); ++f) {
    const int comps = fields.types[f] == 1 ? 1 : fields.types[f] == 2 ? 3 : 6;
    for (int c = 0; c < comps; ++c) {
      std::string name = "field" + std::to_string(f + 1);
      if (comps > 1) name += "_" + std::to_string(c + 1);
      std::vector<double> v(static_cast<size_t>(nnodes));
      for (int64_t i = 0; i < nnodes; ++i)
        v[static_cast<size_t>(i)] = fields.values[static_cast<size_t>(i * nc + offset + c)];
      points.emplace_back(name, std::move(v));
    }
    offset += comps;
  }
  if (!write_vtu_with_fields(path, xyz, tets, cells, points))
    throw CliError("cannot write '" + path + "': " + std::strerror(errno));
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
                        {"--fields", true},
                        {"--vtu", true},
                        {"--quiet", false},
                        {"--help", false},
                        {"-h", false}});
  if (print_help_if_asked(a, false)) return 0;
  single_positional(a, "adapt", "input mesh");
  const std::string out = output_path(a, "adapt");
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
  // The fields are read and checked against the input before the (long) adaptation.
  SolFile fields;
  if (a.has("--fields")) {
    fields = read_sol_file(a.get("--fields"));
    int64_t nnodes = 0, ntets = 0;
    check(tetmesh_get_sizes(mesh.get(), &nnodes, &ntets));
    if (fields.vertices != nnodes)
      throw CliError("adapt: field file '" + a.get("--fields") + "' has " +
                     std::to_string(fields.vertices) + " vertices, the mesh '" + a.positional[0] +
                     "' has " + std::to_string(nnodes) + " nodes");
  }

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
  SolFile moved;
  int64_t n_outside = 0;
  if (a.has("--fields")) {
    moved = transfer_fields(mesh.get(), adapted.get(), fields, &n_outside);
    write_sol_file(sol_path_of(out), moved);
  }
  if (a.has("--vtu")) write_adapted_vtu(adapted.get(), sizing.get(), moved, a.get("--vtu"));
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
  if (a.has("--fields"))
    std::printf("wrote %s (%d fields transferred, %lld nodes outside the input clamped)\n",
                sol_path_of(out).c_str(), static_cast<int>(moved.types.size()),
                static_cast<long long>(n_outside));
  if (a.has("--vtu")) std::printf("wrote %s\n", a.get("--vtu").c_str());
  return status == TETMESH_CANCELLED ? 130 : 0;
}

}  // namespace tetmesh_cli
