// TetGen .node/.ele/.face reader and writer. Records are line oriented as in TetGen: missing
// attributes and markers default to 0, extra columns are ignored.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io::detail {
namespace {

std::string tetgen_base(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".node" || ext == ".ele" || ext == ".face") {
    return path.substr(0, path.size() - ext.size());
  }
  return path;
}

// Optional header field: TetGen defaults the fields after the count.
int64_t header_field(TextReader& r, const char* what, int64_t fallback) {
  return r.more_on_line() ? r.read_int(what) : fallback;
}

// First id of a record: fixes the numbering base (0 or 1) on the first record and checks
// that the others follow in sequence.
void check_id(TextReader& r, const char* item, int64_t id, int32_t i, int64_t* base) {
  if (i == 0) {
    if (id != 0 && id != 1) {
      r.fail(std::string("first ") + item + " id must be 0 or 1, got " + std::to_string(id));
    }
    *base = id;
  } else if (id != *base + i) {
    r.fail(std::string(item) + " id " + std::to_string(id) + " out of sequence, expected " +
           std::to_string(*base + i));
  }
}

int32_t read_node_index(TextReader& r, const char* item, int64_t id, int64_t base, int64_t nv) {
  const int64_t v = r.read_int_on_line(item);
  if (v < base || v >= base + nv) {
    r.fail(std::string(item) + " " + std::to_string(id) + ": node index " + std::to_string(v) +
           " out of range [" + std::to_string(base) + ", " + std::to_string(base + nv - 1) + "]");
  }
  return static_cast<int32_t>(v - base);
}

}  // namespace

MeshData read_tetgen(const std::string& path) {
  const std::string base = tetgen_base(path);
  MeshData m;
  int64_t node_base = 1;

  const std::string node_path = base + ".node";
  {
    const std::string text = read_file(node_path);
    TextReader r(node_path, text);
    const int64_t n = r.read_int(".node header: number of nodes");
    const int64_t dim = header_field(r, ".node header: dimension", 3);
    if (dim != 3) r.fail(".node header: dimension " + std::to_string(dim) + " not supported");
    const int64_t nattr = header_field(r, ".node header: number of attributes", 0);
    if (nattr < 0) r.fail(".node header: negative number of attributes");
    const int64_t nbnd = header_field(r, ".node header: boundary marker flag", 0);
    if (nbnd != 0 && nbnd != 1) r.fail(".node header: boundary marker flag must be 0 or 1");
    r.skip_line();
    const int32_t nv = r.check_count(n, 4, ".node header: number of nodes");
    m.xyz.resize(static_cast<size_t>(nv) * 3);
    for (int32_t i = 0; i < nv; ++i) {
      check_id(r, "node", r.read_int("node id"), i, &node_base);
      for (int k = 0; k < 3; ++k)
        m.xyz[3 * static_cast<size_t>(i) + k] = r.read_double_on_line("node");
      r.skip_line();  // attributes and boundary marker are not kept
    }
  }
  const int64_t nv = static_cast<int64_t>(m.xyz.size() / 3);

  const std::string ele_path = base + ".ele";
  {
    const std::string text = read_file(ele_path);
    TextReader r(ele_path, text);
    const int64_t n = r.read_int(".ele header: number of tetrahedra");
    const int64_t npt = header_field(r, ".ele header: nodes per tetrahedron", 4);
    if (npt != 4 && npt != 10) {
      r.fail(".ele header: " + std::to_string(npt) + " nodes per tetrahedron (4 or 10 supported)");
    }
    const int64_t nattr = header_field(r, ".ele header: number of attributes", 0);
    if (nattr < 0) r.fail(".ele header: negative number of attributes");
    r.skip_line();
    const int32_t nt =
        r.check_count(n, 1 + static_cast<int>(npt), ".ele header: number of tetrahedra");
    m.tets.resize(static_cast<size_t>(nt) * 4);
    m.tet_refs.assign(static_cast<size_t>(nt), 0);
    int64_t ele_base = 0;
    for (int32_t i = 0; i < nt; ++i) {
      check_id(r, "tetrahedron", r.read_int("tetrahedron id"), i, &ele_base);
      for (int k = 0; k < npt; ++k) {
        const int32_t v = read_node_index(r, "tetrahedron", i + ele_base, node_base, nv);
        if (k < 4) m.tets[4 * static_cast<size_t>(i) + k] = v;
      }
      if (nattr > 0 && r.more_on_line()) {
        // The first attribute is TetGen's region attribute: an integer stored as a real.
        const std::string_view t = r.token();
        const double a = r.parse_double(t, "tetrahedron region attribute");
        if (a != std::floor(a) || a < INT32_MIN || a > INT32_MAX) {
          r.fail("tetrahedron " + std::to_string(i + ele_base) + ": region attribute " + quote(t) +
                 " is not a 32-bit integer");
        }
        m.tet_refs[static_cast<size_t>(i)] = static_cast<int32_t>(a);
      }
      r.skip_line();
    }
  }

  const std::string face_path = base + ".face";
  if (file_exists(face_path)) {
    const std::string text = read_file(face_path);
    TextReader r(face_path, text);
    const int64_t n = r.read_int(".face header: number of faces");
    const int64_t bmark = header_field(r, ".face header: boundary marker flag", 0);
    if (bmark != 0 && bmark != 1) r.fail(".face header: boundary marker flag must be 0 or 1");
    r.skip_line();
    const int32_t nf = r.check_count(n, 4, ".face header: number of faces");
    m.tris.resize(static_cast<size_t>(nf) * 3);
    m.tri_tags.assign(static_cast<size_t>(nf), 0);
    int64_t face_base = 0;
    for (int32_t i = 0; i < nf; ++i) {
      check_id(r, "face", r.read_int("face id"), i, &face_base);
      for (int k = 0; k < 3; ++k) {
        m.tris[3 * static_cast<size_t>(i) + k] =
            read_node_index(r, "face", i + face_base, node_base, nv);
      }
      if (bmark && r.more_on_line())
        m.tri_tags[static_cast<size_t>(i)] = r.read_int32("face marker");
      r.skip_line();
    }
  }
  return m;
}

