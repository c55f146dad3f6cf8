// AFLR3 .ugrid reader and writer (ASCII, and binary streams .b8 / .lb8), with the .mapbc
// file of boundary names. Layout: 7 counts (nodes, triangles, quads, tets, pyramids,
// prisms, hexes), coordinates, triangle and quad nodes, triangle and quad tags, then the
// volume elements; ids 1-based. Anything after the hexes (AFLR3 extras) is ignored.
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "io/binary_stream.hpp"
#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace {

using detail::io_fail;

const char* const kCountNames[7] = {"nodes",    "triangles", "quadrilaterals", "tetrahedra",
                                    "pyramids", "prisms",    "hexahedra"};
constexpr int kPerItem[7] = {3, 3, 4, 4, 5, 6, 8};

enum class UgridKind { kAscii, kBig, kLittle };

UgridKind ugrid_kind(const std::string& path) {
  const std::string lower = detail::lower_case(path);
  auto ends = [&](const char* suffix) {
    const size_t n = std::strlen(suffix);
    return lower.size() >= n && lower.compare(lower.size() - n, n, suffix) == 0;
  };
  if (ends(".lb8.ugrid")) return UgridKind::kLittle;
  if (ends(".b8.ugrid")) return UgridKind::kBig;
  return UgridKind::kAscii;
}

std::string ugrid_base(const std::string& path) {
  const std::string lower = detail::lower_case(path);
  for (const char* suffix : {".lb8.ugrid", ".b8.ugrid", ".ugrid"}) {
    const size_t n = std::strlen(suffix);
    if (lower.size() >= n && lower.compare(lower.size() - n, n, suffix) == 0) {
      return path.substr(0, path.size() - n);
    }
  }
  return path;
}

// The volume must be tets only: we have no other cells.
void refuse_other_cells(const std::string& where, const int64_t counts[7]) {
  for (int k : {2, 4, 5, 6}) {
    if (counts[k] != 0) {
      io_fail(where + ": " + std::to_string(counts[k]) + " " + kCountNames[k] +
              ": only tetrahedral meshes with triangle boundaries are supported");
    }
  }
}

// Reads with either the text or the binary source; Source has read_int(what), read_real(what),
// fail(msg) and check_count(count, bytes_or_numbers, what).
template <typename Source>
MeshData read_ugrid_from(Source& in, int numbers_scale) {
  int64_t counts[7];
  for (int k = 0; k < 7; ++k) counts[k] = in.read_int(kCountNames[k]);
  for (int k = 0; k < 7; ++k) {
    if (counts[k] < 0 || counts[k] > INT32_MAX) {
      in.fail(std::string("header: count of ") + kCountNames[k] + " " + std::to_string(counts[k]) +
              " out of range");
    }
  }
  // Everything the counts announce must fit in what is left of the file.
  int64_t numbers = 0;
  for (int k = 0; k < 7; ++k) numbers += counts[k] * kPerItem[k];
  numbers += counts[1] + counts[2];  // tags
  in.check_count(numbers * numbers_scale, "header counts");
  refuse_other_cells(in.where(), counts);
  if (counts[3] == 0) in.fail("header: no tetrahedra (not a volume mesh)");

  MeshData m;
  const int64_t nv = counts[0];
  m.xyz.resize(static_cast<size_t>(nv) * 3);
  for (double& x : m.xyz) x = in.read_real("node coordinate");
  auto read_ids = [&](std::vector<int32_t>& ids, int64_t n, int per, const char* item) {
    ids.resize(static_cast<size_t>(n) * per);
    for (size_t i = 0; i < ids.size(); ++i) {
      const int64_t v = in.read_int(item);
      if (v < 1 || v > nv) {
        in.fail(std::string(item) + " " + std::to_string(i / per + 1) + ": node index " +
                std::to_string(v) + " out of range [1, " + std::to_string(nv) + "]");
      }
      ids[i] = static_cast<int32_t>(v - 1);
    }
  };
  read_ids(m.tris, counts[1], 3, "triangle");
  m.tri_tags.resize(static_cast<size_t>(counts[1]));
  for (int32_t& tag : m.tri_tags) {
    const int64_t v = in.read_int("triangle tag");
    if (v < INT32_MIN || v > INT32_MAX) in.fail("triangle tag " + std::to_string(v) + " too big");
    tag = static_cast<int32_t>(v);
  }
  read_ids(m.tets, counts[3], 4, "tetrahedron");
  m.tet_refs.assign(static_cast<size_t>(counts[3]), 0);
  return m;
}

class TextSource {
 public:
  TextSource(const std::string& path, std::string_view text) : r_(path, text, false) {}
  int64_t read_int(const char* what) { return r_.read_int(what); }
  double read_real(const char* what) { return r_.read_double(what); }
  [[noreturn]] void fail(const std::string& msg) const { r_.fail(msg); }
  std::string where() const { return r_.path() + ":" + std::to_string(r_.line()); }
  void check_count(int64_t numbers, const char* what) const {
    // Every number takes at least two bytes (digit and separator).
    if (static_cast<uint64_t>(numbers) * 2 > r_.remaining() + 1) {
      fail(std::string(what) + " announce " + std::to_string(numbers) + " numbers but only " +
           std::to_string(r_.remaining()) + " bytes remain (file truncated?)");
    }
  }

 private:
  detail::TextReader r_;
};

