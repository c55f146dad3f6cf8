// SU2 native mesh (.su2) reader and writer, 3D tetrahedral single-zone meshes. Records are
// line oriented ("KEY= value" headers, one element or point per line, trailing ids and
// columns ignored); '%' starts a comment.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace {

using detail::quote;
using detail::TextReader;

constexpr int kVtkTriangle = 5;
constexpr int kVtkTetra = 10;

// Nodes of the VTK element types SU2 uses, 0 for unknown ones.
int su2_nodes(int64_t type) {
  switch (type) {
    case 3:
      return 2;  // line
    case 5:
      return 3;  // triangle
    case 9:
      return 4;  // quadrilateral
    case 10:
      return 4;  // tetrahedron
    case 12:
      return 8;  // hexahedron
    case 13:
      return 6;  // prism
    case 14:
      return 5;  // pyramid
    default:
      return 0;
  }
}

// "KEY=" or "KEY= value": returns the key, or empty if the token is not a header.
std::string_view header_key(std::string_view token) {
  const size_t eq = token.find('=');
  if (eq == std::string_view::npos || eq == 0) return {};
  return token.substr(0, eq);
}

class Su2Reader {
 public:
  Su2Reader(const std::string& path, std::string_view text) : r_(path, text, false), text_(text) {}

  MeshData read() {
    std::string_view tok;
    while (!(tok = token()).empty()) {
      const std::string_view key = header_key(tok);
      if (key.empty()) r_.fail("expected a KEY= header, got " + quote(tok));
      if (key == "NDIME") {
        const int64_t dim = header_int(tok, "NDIME");
        if (dim != 3) r_.fail("NDIME= " + std::to_string(dim) + " not supported (only 3)");
      } else if (key == "NZONE") {
        const int64_t zones = header_int(tok, "NZONE");
        if (zones != 1) r_.fail("NZONE= " + std::to_string(zones) + ": only single-zone meshes");
      } else if (key == "IZONE") {
        header_int(tok, "IZONE");
      } else if (key == "NELEM") {
        once(seen_elem_, "NELEM");
        read_volume_elements(header_int(tok, "NELEM"));
      } else if (key == "NPOIN") {
        once(seen_poin_, "NPOIN");
        read_points(header_int(tok, "NPOIN"));
      } else if (key == "NMARK") {
        once(seen_mark_, "NMARK");
        read_markers(header_int(tok, "NMARK"));
      } else {
        // NPERIODIC=, FFD_*= and other trailing blocks: nothing we keep.
        break;
      }
    }
    const std::string& path = r_.path();
    if (!seen_poin_) detail::io_fail(path + ": no NPOIN= section");
    if (!seen_elem_ || m_.tets.empty()) detail::io_fail(path + ": no tetrahedra (NELEM=)");
    check_ids(m_.tets, 4, elem_line_, "NELEM", "element");
    check_ids(m_.tris, 3, mark_line_, "MARKER_ELEMS", "marker element");
    return std::move(m_);
  }

 private:
  // Tokens with '%' comments removed (SU2's comment character).
  std::string_view token() {
    for (;;) {
      const std::string_view t = r_.token();
      if (t.empty() || t[0] != '%') return t;
      r_.skip_line();
    }
  }

  // The value of "KEY= n" or "KEY=n"; extra values on the line (NPOIN= n nlocal) skipped.
  int64_t header_int(std::string_view tok, const char* key) {
    const size_t eq = tok.find('=');
    int64_t v;
    if (eq + 1 < tok.size()) {
      v = r_.parse_int(tok.substr(eq + 1), key);
    } else {
      v = r_.read_int_on_line(key);
    }
    r_.skip_line();
    return v;
  }

  void once(bool& seen, const char* key) {
    if (seen) r_.fail(std::string("duplicate ") + key + "= section");
    seen = true;
  }

  void read_volume_elements(int64_t count) {
    const int32_t n = r_.check_count(count, 5, "NELEM");
    elem_line_ = r_.line();
    m_.tets.reserve(static_cast<size_t>(n) * 4);
    for (int32_t i = 0; i < n; ++i) {
      const int64_t type = r_.read_int("NELEM: element type");
      if (type != kVtkTetra) {
        r_.fail("element " + std::to_string(i) + ": VTK type " + std::to_string(type) +
                (su2_nodes(type) ? " is not a tetrahedron (only tetrahedral meshes)" : " unknown"));
      }
      for (int k = 0; k < 4; ++k) m_.tets.push_back(read_node("NELEM: element node"));
      r_.skip_line();
    }
    m_.tet_refs.assign(static_cast<size_t>(n), 0);
  }