void write_tetgen(const std::string& path, const MeshData& mesh) {
  check_writable(path, mesh);
  const std::string base = tetgen_base(path);
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
  {
    TextWriter w;
    w.reserve(nv * 72 + 64);
    w.put_int(nv).put(" 3 0 0\n");
    for (size_t i = 0; i < nv; ++i) {
      w.put_int(i + 1);
      for (int k = 0; k < 3; ++k) w.put(' ').put_double(mesh.xyz[3 * i + k]);
      w.put('\n');
    }
    write_file(base + ".node", w.str());
  }
  {
    TextWriter w;
    w.reserve(nt * 48 + 64);
    w.put_int(nt).put(" 4 1\n");
    for (size_t i = 0; i < nt; ++i) {
      w.put_int(i + 1);
      for (int k = 0; k < 4; ++k) w.put(' ').put_int(mesh.tets[4 * i + k] + int64_t{1});
      w.put(' ').put_int(mesh.tet_refs.empty() ? 0 : mesh.tet_refs[i]).put('\n');
    }
    write_file(base + ".ele", w.str());
  }
  {
    TextWriter w;
    w.reserve(nf * 40 + 64);
    w.put_int(nf).put(" 1\n");
    for (size_t i = 0; i < nf; ++i) {
      w.put_int(i + 1);
      for (int k = 0; k < 3; ++k) w.put(' ').put_int(mesh.tris[3 * i + k] + int64_t{1});
      w.put(' ').put_int(mesh.tri_tags.empty() ? 0 : mesh.tri_tags[i]).put('\n');
    }
    write_file(base + ".face", w.str());
  }
}

}  // namespace tetmesh::io::detail
