// The `tetmesh` command-line tool. Built on the public C API only (tetmesh.h), so whatever a
// CLI user can do a solver linking libtetmesh.so can do too. All formatting lives in the
// tools/ files: one cli_<command>.cpp a command, shared helpers in cli_common.cpp.
#if defined(__GLIBC__) || defined(__linux__)
#include <malloc.h>
#endif

#include <cstdio>
#include <exception>
#include <string>

#include "cli_commands.hpp"
#include "tetmesh.h"

using namespace tetmesh_cli;

int main(int argc, char** argv) {
#ifdef M_MMAP_THRESHOLD
  // Blocks of 1 MiB and more (the per-tet arrays) come from mmap and go back to the system
  // when freed. glibc otherwise raises this threshold after the first such free (up to
  // 32 MiB) and keeps later freed arrays in its heap: the optimizer on 1M tets peaked at
  // 212 B/tet that way, 191 with the fixed threshold.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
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
