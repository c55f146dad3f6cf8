// Medit .sol reader and writer of the CLI (see sol_file.hpp).
#include "sol_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "cli_common.hpp"

namespace tetmesh_cli {

namespace {

int type_components(int type) { return type == 1 ? 1 : type == 2 ? 3 : type == 3 ? 6 : 0; }

// Whitespace-separated tokens with their line numbers; '#' starts a comment.
class Tokens {
 public:
  Tokens(const std::string& path, std::istream& in) : path_(path), in_(in) {}
  bool next(std::string& token) {
    while (!(words_ >> token)) {
      std::string text;
      if (!std::getline(in_, text)) return false;
      ++line_;
      const size_t hash = text.find('#');
      if (hash != std::string::npos) text.resize(hash);
      words_.clear();
      words_.str(text);
    }
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw CliError("'" + path_ + "' line " + std::to_string(line_) + ": " + what);
  }
  std::string need(const char* what) {
    std::string t;
    if (!next(t)) fail(std::string("end of file, expected ") + what);
    return t;
  }
  long long integer(const char* what) {
    const std::string t = need(what);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE)
      fail(std::string(what) + ": '" + t + "' is not an integer");
    return v;
  }
  double real(const char* what) {
    const std::string t = need(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (*end != '\0' || !std::isfinite(v))
      fail(std::string(what) + ": '" + t + "' is not a finite number");
    return v;
  }

 private:
  std::string path_;
  std::istream& in_;
  std::istringstream words_;
  long long line_ = 0;
};

bool same(const std::string& a, const char* b) { return strcasecmp(a.c_str(), b) == 0; }

}  // namespace

int SolFile::components() const {
  int n = 0;
  for (int t : types) n += type_components(t);
  return n;
}

SolFile read_sol_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CliError("cannot open field file '" + path + "': " + std::strerror(errno));
  Tokens tok(path, in);
  SolFile sol;
  bool seen = false;
  std::string t;
  while (tok.next(t)) {
    if (same(t, "End")) break;
    if (same(t, "MeshVersionFormatted")) {
      tok.integer("MeshVersionFormatted");
    } else if (same(t, "Dimension")) {
      if (tok.integer("Dimension") != 3) tok.fail("only Dimension 3 is supported");
    } else if (same(t, "SolAtVertices")) {
      if (seen) tok.fail("a second SolAtVertices section");
      seen = true;
      sol.vertices = tok.integer("SolAtVertices count");
      if (sol.vertices < 0) tok.fail("negative SolAtVertices count");
      const long long nfields = tok.integer("number of fields");
      if (nfields < 1 || nfields > 64) tok.fail("number of fields not in [1, 64]");
      for (long long f = 0; f < nfields; ++f) {
        const long long type = tok.integer("field type");
        if (type_components(static_cast<int>(type)) == 0)
          tok.fail("field type " + std::to_string(type) + " is not 1, 2 or 3");
        sol.types.push_back(static_cast<int>(type));
      }
      const size_t n = static_cast<size_t>(sol.vertices) * static_cast<size_t>(sol.components());
      sol.values.resize(n);
      for (size_t i = 0; i < n; ++i) sol.values[i] = tok.real("field value");
    } else {
      tok.fail("unexpected keyword '" + t + "' (only SolAtVertices fields are read)");
    }
  }
  if (!seen) throw CliError("field file '" + path + "' has no SolAtVertices section");
  return sol;
}

void write_sol_file(const std::string& path, const SolFile& sol) {
  std::ofstream out(path);
  if (!out) throw CliError("cannot write '" + path + "': " + std::strerror(errno));
  out << "MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n"
      << sol.vertices << "\n"
      << sol.types.size();
  for (int t : sol.types) out << " " << t;
  out << "\n";
  const int nc = sol.components();
  char buf[32];
  for (int64_t v = 0; v < sol.vertices; ++v) {
    for (int c = 0; c < nc; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", sol.values[static_cast<size_t>(v * nc + c)]);
      out << (c ? " " : "") << buf;
    }
    out << "\n";
  }
  out << "\nEnd\n";
  if (!out.flush()) throw CliError("cannot write '" + path + "': " + std::strerror(errno));
}

}  // namespace tetmesh_cli
