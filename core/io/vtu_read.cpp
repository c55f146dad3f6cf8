// VTK XML UnstructuredGrid (.vtu) reader. A small scanner finds the DataArray elements of
// Points, Cells and CellData (no general XML parser: VTK's layout is fixed), then decodes
// each array from ascii, inline base64 or appended (raw or base64) data, with UInt32 or
// UInt64 headers, optionally zlib-compressed (vtkZLibDataCompressor).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#ifdef TETMESH_HAVE_ZLIB
#include <zlib.h>
#endif

#include "io/binary_stream.hpp"
#include "io/io_internal.hpp"
#include "io/text_reader.hpp"

namespace tetmesh::io {
namespace {

using detail::io_fail;
using detail::quote;

struct Tag {
  std::string_view name;      // "DataArray", "/Points", ...
  std::string_view attrs;     // raw attribute text
  size_t begin = 0, end = 0;  // the tag itself: [begin, end)
};

// Value of attribute `key` in raw attribute text, empty if absent.
std::string_view attribute(std::string_view attrs, std::string_view key) {
  size_t at = 0;
  while ((at = attrs.find(key, at)) != std::string_view::npos) {
    const bool starts = at == 0 || attrs[at - 1] == ' ' || attrs[at - 1] == '\t' ||
                        attrs[at - 1] == '\n' || attrs[at - 1] == '\r';
    size_t p = at + key.size();
    while (p < attrs.size() && (attrs[p] == ' ' || attrs[p] == '\t')) ++p;
    if (starts && p < attrs.size() && attrs[p] == '=') {
      ++p;
      while (p < attrs.size() && (attrs[p] == ' ' || attrs[p] == '\t')) ++p;
      if (p < attrs.size() && (attrs[p] == '"' || attrs[p] == '\'')) {
        const size_t close = attrs.find(attrs[p], p + 1);
        if (close != std::string_view::npos) return attrs.substr(p + 1, close - p - 1);
      }
    }
    at += key.size();
  }
  return {};
}

struct ArrayRef {
  std::string_view type, name, format;
  int components = 1;
  size_t content_begin = 0, content_end = 0;  // inline content
  int64_t offset = -1;                        // appended
  size_t tag_at = 0;
};

struct Scalar {  // element type of a DataArray
  int size = 0;
  bool is_float = false, is_signed = false;
};

Scalar scalar_of(std::string_view type) {
  if (type == "Float64") return {8, true, true};
  if (type == "Float32") return {4, true, true};
  if (type == "Int64" || type == "Int") return {8, false, true};
  if (type == "UInt64") return {8, false, false};
  if (type == "Int32") return {4, false, true};
  if (type == "UInt32") return {4, false, false};
  if (type == "Int16") return {2, false, true};
  if (type == "UInt16") return {2, false, false};
  if (type == "Int8" || type == "Char") return {1, false, true};
  if (type == "UInt8" || type == "UChar") return {1, false, false};
  return {};
}

class VtuReader {
 public:
  VtuReader(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  MeshData read() {
    scan();
    if (!seen_file_) fail_at(0, "no <VTKFile> element (not a VTK XML file?)");
    if (points_.content_begin == 0 && points_.offset < 0) fail_at(0, "no Points DataArray");
    const ArrayRef* conn = find_cell_array("connectivity");
    const ArrayRef* offs = find_cell_array("offsets");
    const ArrayRef* types = find_cell_array("types");
    if (!conn || !offs || !types) fail_at(0, "Cells need connectivity, offsets and types arrays");
    if (num_points_ < 0 || num_cells_ < 0) fail_at(0, "Piece lacks NumberOfPoints/NumberOfCells");

    MeshData m;
    if (points_.components != 3) fail_at(points_.tag_at, "Points must have 3 components");
    std::vector<double> xyz = decode(points_, static_cast<uint64_t>(num_points_) * 3);
    for (size_t i = 0; i < xyz.size(); ++i) {
      if (!std::isfinite(xyz[i])) {
        fail_at(points_.tag_at, "point " + std::to_string(i / 3) + " has a non-finite coordinate");
      }
    }
    m.xyz = std::move(xyz);
    const std::vector<double> type_values = decode(*types, static_cast<uint64_t>(num_cells_));
    const std::vector<double> end_values = decode(*offs, static_cast<uint64_t>(num_cells_));
    // The connectivity size is the last offset; it must be sane before it sizes anything.
    const double last = num_cells_ ? end_values.back() : 0;
    if (!(last >= 0 && last <= 64.0 * static_cast<double>(num_cells_))) {
      fail_at(offs->tag_at, "last offset " + std::to_string(last) + " out of range");
    }
    const std::vector<double> ids = decode(*conn, static_cast<uint64_t>(last));
    std::vector<double> cell_tags;
    if (const ArrayRef* tags = region_array()) {
      cell_tags = decode(*tags, static_cast<uint64_t>(num_cells_));
    }
    int64_t begin = 0;
    for (int64_t c = 0; c < num_cells_; ++c) {
      // Any double may be in the file: convert only what fits (NaN becomes -1 too).
      auto as_int = [](double v) -> int64_t {
        return v >= -9e15 && v <= 9e15 ? static_cast<int64_t>(v) : -1;
      };
      const int64_t end = as_int(end_values[static_cast<size_t>(c)]);
      const int64_t type = as_int(type_values[static_cast<size_t>(c)]);
      if (end < begin || end > static_cast<int64_t>(ids.size())) {
        fail_at(offs->tag_at, "cell " + std::to_string(c) + ": offset " + std::to_string(end) +
                                  " out of order or beyond the connectivity");
      }
      const int64_t n = end - begin;
      std::vector<int32_t>* out = nullptr;
      if (type == 10 && n == 4) {
        out = &m.tets;
        m.tet_refs.push_back(cell_tags.empty() ? 0 : tag_value(cell_tags[static_cast<size_t>(c)]));
      } else if (type == 5 && n == 3) {
        out = &m.tris;
        m.tri_tags.push_back(cell_tags.empty() ? 0 : tag_value(cell_tags[static_cast<size_t>(c)]));
      } else if (type == 10 || type == 5 || type >= 11 || type < 0) {
        fail_at(types->tag_at, "cell " + std::to_string(c) + ": VTK type " + std::to_string(type) +
                                   " with " + std::to_string(n) +
                                   " nodes: only tetrahedra (10) and triangles (5) are supported");
      }
      for (int64_t k = begin; out && k < end; ++k) {
        const double v = ids[static_cast<size_t>(k)];
        if (!(v >= 0 && v < static_cast<double>(num_points_))) {
          fail_at(conn->tag_at, "cell " + std::to_string(c) + ": point id " + std::to_string(v) +
                                    " out of range [0, " + std::to_string(num_points_) + ")");
        }
        out->push_back(static_cast<int32_t>(v));
      }
      begin = end;
    }
    if (m.tets.empty()) fail_at(0, "no tetrahedra (VTK type 10): not a volume mesh");
    return m;
  }

 private:
  [[noreturn]] void fail_at(size_t at, const std::string& message) const {
    int64_t line = 1;
    const size_t stop = at < text_.size() ? at : text_.size();
    for (size_t i = 0; i < stop && (appended_ == 0 || i < appended_); ++i) line += text_[i] == '\n';
    if (appended_ != 0 && at >= appended_) {
      io_fail(path_ + ": byte " + std::to_string(at) + " (appended data): " + message);
    }
    io_fail(path_ + ":" + std::to_string(line) + ": " + message);
  }

  int32_t tag_value(double v) const {
    if (!(v >= INT32_MIN && v <= INT32_MAX)) return 0;
    return static_cast<int32_t>(v);
  }

  const ArrayRef* find_cell_array(std::string_view name) const {
    for (const ArrayRef& a : cells_) {
      if (a.name == name) return &a;
    }
    return nullptr;
  }
  const ArrayRef* region_array() const {
    for (const char* name : {"region", "gmsh:physical", "CellEntityIds", "MaterialIds", "tag"}) {
      for (const ArrayRef& a : cell_data_) {
        if (a.name == name && a.components == 1) return &a;
      }
    }
    return nullptr;
  }

  Tag next_tag(size_t& p) const {
    Tag t;
    for (;;) {
      const size_t open = text_.find('<', p);
      if (open == std::string_view::npos) {
        p = text_.size();
        return t;
      }
      if (text_.compare(open, 4, "<!--") == 0) {
        const size_t close = text_.find("-->", open);
        if (close == std::string_view::npos) fail_at(open, "unterminated comment");
        p = close + 3;
        continue;
      }
      const size_t close = text_.find('>', open);
      if (close == std::string_view::npos) fail_at(open, "unterminated tag");
      t.begin = open;
      t.end = close + 1;
      std::string_view body = text_.substr(open + 1, close - open - 1);
      if (!body.empty() && body.back() == '/') body.remove_suffix(1);
      size_t name_end = 0;
      while (name_end < body.size() && body[name_end] != ' ' && body[name_end] != '\t' &&
             body[name_end] != '\n' && body[name_end] != '\r') {
        ++name_end;
      }
      t.name = body.substr(0, name_end);
      t.attrs = body.substr(name_end);
      p = close + 1;
      return t;
    }
  }

  int64_t int_attr(const Tag& t, std::string_view key) const {
    const std::string_view v = attribute(t.attrs, key);
    if (v.empty()) return -1;
    detail::TextReader r(path_, v);
    const int64_t n = r.parse_int(v, std::string(key).c_str());
    if (n < 0 || n > INT32_MAX) fail_at(t.begin, std::string(key) + " out of range");
    return n;
  }

  void scan() {
    size_t p = 0;
    std::string_view section;
    while (p < text_.size()) {
      const Tag t = next_tag(p);
      if (t.name.empty()) break;
      if (t.name == "VTKFile") {
        seen_file_ = true;
        if (attribute(t.attrs, "type") != "UnstructuredGrid") {
          fail_at(t.begin,
                  "VTKFile type " + quote(attribute(t.attrs, "type")) + " is not UnstructuredGrid");
        }
        big_endian_ = attribute(t.attrs, "byte_order") == "BigEndian";
        const std::string_view header = attribute(t.attrs, "header_type");
        header_size_ = header == "UInt64" ? 8 : 4;
        if (!header.empty() && header != "UInt64" && header != "UInt32") {
          fail_at(t.begin, "header_type " + quote(header) + " not supported");
        }
        const std::string_view compressor = attribute(t.attrs, "compressor");
        if (!compressor.empty()) {
          if (compressor != "vtkZLibDataCompressor") {
            fail_at(t.begin, "compressor " + quote(compressor) +
                                 " not supported (only vtkZLibDataCompressor)");
          }
          compressed_ = true;
        }
      } else if (t.name == "Piece") {
        if (num_points_ >= 0) fail_at(t.begin, "more than one Piece is not supported");
        num_points_ = int_attr(t, "NumberOfPoints");
        num_cells_ = int_attr(t, "NumberOfCells");
      } else if (t.name == "Points" || t.name == "Cells" || t.name == "CellData" ||
                 t.name == "PointData") {
        section = t.name;
      } else if (!t.name.empty() && t.name[0] == '/' && t.name.substr(1) == section) {
        section = {};
      } else if (t.name == "DataArray") {
        ArrayRef a;
        a.tag_at = t.begin;
        a.type = attribute(t.attrs, "type");
        a.name = attribute(t.attrs, "Name");
        a.format = attribute(t.attrs, "format");
        const int64_t nc = int_attr(t, "NumberOfComponents");
        a.components = nc < 0 ? 1 : static_cast<int>(nc > 64 ? 65 : nc);
        if (a.components < 1 || a.components > 64) fail_at(t.begin, "bad NumberOfComponents");
        if (a.format == "appended") {
          a.offset = int_attr(t, "offset");
          if (a.offset < 0) fail_at(t.begin, "appended DataArray without offset");
        } else if (text_[t.end - 2] != '/') {
          const size_t close = text_.find("</DataArray>", t.end);
          if (close == std::string_view::npos) fail_at(t.begin, "DataArray not closed");
          a.content_begin = t.end;
          a.content_end = close;
          p = close + 12;
        }
        if (section == "Points") {
          points_ = a;
        } else if (section == "Cells") {
          cells_.push_back(a);
        } else if (section == "CellData") {
          cell_data_.push_back(a);
        }
      } else if (t.name == "AppendedData") {
        const std::string_view encoding = attribute(t.attrs, "encoding");
        if (encoding != "raw" && encoding != "base64") {
          fail_at(t.begin, "AppendedData encoding " + quote(encoding) + " not supported");
        }
        appended_base64_ = encoding == "base64";
        const size_t underscore = text_.find('_', t.end);
        if (underscore == std::string_view::npos) fail_at(t.begin, "AppendedData without '_'");
        appended_ = underscore + 1;
        break;  // raw bytes follow: no more tags to scan
      }
    }
  }

  // Base64 decoding that restarts after '=' padding: VTK encodes headers and data as
  // separate streams. Stops at '<' or at the end; other characters outside the alphabet
  // are an error, whitespace is skipped.
  std::string base64(size_t begin, size_t end, size_t tag_at, size_t max_bytes) const {
    std::string out;
    uint32_t acc = 0;
    int bits = 0;
    for (size_t i = begin; i < end && out.size() < max_bytes; ++i) {
      const char c = text_[i];
      int v;
      if (c >= 'A' && c <= 'Z') {
        v = c - 'A';
      } else if (c >= 'a' && c <= 'z') {
        v = c - 'a' + 26;
      } else if (c >= '0' && c <= '9') {
        v = c - '0' + 52;
      } else if (c == '+') {
        v = 62;
      } else if (c == '/') {
        v = 63;
      } else if (c == '=') {
        acc = 0;
        bits = 0;
        continue;
      } else if (c == ' ' || c == '\n' || c == '\r' || c == '\t') {
        continue;
      } else if (c == '<') {
        break;
      } else {
        fail_at(tag_at, "invalid base64 character " + quote(std::string_view(&c, 1)));
      }
      acc = (acc << 6) | static_cast<uint32_t>(v);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back(static_cast<char>((acc >> bits) & 0xff));
      }
    }
    return out;
  }

