// The commands of the `tetmesh` CLI, one file each (cli_<command>.cpp), and the pieces one
// command borrows from another (the demo runs optimize and generate).
#pragma once

#include <string>

#include "cli_common.hpp"

namespace tetmesh_cli {

int cmd_optimize(int argc, char** argv);
int cmd_stats(int argc, char** argv);
int cmd_convert(int argc, char** argv);
int cmd_generate(int argc, char** argv);
int cmd_demo(int argc, char** argv);
int cmd_adapt(int argc, char** argv);

struct RunResult {
  tetmesh_status status;
  tetmesh_report report;
};

// tetmesh_optimize with progress on stderr (unless quiet) and Ctrl-C as a cancel.
RunResult run_optimize(tetmesh_t* mesh, const tetmesh_options_t* options, bool quiet);

struct Generated {
  Mesh mesh;
  tetmesh_generate_report report;
};

// tetmesh_generate_file with a progress bar on stderr (unless quiet) and Ctrl-C as a cancel.
Generated generate_file(const std::string& surface, const char* tags,
                        const tetmesh_sizing_t* sizing, const tetmesh_options_t* options,
                        bool quiet);
// The surface's WCN bound, from the generated mesh: its boundary is the input surface.
double surface_bound(const tetmesh_t* mesh);

}  // namespace tetmesh_cli
