// Medit .meshb (binary GMF, as libMeshb writes it) reader and writer.
// Layout: int32 code 1 (byte order check), int32 version, then records: int32 keyword,
// position of the next record (int32 for version <= 2, else int64; 0 for the last), for data
// keywords the count (int32 for version <= 3, else int64), then the data. Reals are float32
// in version 1, doubles after; integers are int64 in version 4.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io::detail {
namespace {

constexpr int32_t kDimension = 3, kVertices = 4, kTriangles = 6, kTetrahedra = 8,
                  kRequiredVertices = 15, kEnd = 54;
constexpr int32_t kNoKeyword = INT32_MIN;  // record whose keyword could not be read

const char* keyword_name(int32_t code) {
  // libMeshb's codes 1..15 (0, 2, 11 and 12 are reserved), then End.
  static const char* const kNames[] = {"unknown",    "MeshVersionFormatted",
                                       "unknown",    "Dimension",
                                       "Vertices",   "Edges",
                                       "Triangles",  "Quadrilaterals",
                                       "Tetrahedra", "Prisms",
                                       "Hexahedra",  "unknown",
                                       "unknown",    "Corners",
                                       "Ridges",     "RequiredVertices"};
  if (code >= 0 && code < 16) return kNames[code];
  return code == kEnd ? "End" : "unknown";
}

struct Record {
  int index;  // 1-based, in file order
  int32_t keyword;
  size_t start;  // byte offset of the keyword code
  size_t body;   // first byte after the next-position field
  size_t limit;  // where the next record starts (or the file ends)
};

class BinaryReader {
 public:
  BinaryReader(const std::string& path, std::string_view bytes)
      : path_(path), d_(reinterpret_cast<const unsigned char*>(bytes.data())), n_(bytes.size()) {}

  size_t size() const { return n_; }
  void set_swap(bool swap) { swap_ = swap; }
  void set_record(const Record* r) { rec_ = r; }