  // The raw bytes of an array: `expected` values of the array's type after the header.
  std::string array_bytes(const ArrayRef& a, uint64_t expected_bytes) const {
    std::string raw;
    if (a.offset >= 0) {
      if (appended_ == 0) fail_at(a.tag_at, "appended DataArray but no AppendedData");
      const size_t at = appended_ + static_cast<size_t>(a.offset);
      if (at > text_.size()) fail_at(a.tag_at, "appended offset beyond the end of the file");
      if (appended_base64_) {
        raw = base64(at, text_.size(), a.tag_at, SIZE_MAX);
      } else {
        raw.assign(text_.data() + at, text_.size() - at);
      }
    } else if (a.format == "binary") {
      raw = base64(a.content_begin, a.content_end, a.tag_at, SIZE_MAX);
    } else {
      fail_at(a.tag_at, "DataArray format " + quote(a.format) + " not supported");
    }
    detail::BinaryStream s(path_, raw, big_endian_);
    auto word = [&](const char* what) -> uint64_t {
      if (raw.size() - s.pos() < static_cast<size_t>(header_size_)) {
        fail_at(a.tag_at, std::string("array '") + std::string(a.name) + "': truncated " + what);
      }
      return header_size_ == 8 ? s.get<uint64_t>(what) : s.get<uint32_t>(what);
    };
    if (!compressed_) {
      const uint64_t n = word("header");
      if (n != expected_bytes || n > raw.size() - s.pos()) {
        fail_at(a.tag_at, "array '" + std::string(a.name) + "': header says " + std::to_string(n) +
                              " bytes, expected " + std::to_string(expected_bytes) + " and " +
                              std::to_string(raw.size() - s.pos()) + " are present");
      }
      return raw.substr(s.pos(), static_cast<size_t>(n));
    }
#ifdef TETMESH_HAVE_ZLIB
    const uint64_t blocks = word("block count");
    const uint64_t block_size = word("block size");
    const uint64_t last_size = word("last block size");
    if (blocks > (raw.size() - s.pos()) / static_cast<uint64_t>(header_size_)) {
      fail_at(a.tag_at, "array '" + std::string(a.name) + "': block count " +
                            std::to_string(blocks) + " exceeds the data");
    }
    std::vector<uint64_t> csize(static_cast<size_t>(blocks));
    uint64_t total_c = 0;
    for (uint64_t& c : csize) {
      c = word("compressed block size");
      total_c += c;
    }
    // Sizes are checked against the expected size before any of them sizes a buffer.
    const bool sizes_ok = blocks == 0 ? expected_bytes == 0
                                      : block_size > 0 && last_size <= block_size &&
                                            blocks - 1 <= expected_bytes / block_size;
    const uint64_t total = !sizes_ok || blocks == 0 ? 0
                                                    : (blocks - 1) * block_size +
                                                          (last_size == 0 ? block_size : last_size);
    if (!sizes_ok || total != expected_bytes || total_c > raw.size() - s.pos()) {
      fail_at(a.tag_at, "array '" + std::string(a.name) + "': compressed header says " +
                            std::to_string(total) + " bytes in " + std::to_string(total_c) +
                            ", expected " + std::to_string(expected_bytes));
    }
    std::string out;
    out.reserve(static_cast<size_t>(total));
    size_t at = s.pos();
    for (uint64_t b = 0; b < blocks; ++b) {
      const uint64_t want = b + 1 == blocks && last_size != 0 ? last_size : block_size;
      std::string block(static_cast<size_t>(want), '\0');
      uLongf got = static_cast<uLongf>(want);
      const int rc = uncompress(reinterpret_cast<Bytef*>(block.data()), &got,
                                reinterpret_cast<const Bytef*>(raw.data() + at),
                                static_cast<uLong>(csize[static_cast<size_t>(b)]));
      if (rc != Z_OK || got != want) {
        fail_at(a.tag_at, "array '" + std::string(a.name) + "': zlib block " + std::to_string(b) +
                              " does not decompress to " + std::to_string(want) + " bytes");
      }
      out += block;
      at += static_cast<size_t>(csize[static_cast<size_t>(b)]);
    }
    return out;
#else
    fail_at(a.tag_at, "compressed data: this library was built without zlib");
#endif
  }