class BinarySource {
 public:
  BinarySource(const std::string& path, std::string_view bytes, bool big_endian)
      : s_(path, bytes, big_endian) {}
  int64_t read_int(const char* what) { return s_.i32(what); }
  double read_real(const char* what) { return s_.f64(what); }
  [[noreturn]] void fail(const std::string& msg) const { s_.fail(msg); }
  std::string where() const { return s_.where(); }
  void check_count(int64_t numbers, const char* what) const {
    // Ints are 4 bytes, reals 8: 4 bytes a number is the least any layout needs.
    s_.need(static_cast<uint64_t>(numbers) * 4, what);
  }

 private:
  detail::BinaryStream s_;
};

void read_mapbc(const std::string& path, MeshData& m) {
  if (!detail::is_regular_file(path)) return;
  const std::string text = detail::read_file(path);
  detail::TextReader r(path, text);
  const int32_t n = r.check_count(r.read_int("mapbc count"), 3, "mapbc count");
  for (int32_t i = 0; i < n; ++i) {
    const int32_t tag = r.read_int32("mapbc tag");
    r.read_int_on_line("mapbc boundary condition type");
    std::string name;
    if (r.more_on_line()) name = std::string(r.token());
    r.skip_line();
    if (!m.tag_names.emplace(tag, name).second)
      r.fail("tag " + std::to_string(tag) + " listed twice");
  }
}

void put_be_or_le(std::string& out, const void* p, size_t n, bool big_endian) {
  const char* b = static_cast<const char*>(p);
  if (big_endian != detail::host_is_big_endian()) {
    for (size_t i = n; i-- > 0;) out.push_back(b[i]);
  } else {
    out.append(b, n);
  }
}

}  // namespace

MeshData detail::parse_ugrid(const std::string& path, std::string_view bytes) {
  return out_of_memory_as_error(path, [&] {
    const UgridKind kind = ugrid_kind(path);
    if (kind == UgridKind::kAscii) {
      TextSource in(path, bytes);
      return read_ugrid_from(in, 1);
    }
    BinarySource in(path, bytes, kind == UgridKind::kBig);
    return read_ugrid_from(in, 1);
  });
}

MeshData read_ugrid(const std::string& path) {
  return detail::out_of_memory_as_error(path, [&] {
    MeshData m = detail::parse_ugrid(path, detail::read_file(path));
    read_mapbc(ugrid_base(path) + ".mapbc", m);
    return m;
  });
}

void write_ugrid(const std::string& path, const MeshData& mesh) {
  detail::out_of_memory_as_error(path, [&] {
    detail::check_writable(path, mesh);
    const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
    const int64_t counts[7] = {
        static_cast<int64_t>(nv), static_cast<int64_t>(nf), 0, static_cast<int64_t>(nt), 0, 0, 0};
    const UgridKind kind = ugrid_kind(path);
    auto tag = [&](size_t i) { return mesh.tri_tags.empty() ? 0 : mesh.tri_tags[i]; };
    if (kind == UgridKind::kAscii) {
      detail::TextWriter w;
      w.reserve(nv * 64 + nt * 40 + nf * 40 + 64);
      for (int k = 0; k < 7; ++k) w.put_int(counts[k]).put(k < 6 ? ' ' : '\n');
      for (size_t i = 0; i < nv; ++i) {
        for (int k = 0; k < 3; ++k) w.put_double(mesh.xyz[3 * i + k]).put(k < 2 ? ' ' : '\n');
      }
      for (size_t i = 0; i < nf; ++i) {
        for (int k = 0; k < 3; ++k)
          w.put_int(mesh.tris[3 * i + k] + int64_t{1}).put(k < 2 ? ' ' : '\n');
      }
      for (size_t i = 0; i < nf; ++i) w.put_int(tag(i)).put('\n');
      for (size_t i = 0; i < nt; ++i) {
        for (int k = 0; k < 4; ++k)
          w.put_int(mesh.tets[4 * i + k] + int64_t{1}).put(k < 3 ? ' ' : '\n');
      }
      detail::write_file(path, w.str());
    } else {
      const bool big = kind == UgridKind::kBig;
      std::string out;
      out.reserve(28 + nv * 24 + nf * 16 + nt * 16);
      auto put_i32 = [&](int64_t v) {
        const int32_t x = static_cast<int32_t>(v);
        put_be_or_le(out, &x, 4, big);
      };
      for (int k = 0; k < 7; ++k) put_i32(counts[k]);
      for (const double x : mesh.xyz) put_be_or_le(out, &x, 8, big);
      for (const int32_t v : mesh.tris) put_i32(v + int64_t{1});
      for (size_t i = 0; i < nf; ++i) put_i32(tag(i));
      for (const int32_t v : mesh.tets) put_i32(v + int64_t{1});
      detail::write_file(path, out);
    }
    if (!mesh.tag_names.empty()) {
      // Boundary condition types are the solver's business: written as 0 (unspecified).
      std::map<int32_t, std::string> names = mesh.tag_names;
      for (size_t i = 0; i < nf; ++i) names.emplace(tag(i), "tag_" + std::to_string(tag(i)));
      detail::TextWriter w;
      w.put_int(static_cast<int64_t>(names.size())).put('\n');
      for (const auto& [t, name] : names) {
        std::string token = name.empty() ? "tag_" + std::to_string(t) : name;
        for (char& c : token) {
          if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '#') c = '_';
        }
        w.put_int(t).put(" 0 ").put(token).put('\n');
      }
      detail::write_file(ugrid_base(path) + ".mapbc", w.str());
    }
  });
}

}  // namespace tetmesh::io