  template <typename T>
  T get(size_t at, size_t limit) const {
    if (at > limit || limit - at < sizeof(T)) fail(at, "file truncated");
    return load<T>(at);
  }
  // Unchecked: only for ranges that read_count validated.
  template <typename T>
  T load(size_t at) const {
    unsigned char b[sizeof(T)];
    std::memcpy(b, d_ + at, sizeof(T));
    if (swap_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  int64_t get_int(size_t at, size_t limit, size_t width) const {
    return width == 4 ? get<int32_t>(at, limit) : get<int64_t>(at, limit);
  }
  int64_t load_int(size_t at, size_t width) const {
    return width == 4 ? load<int32_t>(at) : load<int64_t>(at);
  }

  [[noreturn]] void fail(size_t at, const std::string& message) const {
    std::string where = "header";
    if (rec_) {
      where = "record " + std::to_string(rec_->index);
      if (rec_->keyword != kNoKeyword) {
        where +=
            " (keyword " + std::to_string(rec_->keyword) + " " + keyword_name(rec_->keyword) + ")";
      }
    }
    io_fail(path_ + ": " + where + " at byte " + std::to_string(at) + ": " + message);
  }

 private:
  const std::string& path_;
  const unsigned char* d_;
  size_t n_;
  bool swap_ = false;
  const Record* rec_ = nullptr;
};

struct Layout {
  int version;
  size_t pos_width;    // next-record position field
  size_t count_width;  // count of data keywords
  size_t int_width;    // integers in data
  size_t real_width;   // coordinates
};

// Reads a data keyword's count and checks it against the bytes up to the next record.
int32_t read_count(const BinaryReader& r, const Record& rec, const Layout& l, size_t item_bytes,
                   size_t* data) {
  const int64_t n = r.get_int(rec.body, rec.limit, l.count_width);
  if (n < 0) r.fail(rec.body, "negative count " + std::to_string(n));
  if (n > INT32_MAX) r.fail(rec.body, "count " + std::to_string(n) + " exceeds 2^31-1");
  *data = rec.body + l.count_width;
  const uint64_t need = static_cast<uint64_t>(n) * item_bytes;
  if (need > rec.limit - *data) {
    r.fail(*data, "count " + std::to_string(n) + " needs " + std::to_string(need) +
                      " bytes but only " + std::to_string(rec.limit - *data) +
                      " are left (file truncated)");
  }
  return static_cast<int32_t>(n);
}

void read_ids(const BinaryReader& r, const Record& rec, const Layout& l, int nodes, bool has_ref,
              int64_t num_vertices, const char* item, std::vector<int32_t>& ids,
              std::vector<int32_t>* refs) {
  const size_t item_bytes = l.int_width * (nodes + (has_ref ? 1 : 0));
  size_t at;
  const int32_t n = read_count(r, rec, l, item_bytes, &at);
  ids.resize(static_cast<size_t>(n) * nodes);
  if (refs) refs->resize(static_cast<size_t>(n));
  for (int32_t i = 0; i < n; ++i) {
    for (int k = 0; k < nodes; ++k, at += l.int_width) {
      const int64_t v = r.load_int(at, l.int_width);
      if (v < 1 || v > num_vertices) {
        r.fail(at, std::string(keyword_name(rec.keyword)) + ": node index " + std::to_string(v) +
                       " out of range [1, " + std::to_string(num_vertices) + "] (" + item + " " +
                       std::to_string(i + 1) + ")");
      }
      ids[static_cast<size_t>(i) * nodes + k] = static_cast<int32_t>(v - 1);
    }
    if (has_ref) {
      const int64_t ref = r.load_int(at, l.int_width);
      if (ref < INT32_MIN || ref > INT32_MAX) {
        r.fail(at, "reference " + std::to_string(ref) + " does not fit in 32 bits");
      }
      if (refs) (*refs)[static_cast<size_t>(i)] = static_cast<int32_t>(ref);
      at += l.int_width;
    }
  }
}

}  // namespace

MeshData parse_medit_binary(const std::string& path, std::string_view bytes, bool need_tets) {
  BinaryReader r(path, bytes);
  const size_t n = r.size();
  if (n < 8) r.fail(n, "file truncated (" + std::to_string(n) + " bytes, no GMF header)");
  const int32_t code = r.get<int32_t>(0, n);
  if (code == 0x01000000) {
    r.set_swap(true);
  } else if (code != 1) {
    r.fail(0, "not a binary Medit/GMF file (code " + std::to_string(code) + ", expected 1)");
  }
  Layout l;
  l.version = r.get<int32_t>(4, n);
  if (l.version < 1 || l.version > 4) {
    r.fail(4, "unsupported GMF version " + std::to_string(l.version) + " (1 to 4)");
  }
  l.pos_width = l.version >= 3 ? 8 : 4;
  l.count_width = l.version >= 4 ? 8 : 4;
  l.int_width = l.version >= 4 ? 8 : 4;
  l.real_width = l.version >= 2 ? 8 : 4;

  // Pass 1: the chain of records, following the next-position fields as libMeshb does.
  std::vector<Record> records;
  for (size_t pos = 8;;) {
    Record rec{static_cast<int>(records.size()) + 1, kNoKeyword, pos, 0, n};
    r.set_record(&rec);
    // A next-position pointing at the end of the file promises a record that is not there.
    if (pos == n) r.fail(pos, "file truncated (no End keyword)");
    rec.keyword = r.get<int32_t>(pos, n);
    const int64_t next = r.get_int(pos + 4, n, l.pos_width);
    rec.body = pos + 4 + l.pos_width;
    if (next != 0 && next < static_cast<int64_t>(rec.body)) {
      r.fail(pos + 4, "next keyword position " + std::to_string(next) + " points before byte " +
                          std::to_string(rec.body));
    }
    if (next > static_cast<int64_t>(n)) {
      r.fail(pos + 4, "next keyword position " + std::to_string(next) +
                          " beyond the end of the file at byte " + std::to_string(n) +
                          " (file truncated)");
    }
    if (next != 0) rec.limit = static_cast<size_t>(next);
    records.push_back(rec);
    if (rec.keyword == kEnd || next == 0) break;
    pos = static_cast<size_t>(next);
  }

  // Pass 2: Vertices first, so that element ids can be checked wherever they come.
  MeshData m;
  const Record* vertices = nullptr;
  const Record* seen[kEnd + 1] = {};
  for (const Record& rec : records) {
    r.set_record(&rec);
    const int32_t kw = rec.keyword;
    if (kw == kDimension) {
      const int32_t dim = r.get<int32_t>(rec.body, rec.limit);
      if (dim != 3) r.fail(rec.body, "Dimension " + std::to_string(dim) + " not supported");
    }
    if (kw == kVertices || kw == kTriangles || kw == kTetrahedra || kw == kRequiredVertices) {
      if (seen[kw]) r.fail(rec.start, std::string("duplicate ") + keyword_name(kw) + " keyword");
      seen[kw] = &rec;
    }
    if (kw == kVertices) vertices = &rec;
  }
  r.set_record(nullptr);
  if (!vertices) io_fail(path + ": no Vertices keyword");

  {
    const Record& rec = *vertices;
    r.set_record(&rec);
    size_t at;
    const int32_t nv = read_count(r, rec, l, 3 * l.real_width + l.int_width, &at);
    m.xyz.resize(static_cast<size_t>(nv) * 3);
    for (size_t i = 0; i < m.xyz.size(); ++i) {
      const double x =
          l.real_width == 4 ? static_cast<double>(r.load<float>(at)) : r.load<double>(at);
      if (!std::isfinite(x)) {
        r.fail(at, "vertex " + std::to_string(i / 3 + 1) + " has a non-finite coordinate");
      }
      m.xyz[i] = x;
      at += l.real_width;
      if (i % 3 == 2) at += l.int_width;  // vertex reference: not kept
    }
  }
  const int64_t nv = static_cast<int64_t>(m.xyz.size() / 3);
  if (const Record* rec = seen[kTetrahedra]) {
    r.set_record(rec);
    read_ids(r, *rec, l, 4, true, nv, "tetrahedron", m.tets, &m.tet_refs);
  }
  if (const Record* rec = seen[kTriangles]) {
    r.set_record(rec);
    read_ids(r, *rec, l, 3, true, nv, "triangle", m.tris, &m.tri_tags);
  }
  if (const Record* rec = seen[kRequiredVertices]) {
    r.set_record(rec);
    read_ids(r, *rec, l, 1, false, nv, "entry", m.fixed_nodes, nullptr);
  }
  if (need_tets && !seen[kTetrahedra]) {
    io_fail(path + ": no Tetrahedra keyword (not a volume mesh)");
  }
  return m;
}

namespace {

class BinaryWriter {
 public:
  explicit BinaryWriter(int version) : pos64_(version >= 3) {}
  void reserve(size_t n) { out_.reserve(n); }
  template <typename T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  // Starts a record and points the previous record's next-position field at it.
  void begin(int32_t keyword) {
    patch_previous();
    put(keyword);
    next_field_ = out_.size();
    if (pos64_) {
      put(int64_t{0});
    } else {
      put(int32_t{0});
    }
  }
  void end_file() {
    begin(kEnd);
    next_field_ = 0;  // End keeps 0: last record
  }
  const std::string& str() const { return out_; }