  // Values as doubles (exact for every integer a mesh id can be).
  std::vector<double> decode(const ArrayRef& a, uint64_t count) const {
    const Scalar sc = scalar_of(a.type);
    if (sc.size == 0) fail_at(a.tag_at, "DataArray type " + quote(a.type) + " not supported");
    const uint64_t values = count;  // callers count components in
    // Every count is bounded by the file: a compressed byte expands at most 1032 times.
    const uint64_t limit = (compressed_ ? 1032 : 1) * static_cast<uint64_t>(text_.size()) + 64;
    if (values * static_cast<uint64_t>(sc.size) > limit) {
      fail_at(a.tag_at, "array '" + std::string(a.name) + "': " + std::to_string(values) +
                            " values cannot fit in the file");
    }
    std::vector<double> out;
    if (a.format == "ascii") {
      const std::string_view body = text_.substr(a.content_begin, a.content_end - a.content_begin);
      int64_t line = 1;
      for (size_t i = 0; i < a.content_begin; ++i) line += text_[i] == '\n';
      detail::TextReader r(path_, body, false, line);
      const int32_t n = r.check_count(static_cast<int64_t>(values), 1, "DataArray");
      out.resize(static_cast<size_t>(n));
      for (double& v : out) v = r.read_double(("DataArray '" + std::string(a.name) + "'").c_str());
      return out;
    }
    const std::string bytes = array_bytes(a, values * static_cast<uint64_t>(sc.size));
    detail::BinaryStream s(path_, bytes, big_endian_);
    out.resize(static_cast<size_t>(values));
    for (double& v : out) {
      if (sc.is_float) {
        v = sc.size == 8 ? s.get<double>("value") : static_cast<double>(s.get<float>("value"));
      } else if (sc.is_signed) {
        v = sc.size == 8   ? static_cast<double>(s.get<int64_t>("value"))
            : sc.size == 4 ? s.get<int32_t>("value")
            : sc.size == 2 ? s.get<int16_t>("value")
                           : s.get<int8_t>("value");
      } else {
        v = sc.size == 8   ? static_cast<double>(s.get<uint64_t>("value"))
            : sc.size == 4 ? s.get<uint32_t>("value")
            : sc.size == 2 ? s.get<uint16_t>("value")
                           : s.get<uint8_t>("value");
      }
    }
    return out;
  }

  const std::string& path_;
  std::string_view text_;
  bool seen_file_ = false, big_endian_ = false, compressed_ = false, appended_base64_ = false;
  int header_size_ = 4;
  int64_t num_points_ = -1, num_cells_ = -1;
  size_t appended_ = 0;  // first byte of the appended data, 0 if none
  ArrayRef points_;
  std::vector<ArrayRef> cells_, cell_data_;
};

}  // namespace

MeshData detail::parse_vtu(const std::string& path, std::string_view text) {
  return out_of_memory_as_error(path, [&] { return VtuReader(path, text).read(); });
}

MeshData read_vtu(const std::string& path) {
  return detail::out_of_memory_as_error(
      path, [&] { return detail::parse_vtu(path, detail::read_file(path)); });
}

}  // namespace tetmesh::io
