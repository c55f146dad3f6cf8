// Shared pieces of the `tetmesh` CLI commands: errors, handle wrappers, command-line parsing,
// the help text and the option-set helpers. Built on the public C API only (tetmesh.h).
#pragma once

#include <csignal>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tetmesh.h"

namespace tetmesh_cli {

// A failure to report on stderr with exit code `code` (1: runtime error, 2: usage error).
struct CliError : std::runtime_error {
  CliError(const std::string& message, int exit_code = 1)
      : std::runtime_error(message), code(exit_code) {}
  int code;
};

// Throws the library's message when a call fails; partial success (> 0) is fine.
tetmesh_status check(tetmesh_status status);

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

Mesh read_mesh(const std::string& path);
void write_mesh(const tetmesh_t* mesh, const std::string& path);
tetmesh_quality_stats quality(const tetmesh_t* mesh);
std::vector<double> wcn_values(const tetmesh_t* mesh);
void write_file(const std::string& path, const std::string& text);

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
           const std::map<std::string, bool>& flags);
double parse_number(const std::string& flag, const std::string& text);
// -h / --help: prints the usage (and the option keys if asked) and returns true.
bool print_help_if_asked(const Args& a, bool with_option_keys);
// The command's one positional argument (`what`: "input mesh"), or a usage error.
const std::string& single_positional(const Args& a, const std::string& command,
                                     const std::string& what);
// -o / --output, or a usage error.
std::string output_path(const Args& a, const std::string& command);
// 1-based node ids separated by whitespace.
std::vector<int32_t> read_fixed_file(const std::string& path);

// ---- Ctrl-C: the commands stop the library at a safe point and still write the result ----

extern volatile std::sig_atomic_t g_interrupted;
extern "C" void on_sigint(int);

// ---- help text and option sets ----

extern const char* const kUsage;
const char* const kGrey = "#808080";
const char* const kBlue = "#1f5fbf";

void print_option_keys();
void set_option(tetmesh_options_t* options, const std::string& key, const std::string& flag,
                const std::string& text);
// Every --set KEY=VALUE of the command line, in order.
void apply_set_flags(tetmesh_options_t* options, const Args& a);

}  // namespace tetmesh_cli
