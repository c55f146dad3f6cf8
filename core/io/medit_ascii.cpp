// Medit .mesh (ASCII) reader and writer. The reader is token based (keywords and numbers may
// be split across lines arbitrarily) and keeps line numbers for its messages.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io::detail {
namespace {

// Blocks we skip whose size is known: a count, then `numbers` numbers per item (libMeshb
// keyword table, dimension 3).
struct SkippableKeyword {
  const char* name;
  int numbers;
};
constexpr SkippableKeyword kSkippable[] = {
    {"Edges", 3},
    {"Quadrilaterals", 5},
    {"Prisms", 7},
    {"Hexahedra", 9},
    {"Pyramids", 6},
    {"Corners", 1},
    {"Ridges", 1},
    {"RequiredEdges", 1},
    {"RequiredTriangles", 1},
    {"RequiredQuadrilaterals", 1},
    {"TangentAtEdgeVertices", 3},
    {"NormalAtVertices", 2},
    {"NormalAtTriangleVertices", 3},
    {"NormalAtQuadrilateralVertices", 4},
    {"Normals", 3},
    {"Tangents", 3},
    {"TangentAtVertices", 2},
    {"EdgesP2", 4},
    {"TrianglesP2", 7},
    {"QuadrilateralsQ2", 10},
    {"TetrahedraP2", 11},
    {"HexahedraQ2", 28},
    {"SubDomainFromGeom", 3},
    {"VerticesOnGeometricVertices", 2},
    {"EdgesOnGeometricEdges", 2},
    {"TrianglesOnGeometricTriangles", 2},
};

bool looks_numeric(std::string_view t) {
  if (t.empty()) return false;
  const char c = t[0];
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

// Element block (Triangles, Tetrahedra, RequiredVertices): `nodes` 1-based node ids per item
// and optionally a reference. Ids are range-checked now if the vertex count is known, else
// after the whole file was read.
void read_elements(TextReader& r, const char* name, const char* item, int nodes, bool has_ref,
                   int64_t num_vertices, std::vector<int32_t>& ids, std::vector<int32_t>* refs) {
  const int32_t n = r.check_count(r.read_int(name), nodes + (has_ref ? 1 : 0), name);
  ids.resize(static_cast<size_t>(n) * nodes);
  if (refs) refs->resize(static_cast<size_t>(n));
  const int64_t hi = num_vertices >= 0 ? num_vertices : INT32_MAX;
  int32_t* out = ids.data();
  for (int32_t i = 0; i < n; ++i) {
    for (int k = 0; k < nodes; ++k) {
      const int64_t v = r.read_int(name);
      if (v < 1 || v > hi) {
        r.fail(std::string(name) + ": node index " + std::to_string(v) + " out of range [1, " +
               (num_vertices >= 0 ? std::to_string(num_vertices) : std::string("2^31-1")) + "] (" +
               item + " " + std::to_string(i + 1) + ")");
      }
      *out++ = static_cast<int32_t>(v - 1);
    }
    if (has_ref) {
      const int32_t ref = r.read_int32(name);
      if (refs) (*refs)[static_cast<size_t>(i)] = ref;
    }
  }
}

struct Deferred {
  const std::vector<int32_t>* ids;
  int nodes;
  int64_t line;
  const char* name;
  const char* item;
};

}  // namespace

MeshData parse_medit_ascii(const std::string& path, std::string_view text, bool need_tets) {
  TextReader r(path, text);
  MeshData m;

  std::string_view tok = r.token();
  if (tok.empty()) r.fail("empty file, expected MeshVersionFormatted");
  if (!iequals(tok, "MeshVersionFormatted")) {
    r.fail("expected MeshVersionFormatted, got " + quote(tok) + " (not a Medit .mesh file?)");
  }
  const int64_t version = r.read_int("MeshVersionFormatted");
  if (version < 1 || version > 4) {
    r.fail("MeshVersionFormatted " + std::to_string(version) + " not supported (1 to 4)");
  }

  bool seen_vertices = false, seen_tets = false, seen_tris = false, seen_required = false;
  int64_t nv = -1;
  std::vector<Deferred> deferred;  // element blocks read before Vertices
  auto once = [&](bool& seen, const char* name) {
    if (seen) r.fail(std::string("duplicate ") + name + " section");
    seen = true;
  };

  while (!(tok = r.token()).empty()) {
    if (iequals(tok, "End")) break;
    if (iequals(tok, "Dimension")) {
      const int64_t dim = r.read_int("Dimension");
      if (dim != 3) r.fail("Dimension " + std::to_string(dim) + " not supported (only 3)");
    } else if (iequals(tok, "Vertices")) {
      once(seen_vertices, "Vertices");
      const int32_t n = r.check_count(r.read_int("Vertices"), 4, "Vertices");
      m.xyz.resize(static_cast<size_t>(n) * 3);
      double* out = m.xyz.data();
      for (int32_t i = 0; i < n; ++i) {
        *out++ = r.read_double("Vertices");
        *out++ = r.read_double("Vertices");
        *out++ = r.read_double("Vertices");
        r.read_int32("Vertices");  // vertex reference: not kept
      }
      nv = n;
    } else if (iequals(tok, "Tetrahedra")) {
      once(seen_tets, "Tetrahedra");
      if (nv < 0) deferred.push_back({&m.tets, 4, r.line(), "Tetrahedra", "tetrahedron"});
      read_elements(r, "Tetrahedra", "tetrahedron", 4, true, nv, m.tets, &m.tet_refs);
    } else if (iequals(tok, "Triangles")) {
      once(seen_tris, "Triangles");
      if (nv < 0) deferred.push_back({&m.tris, 3, r.line(), "Triangles", "triangle"});
      read_elements(r, "Triangles", "triangle", 3, true, nv, m.tris, &m.tri_tags);
    } else if (iequals(tok, "RequiredVertices")) {
      once(seen_required, "RequiredVertices");
      if (nv < 0) {
        deferred.push_back({&m.fixed_nodes, 1, r.line(), "RequiredVertices", "entry"});
      }
      read_elements(r, "RequiredVertices", "entry", 1, false, nv, m.fixed_nodes, nullptr);
    } else if (iequals(tok, "AngleOfCornerBound")) {
      r.read_double("AngleOfCornerBound");
    } else if (looks_numeric(tok)) {
      r.fail("expected a keyword, got " + quote(tok) + " (count of the previous block wrong?)");
    } else {
      const SkippableKeyword* known = nullptr;
      for (const SkippableKeyword& k : kSkippable) {
        if (iequals(tok, k.name)) known = &k;
      }
      if (known) {
        const int32_t n = r.check_count(r.read_int(known->name), known->numbers, known->name);
        const int64_t total = static_cast<int64_t>(n) * known->numbers;
        for (int64_t i = 0; i < total; ++i) r.read_double(known->name);
      } else {
        // Unknown keyword, unknown size: its data are numbers up to the next keyword.
        while (looks_numeric(r.peek())) r.token();
      }
    }
  }

  if (!seen_vertices) io_fail(path + ": no Vertices section");
  if (need_tets && !seen_tets) io_fail(path + ": no Tetrahedra section (not a volume mesh)");
  for (const Deferred& d : deferred) {
    for (size_t i = 0; i < d.ids->size(); ++i) {
      const int64_t v = static_cast<int64_t>((*d.ids)[i]) + 1;
      if (v > nv) {
        io_fail(path + ":" + std::to_string(d.line) + ": " + d.name + ": node index " +
                std::to_string(v) + " out of range [1, " + std::to_string(nv) + "] (" + d.item +
                " " + std::to_string(i / static_cast<size_t>(d.nodes) + 1) + ")");
      }
    }
  }
  return m;
}

void write_medit_ascii(const std::string& path, const MeshData& mesh) {
  check_writable(path, mesh);
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
  TextWriter w;
  w.reserve(nv * 64 + nt * 40 + nf * 32 + mesh.fixed_nodes.size() * 8 + 256);
  w.put("MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n").put_int(nv).put('\n');
  for (size_t i = 0; i < nv; ++i) {
    w.put_double(mesh.xyz[3 * i]).put(' ').put_double(mesh.xyz[3 * i + 1]).put(' ');
    w.put_double(mesh.xyz[3 * i + 2]).put(" 0\n");
  }
  if (nf > 0) {
    w.put("\nTriangles\n").put_int(nf).put('\n');
    for (size_t i = 0; i < nf; ++i) {
      for (int k = 0; k < 3; ++k) w.put_int(mesh.tris[3 * i + k] + int64_t{1}).put(' ');
      w.put_int(mesh.tri_tags.empty() ? 0 : mesh.tri_tags[i]).put('\n');
    }
  }
  w.put("\nTetrahedra\n").put_int(nt).put('\n');
  for (size_t i = 0; i < nt; ++i) {
    for (int k = 0; k < 4; ++k) w.put_int(mesh.tets[4 * i + k] + int64_t{1}).put(' ');
    w.put_int(mesh.tet_refs.empty() ? 0 : mesh.tet_refs[i]).put('\n');
  }
  if (!mesh.fixed_nodes.empty()) {
    w.put("\nRequiredVertices\n").put_int(mesh.fixed_nodes.size()).put('\n');
    for (int32_t id : mesh.fixed_nodes) w.put_int(id + int64_t{1}).put('\n');
  }
  w.put("\nEnd\n");
  write_file(path, w.str());
}

}  // namespace tetmesh::io::detail