 private:
  void patch_previous() {
    if (next_field_ == 0) return;
    if (pos64_) {
      const int64_t p = static_cast<int64_t>(out_.size());
      std::memcpy(&out_[next_field_], &p, sizeof p);
    } else {
      const int32_t p = static_cast<int32_t>(out_.size());
      std::memcpy(&out_[next_field_], &p, sizeof p);
    }
  }

  bool pos64_;
  size_t next_field_ = 0;
  std::string out_;
};

}  // namespace

void write_medit_binary(const std::string& path, const MeshData& mesh) {
  check_writable(path, mesh);
  const size_t nv = mesh.xyz.size() / 3, nt = mesh.tets.size() / 4, nf = mesh.tris.size() / 3;
  const size_t nreq = mesh.fixed_nodes.size();
  const uint64_t size = 8 + 5 * 16 + 4 + nv * 28 + nt * 20 + nf * 16 + nreq * 4;
  // Version 2 (32-bit positions) unless the file outgrows them.
  const int version = size > static_cast<uint64_t>(INT32_MAX) ? 3 : 2;
  BinaryWriter w(version);
  w.reserve(static_cast<size_t>(size) + 64);
  w.put(int32_t{1});
  w.put(int32_t{version});
  w.begin(kDimension);
  w.put(int32_t{3});
  w.begin(kVertices);
  w.put(static_cast<int32_t>(nv));
  for (size_t i = 0; i < nv; ++i) {
    w.put(mesh.xyz[3 * i]);
    w.put(mesh.xyz[3 * i + 1]);
    w.put(mesh.xyz[3 * i + 2]);
    w.put(int32_t{0});
  }
  if (nf > 0) {
    w.begin(kTriangles);
    w.put(static_cast<int32_t>(nf));
    for (size_t i = 0; i < nf; ++i) {
      for (int k = 0; k < 3; ++k) w.put(static_cast<int32_t>(mesh.tris[3 * i + k] + 1));
      w.put(mesh.tri_tags.empty() ? int32_t{0} : mesh.tri_tags[i]);
    }
  }
  w.begin(kTetrahedra);
  w.put(static_cast<int32_t>(nt));
  for (size_t i = 0; i < nt; ++i) {
    for (int k = 0; k < 4; ++k) w.put(static_cast<int32_t>(mesh.tets[4 * i + k] + 1));
    w.put(mesh.tet_refs.empty() ? int32_t{0} : mesh.tet_refs[i]);
  }
  if (nreq > 0) {
    w.begin(kRequiredVertices);
    w.put(static_cast<int32_t>(nreq));
    for (int32_t id : mesh.fixed_nodes) w.put(static_cast<int32_t>(id + 1));
  }
  w.end_file();
  write_file(path, w.str());
}

}  // namespace tetmesh::io::detail
