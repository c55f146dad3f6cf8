// VTK XML UnstructuredGrid (.vtu) writer. Arrays are inline ASCII; a Float64 array holding a
// value that VTK's ASCII parser (istream >> double) rejects -- inf, nan, subnormals -- is
// written inline as base64 binary instead, which carries any double exactly.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "io/io_internal.hpp"
#include "io/mesh_io.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace {

bool ascii_safe(double v) { return v == 0 || (std::isfinite(v) && std::fabs(v) >= DBL_MIN); }

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        // Control bytes are not allowed in XML 1.0 attribute values.
        out.push_back(static_cast<unsigned char>(c) < 32 ? '_' : c);
    }
  }
  return out;
}

void put_base64(detail::TextWriter& w, const std::vector<unsigned char>& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint32_t{bytes[i]} << 16) | (uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const uint32_t v = (uint32_t{bytes[i]} << 16) | (two ? uint32_t{bytes[i + 1]} << 8 : 0);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(two ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  w.put(out);
}

// Float64 array with `components` values per tuple.
void put_float64_array(detail::TextWriter& w, const std::string& name_attr, int components,
                       const std::vector<double>& values) {
  bool ascii = true;
  for (const double v : values) ascii = ascii && ascii_safe(v);
  w.put("        <DataArray type=\"Float64\"").put(name_attr);
  if (components > 1) w.put(" NumberOfComponents=\"").put_int(components).put('"');
  if (ascii) {
    w.put(" format=\"ascii\">\n");
    for (size_t i = 0; i < values.size(); ++i) {
      w.put_double(values[i]).put(
          (i + 1) % static_cast<size_t>(components == 1 ? 6 : components) ? ' ' : '\n');
    }
  } else {
    // Uncompressed inline binary: base64 of a UInt64 byte count followed by the raw data.
    w.put(" format=\"binary\">\n");
    const uint64_t nbytes = values.size() * sizeof(double);
    std::vector<unsigned char> bytes(sizeof nbytes + nbytes);
    std::memcpy(bytes.data(), &nbytes, sizeof nbytes);
    if (nbytes) std::memcpy(bytes.data() + sizeof nbytes, values.data(), nbytes);
    put_base64(w, bytes);
  }
  w.put("\n        </DataArray>\n");
}

template <typename T>
void put_int_array(detail::TextWriter& w, const char* type, const char* name, const T& values,
                   size_t per_line) {
  w.put("        <DataArray type=\"").put(type).put("\" Name=\"").put(name);
  w.put("\" format=\"ascii\">\n");
  for (size_t i = 0; i < values.size(); ++i) {
    w.put_int(values[i]).put((i + 1) % per_line ? ' ' : '\n');
  }
  w.put("\n        </DataArray>\n");
}

bool little_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

using Fields = std::vector<std::pair<std::string, std::vector<double>>>;

void write_vtu_unguarded(const std::string& path, const MeshData& mesh, const Fields& cell_fields) {
  detail::check_writable(path, mesh);
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4;
  std::set<std::string> names = {"region"};
  for (const auto& [name, values] : cell_fields) {
    if (values.size() != nt) {
      throw Error(Status::kInvalidArgument, "cannot write '" + path + "': cell field '" + name +
                                                "' has " + std::to_string(values.size()) +
                                                " values for " + std::to_string(nt) + " tets");
    }
    if (name.empty() || !names.insert(name).second) {
      throw Error(Status::kInvalidArgument, "cannot write '" + path + "': cell field name '" +
                                                name + "' is empty or used twice");
    }
  }

  detail::TextWriter w;
  w.reserve(nv * 60 + nt * (48 + 24 * cell_fields.size()) + 1024);
  w.put(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"");
  w.put(little_endian() ? "LittleEndian" : "BigEndian").put("\" header_type=\"UInt64\">\n");
  w.put("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"").put_int(nv);
  w.put("\" NumberOfCells=\"").put_int(nt).put("\">\n");
  w.put("      <Points>\n");
  put_float64_array(w, " Name=\"Points\"", 3, mesh.xyz);
  w.put("      </Points>\n      <Cells>\n");
  put_int_array(w, "Int32", "connectivity", mesh.tets, 4);
  std::vector<int64_t> offsets(nt);
  for (size_t i = 0; i < nt; ++i) offsets[i] = 4 * static_cast<int64_t>(i + 1);
  put_int_array(w, "Int64", "offsets", offsets, 8);
  const std::vector<int> types(nt, 10);  // VTK_TETRA
  put_int_array(w, "UInt8", "types", types, 16);
  w.put("      </Cells>\n      <CellData Scalars=\"region\">\n");
  if (mesh.tet_refs.empty()) {
    put_int_array(w, "Int32", "region", std::vector<int32_t>(nt, 0), 16);
  } else {
    put_int_array(w, "Int32", "region", mesh.tet_refs, 16);
  }
  for (const auto& [name, values] : cell_fields) {
    put_float64_array(w, " Name=\"" + xml_escape(name) + "\"", 1, values);
  }
  w.put("      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  detail::write_file(path, w.str());
}

}  // namespace

void write_vtu(const std::string& path, const MeshData& mesh, const Fields& cell_fields) {
  detail::out_of_memory_as_error(path, [&] { write_vtu_unguarded(path, mesh, cell_fields); });
}

}  // namespace tetmesh::io
