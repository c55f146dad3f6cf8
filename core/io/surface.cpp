// Closed surface readers: OFF, STL (ASCII and binary) and OBJ. Polygons are fan-triangulated.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io::detail {
namespace {

// Fan (v0, v[j], v[j+1]) of one polygon.
void add_fan(const std::vector<int32_t>& poly, SurfaceData& s) {
  for (size_t j = 1; j + 1 < poly.size(); ++j) {
    s.tris.push_back(poly[0]);
    s.tris.push_back(poly[j]);
    s.tris.push_back(poly[j + 1]);
  }
}

// OFF header keyword: [ST][C][N]OFF; the optional prefixes add columns that skip_line drops.
bool is_off_keyword(std::string_view t) {
  if (t.size() < 3 || t.substr(t.size() - 3) != "OFF") return false;
  for (const char c : t.substr(0, t.size() - 3)) {
    if (c != 'S' && c != 'T' && c != 'C' && c != 'N') return false;
  }
  return true;
}

// Exact vertex merging for STL: bit patterns of the coordinates, with -0 folded into +0.
struct VertexKey {
  std::array<uint64_t, 3> bits;
  bool operator==(const VertexKey& o) const { return bits == o.bits; }
};
struct VertexKeyHash {
  size_t operator()(const VertexKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (const uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull + (b >> 29);
    return static_cast<size_t>(h);
  }
};

class VertexMerger {
 public:
  explicit VertexMerger(SurfaceData& s) : s_(s) {}
  int32_t add(double x, double y, double z) {
    VertexKey key;
    const double c[3] = {x + 0.0, y + 0.0, z + 0.0};  // -0 + 0 == +0
    for (int k = 0; k < 3; ++k) std::memcpy(&key.bits[k], &c[k], sizeof(double));
    const auto [it, inserted] = ids_.emplace(key, static_cast<int32_t>(s_.xyz.size() / 3));
    if (inserted) s_.xyz.insert(s_.xyz.end(), c, c + 3);
    return it->second;
  }
  void reserve(size_t n) { ids_.reserve(n); }

