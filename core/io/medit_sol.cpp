// Medit / MMG .sol (ASCII GMF) nodal fields: MeshVersionFormatted, Dimension 3,
// SolAtVertices with a count, the number of fields and their types (1 scalar, 2 vector,
// 3 symmetric tensor), then per vertex the values of every field in turn.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.hpp"
#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {

int sol_components(SolType type) {
  switch (type) {
    case SolType::kScalar:
      return 1;
    case SolType::kVector:
      return 3;
    case SolType::kSymmetricTensor:
      return 6;
  }
  return 0;
}

namespace {

using detail::iequals;
using detail::quote;

SolData parse_sol_unguarded(const std::string& path, std::string_view text) {
  detail::TextReader r(path, text);
  std::string_view tok = r.token();
  if (!iequals(tok, "MeshVersionFormatted")) {
    r.fail("expected MeshVersionFormatted, got " + quote(tok) + " (not a Medit .sol file?)");
  }
  const int64_t version = r.read_int("MeshVersionFormatted");
  if (version < 1 || version > 4) {
    r.fail("MeshVersionFormatted " + std::to_string(version) + " not supported (1 to 4)");
  }
  SolData sol;
  bool seen = false;
  while (!(tok = r.token()).empty()) {
    if (iequals(tok, "End")) break;
    if (iequals(tok, "Dimension")) {
      const int64_t dim = r.read_int("Dimension");
      if (dim != 3) r.fail("Dimension " + std::to_string(dim) + " not supported (only 3)");
    } else if (iequals(tok, "SolAtVertices")) {
      if (seen) r.fail("duplicate SolAtVertices section");
      seen = true;
      const int64_t count = r.read_int("SolAtVertices");
      const int64_t count_line = r.line();
      const int64_t nfields = r.read_int("SolAtVertices: number of fields");
      if (nfields < 1 || nfields > 64) {
        r.fail("SolAtVertices: number of fields " + std::to_string(nfields) + " not in [1, 64]");
      }
      int per_vertex = 0;
      for (int64_t f = 0; f < nfields; ++f) {
        const int64_t type = r.read_int("SolAtVertices: field type");
        if (type < 1 || type > 3) {
          r.fail("SolAtVertices: field type " + std::to_string(type) +
                 " not supported (1 scalar, 2 vector, 3 symmetric tensor)");
        }
        SolField field;
        field.type = static_cast<SolType>(type);
        per_vertex += sol_components(field.type);
        sol.fields.push_back(std::move(field));
      }
      const int32_t n = r.check_count(count, per_vertex, "SolAtVertices", count_line);
      for (SolField& field : sol.fields) {
        field.values.resize(static_cast<size_t>(n) * sol_components(field.type));
      }
      for (int32_t i = 0; i < n; ++i) {
        for (SolField& field : sol.fields) {
          const int c = sol_components(field.type);
          for (int k = 0; k < c; ++k) {
            field.values[static_cast<size_t>(i) * c + k] = r.read_double("SolAtVertices");
          }
        }
      }
      sol.num_vertices = n;
    } else if (iequals(tok, "SolAtTetrahedra") || iequals(tok, "SolAtTriangles")) {
      r.fail(std::string(tok) + " not supported (only SolAtVertices)");
    } else {
      r.fail("unexpected " + quote(tok) + " (expected Dimension, SolAtVertices or End)");
    }
  }
  if (!seen) detail::io_fail(path + ": no SolAtVertices section");
  return sol;
}

[[noreturn]] void invalid(const std::string& path, const std::string& what) {
  throw Error(Status::kInvalidArgument, "cannot write '" + path + "': " + what);
}

}  // namespace

SolData detail::parse_sol(const std::string& path, std::string_view text) {
  return out_of_memory_as_error(path, [&] { return parse_sol_unguarded(path, text); });
}

SolData read_sol(const std::string& path) {
  return detail::out_of_memory_as_error(
      path, [&] { return detail::parse_sol(path, detail::read_file(path)); });
}

void write_sol(const std::string& path, const SolData& sol) {
  detail::out_of_memory_as_error(path, [&] {
    if (sol.num_vertices < 0 || sol.num_vertices > INT32_MAX) {
      invalid(path, "num_vertices " + std::to_string(sol.num_vertices) + " out of range");
    }
    if (sol.fields.empty()) invalid(path, "no fields");
    const size_t nv = static_cast<size_t>(sol.num_vertices);
    for (size_t f = 0; f < sol.fields.size(); ++f) {
      const int c = sol_components(sol.fields[f].type);
      if (c == 0) invalid(path, "field " + std::to_string(f) + " has an unknown type");
      if (sol.fields[f].values.size() != nv * c) {
        invalid(path, "field " + std::to_string(f) + " has " +
                          std::to_string(sol.fields[f].values.size()) + " values, expected " +
                          std::to_string(nv * c));
      }
      for (const double v : sol.fields[f].values) {
        if (!std::isfinite(v))
          invalid(path, "field " + std::to_string(f) + " has a non-finite value");
      }
    }
    detail::TextWriter w;
    w.reserve(nv * sol.fields.size() * 48 + 128);
    w.put("MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n").put_int(sol.num_vertices);
    w.put('\n').put_int(static_cast<int64_t>(sol.fields.size()));
    for (const SolField& field : sol.fields) w.put(' ').put_int(static_cast<int>(field.type));
    w.put('\n');
    for (size_t i = 0; i < nv; ++i) {
      bool first = true;
      for (const SolField& field : sol.fields) {
        const int c = sol_components(field.type);
        for (int k = 0; k < c; ++k) {
          if (!first) w.put(' ');
          first = false;
          w.put_double(field.values[i * c + k]);
        }
      }
      w.put('\n');
    }
    w.put("\nEnd\n");
    detail::write_file(path, w.str());
  });
}

}  // namespace tetmesh::io