  void read_points(int64_t count) {
    const int32_t n = r_.check_count(count, 3, "NPOIN");
    m_.xyz.resize(static_cast<size_t>(n) * 3);
    for (int32_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        // A point starts a line; its coordinates stay on it.
        m_.xyz[3 * static_cast<size_t>(i) + k] = k == 0
                                                     ? r_.read_double("NPOIN: coordinate")
                                                     : r_.read_double_on_line("NPOIN: coordinate");
      }
      r_.skip_line();
    }
    num_points_ = n;
  }

  void read_markers(int64_t count) {
    const int32_t n = r_.check_count(count, 2, "NMARK");
    mark_line_ = r_.line();
    for (int32_t marker = 1; marker <= n; ++marker) {
      std::string_view tok = token();
      if (header_key(tok) != "MARKER_TAG") {
        r_.fail("marker " + std::to_string(marker) + ": expected MARKER_TAG=, got " + quote(tok));
      }
      std::string name(tok.substr(tok.find('=') + 1));
      if (name.empty() && r_.more_on_line()) name = std::string(r_.token());
      r_.skip_line();
      m_.tag_names[marker] = name;
      tok = token();
      if (header_key(tok) != "MARKER_ELEMS") {
        r_.fail("marker '" + name + "': expected MARKER_ELEMS=, got " + quote(tok));
      }
      const int32_t elems = r_.check_count(header_int(tok, "MARKER_ELEMS"), 3, "MARKER_ELEMS");
      for (int32_t e = 0; e < elems; ++e) {
        const int64_t type = r_.read_int("MARKER_ELEMS: element type");
        if (type != kVtkTriangle) {
          r_.fail("marker '" + name + "' element " + std::to_string(e) + ": VTK type " +
                  std::to_string(type) + " is not a triangle (only triangle boundaries)");
        }
        for (int k = 0; k < 3; ++k) m_.tris.push_back(read_node("MARKER_ELEMS: node"));
        m_.tri_tags.push_back(marker);
        r_.skip_line();
      }
    }
  }

  int32_t read_node(const char* what) {
    const int64_t v = r_.read_int_on_line(what);
    const int64_t hi = num_points_ >= 0 ? num_points_ : int64_t{INT32_MAX};
    if (v < 0 || v >= hi) {
      r_.fail(std::string(what) + ": node index " + std::to_string(v) + " out of range [0, " +
              std::to_string(hi) + ")");
    }
    return static_cast<int32_t>(v);
  }

  // Elements read before NPOIN= are checked once the point count is known.
  void check_ids(const std::vector<int32_t>& ids, int per, int64_t line, const char* block,
                 const char* item) const {
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] >= num_points_) {
        r_.fail_at(line, std::string(block) + ": " + item + " " + std::to_string(i / per) +
                             ": node index " + std::to_string(ids[i]) + " out of range [0, " +
                             std::to_string(num_points_) + ")");
      }
    }
  }

  TextReader r_;
  std::string_view text_;
  MeshData m_;
  int64_t num_points_ = -1;
  int64_t elem_line_ = 0, mark_line_ = 0;
  bool seen_elem_ = false, seen_poin_ = false, seen_mark_ = false;
};

}  // namespace

MeshData detail::parse_su2(const std::string& path, std::string_view text) {
  return out_of_memory_as_error(path, [&] { return Su2Reader(path, text).read(); });
}

MeshData read_su2(const std::string& path) {
  return detail::out_of_memory_as_error(
      path, [&] { return detail::parse_su2(path, detail::read_file(path)); });
}

void write_su2(const std::string& path, const MeshData& mesh) {
  detail::out_of_memory_as_error(path, [&] {
    detail::check_writable(path, mesh);
    const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
    detail::TextWriter w;
    w.reserve(nv * 64 + nt * 40 + nf * 32 + 256);
    w.put("NDIME= 3\nNELEM= ").put_int(static_cast<int64_t>(nt)).put('\n');
    for (size_t i = 0; i < nt; ++i) {
      w.put_int(kVtkTetra);
      for (int k = 0; k < 4; ++k) w.put(' ').put_int(mesh.tets[4 * i + k]);
      w.put(' ').put_int(static_cast<int64_t>(i)).put('\n');
    }
    w.put("NPOIN= ").put_int(static_cast<int64_t>(nv)).put('\n');
    for (size_t i = 0; i < nv; ++i) {
      for (int k = 0; k < 3; ++k) w.put_double(mesh.xyz[3 * i + k]).put(' ');
      w.put_int(static_cast<int64_t>(i)).put('\n');
    }
    std::map<int32_t, std::vector<size_t>> by_tag;
    for (size_t i = 0; i < nf; ++i)
      by_tag[mesh.tri_tags.empty() ? 0 : mesh.tri_tags[i]].push_back(i);
    w.put("NMARK= ").put_int(static_cast<int64_t>(by_tag.size())).put('\n');
    for (const auto& [tag, tris] : by_tag) {
      const auto named = mesh.tag_names.find(tag);
      std::string name =
          named != mesh.tag_names.end() ? named->second : "tag_" + std::to_string(tag);
      // A marker name is one token.
      for (char& c : name) {
        if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '%') c = '_';
      }
      if (name.empty()) name = "tag_" + std::to_string(tag);
      w.put("MARKER_TAG= ").put(name).put("\nMARKER_ELEMS= ");
      w.put_int(static_cast<int64_t>(tris.size())).put('\n');
      for (const size_t i : tris) {
        w.put_int(kVtkTriangle);
        for (int k = 0; k < 3; ++k) w.put(' ').put_int(mesh.tris[3 * i + k]);
        w.put('\n');
      }
    }
    detail::write_file(path, w.str());
  });
}

}  // namespace tetmesh::io