 private:
  SurfaceData& s_;
  std::unordered_map<VertexKey, int32_t, VertexKeyHash> ids_;
};

void expect_word(TextReader& r, const char* word) {
  const std::string_view t = r.token();
  if (t.empty()) r.fail_eof(word);
  if (!iequals(t, word)) r.fail(std::string("expected '") + word + "', got " + quote(t));
}

SurfaceData parse_stl_binary(const std::string& path, std::string_view bytes, uint32_t count) {
  SurfaceData s;
  VertexMerger merger(s);
  merger.reserve(count / 2 + 16);
  s.tris.reserve(static_cast<size_t>(count) * 3);
  uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  const bool swap = first != 1;  // STL is little-endian
  const char* d = bytes.data();
  for (uint32_t i = 0; i < count; ++i) {
    const size_t base = 84 + 50 * static_cast<size_t>(i) + 12;  // skip the normal
    double c[9];
    for (int k = 0; k < 9; ++k) {
      unsigned char b[4];
      std::memcpy(b, d + base + 4 * k, 4);
      if (swap) {
        std::swap(b[0], b[3]);
        std::swap(b[1], b[2]);
      }
      float f;
      std::memcpy(&f, b, 4);
      if (!std::isfinite(f)) {
        io_fail(path + ": triangle " + std::to_string(i + 1) + " at byte " +
                std::to_string(base + 4 * k) + ": non-finite coordinate");
      }
      c[k] = f;
    }
    for (int v = 0; v < 3; ++v) s.tris.push_back(merger.add(c[3 * v], c[3 * v + 1], c[3 * v + 2]));
  }
  s.tri_tags.assign(s.tris.size() / 3, 0);
  return s;
}

SurfaceData parse_stl_ascii(const std::string& path, std::string_view text) {
  TextReader r(path, text, false);
  SurfaceData s;
  VertexMerger merger(s);
  std::vector<int32_t> poly;
  expect_word(r, "solid");
  r.skip_line();  // solid name
  for (std::string_view t = r.token(); !t.empty(); t = r.token()) {
    if (iequals(t, "endsolid") || iequals(t, "solid")) {
      r.skip_line();  // name; several solids may follow each other
      continue;
    }
    if (!iequals(t, "facet")) r.fail("expected 'facet' or 'endsolid', got " + quote(t));
    expect_word(r, "normal");
    for (int k = 0; k < 3; ++k) {
      if (r.token().empty()) r.fail_eof("facet normal");  // not used: may be anything
    }
    expect_word(r, "outer");
    expect_word(r, "loop");
    poly.clear();
    for (t = r.token(); iequals(t, "vertex"); t = r.token()) {
      const double x = r.read_double("vertex");
      const double y = r.read_double("vertex");
      const double z = r.read_double("vertex");
      poly.push_back(merger.add(x, y, z));
    }
    if (t.empty()) r.fail_eof("facet");
    if (!iequals(t, "endloop")) r.fail("expected 'vertex' or 'endloop', got " + quote(t));
    if (poly.size() < 3) r.fail("facet with " + std::to_string(poly.size()) + " vertices");
    add_fan(poly, s);
    expect_word(r, "endfacet");
  }
  s.tri_tags.assign(s.tris.size() / 3, 0);
  return s;
}

}  // namespace

SurfaceData parse_off(const std::string& path, std::string_view text) {
  TextReader r(path, text);
  std::string_view t = r.peek();
  if (t.empty()) r.fail("empty file, expected OFF header");
  if (!(t[0] >= '0' && t[0] <= '9')) {  // the keyword is optional in practice
    r.token();
    if (!is_off_keyword(t)) r.fail("expected OFF header, got " + quote(t));
  }
  const int64_t nv64 = r.read_int("OFF header: number of vertices");
  const int64_t nf64 = r.read_int_on_line("OFF header: number of faces");
  const int64_t header_line = r.line();
  if (r.more_on_line()) r.read_int("OFF header: number of edges");
  r.skip_line();
  const int32_t nv = r.check_count(nv64, 3, "OFF header: number of vertices", header_line);
  SurfaceData s;
  s.xyz.resize(static_cast<size_t>(nv) * 3);
  for (size_t i = 0; i < s.xyz.size(); i += 3) {
    s.xyz[i] = r.read_double("vertex");
    s.xyz[i + 1] = r.read_double_on_line("vertex");
    s.xyz[i + 2] = r.read_double_on_line("vertex");
    r.skip_line();  // colors, normals, texture coordinates
  }
  const int32_t nf = r.check_count(nf64, 4, "OFF header: number of faces", header_line);
  s.tris.reserve(static_cast<size_t>(nf) * 3);
  std::vector<int32_t> poly;
  for (int32_t i = 0; i < nf; ++i) {
    const int64_t k = r.read_int("face vertex count");
    if (k < 3) r.fail("face " + std::to_string(i) + " has " + std::to_string(k) + " vertices");
    poly.clear();
    for (int64_t j = 0; j < k; ++j) {
      const int64_t v = r.read_int_on_line("face");
      if (v < 0 || v >= nv) {
        r.fail("face " + std::to_string(i) + ": vertex index " + std::to_string(v) +
               " out of range [0, " + std::to_string(nv - 1) + "]");
      }
      poly.push_back(static_cast<int32_t>(v));
    }
    add_fan(poly, s);
    r.skip_line();  // face color
  }
  s.tri_tags.assign(s.tris.size() / 3, 0);
  return s;
}

SurfaceData parse_stl(const std::string& path, std::string_view bytes) {
  // Binary if the size matches the triangle count, even when the header says "solid".
  uint32_t count = 0;
  if (bytes.size() >= 84) {
    unsigned char b[4];
    std::memcpy(b, bytes.data() + 80, 4);
    count = uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24;
    if (84 + 50 * static_cast<uint64_t>(count) == bytes.size()) {
      return parse_stl_binary(path, bytes, count);
    }
  }
  size_t i = 0;
  while (i < bytes.size() &&
         (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) {
    ++i;
  }
  if (bytes.size() - i >= 5 && iequals(bytes.substr(i, 5), "solid")) {
    return parse_stl_ascii(path, bytes);
  }
  if (bytes.size() < 84) {
    io_fail(path + ": not an STL file: " + std::to_string(bytes.size()) +
            " bytes, no 'solid' keyword and too short for a binary STL header");
  }
  io_fail(path + ": not an STL file: no 'solid' keyword, and the size " +
          std::to_string(bytes.size()) + " is not 84 + 50 * " + std::to_string(count) +
          " as the binary header's triangle count requires (file truncated?)");
}

SurfaceData parse_obj(const std::string& path, std::string_view text) {
  TextReader r(path, text);
  SurfaceData s;
  std::vector<int32_t> poly;
  for (std::string_view t = r.token(); !t.empty(); t = r.token()) {
    if (t == "v") {
      for (int k = 0; k < 3; ++k) s.xyz.push_back(r.read_double_on_line("v"));
      if (s.xyz.size() / 3 > static_cast<size_t>(INT32_MAX)) r.fail("more than 2^31-1 vertices");
    } else if (t == "f") {
      const int64_t nv = static_cast<int64_t>(s.xyz.size() / 3);
      poly.clear();
      while (r.more_on_line()) {
        const std::string_view ref = r.token();
        // "v", "v/vt", "v//vn" or "v/vt/vn": only the vertex index matters.
        const int64_t v = r.parse_int(ref.substr(0, ref.find('/')), "f");
        const int64_t id = v > 0 ? v - 1 : nv + v;  // negative: relative to the last vertex
        if (v == 0 || id < 0 || id >= nv) {
          r.fail("f: vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) +
                 " vertices defined so far)");
        }
        poly.push_back(static_cast<int32_t>(id));
      }
      if (poly.size() < 3) r.fail("f: face with " + std::to_string(poly.size()) + " vertices");
      add_fan(poly, s);
    }
    r.skip_line();  // rest of v (w, colors); vt, vn, g, o, s, usemtl, mtllib, l, p lines
  }
  s.tri_tags.assign(s.tris.size() / 3, 0);
  return s;
}

}  // namespace tetmesh::io::detail
