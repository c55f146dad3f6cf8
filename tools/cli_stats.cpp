// `tetmesh stats` and `tetmesh convert`: look at a mesh, change its format.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_commands.hpp"
#include "histogram_svg.hpp"
#include "table.hpp"

namespace tetmesh_cli {

int cmd_stats(int argc, char** argv) {
  const Args a = parse("stats", argc, argv, 2,
                       {{"--json", false},
                        {"--histogram", true},
                        {"--vtu", true},
                        {"--help", false},
                        {"-h", false}});
  if (print_help_if_asked(a, false)) return 0;
  single_positional(a, "stats", "mesh");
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

}  // namespace tetmesh_cli
