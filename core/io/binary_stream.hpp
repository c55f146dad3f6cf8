// Internal to core/io: a bounds-checked cursor over binary file bytes in a given byte order,
// whose messages name the file and the byte offset (Gmsh binary, AFLR3 .b8/.lb8).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "io/text_reader.hpp"

namespace tetmesh::io::detail {

inline bool host_is_big_endian() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 0;
}

inline std::string lower_case(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

class BinaryStream {
 public:
  BinaryStream(const std::string& path, std::string_view bytes, bool big_endian, size_t pos = 0)
      : path_(path), bytes_(bytes), pos_(pos), swap_(big_endian != host_is_big_endian()) {}

  size_t pos() const { return pos_; }
  void seek(size_t pos) { pos_ = pos; }
  size_t remaining() const { return pos_ <= bytes_.size() ? bytes_.size() - pos_ : 0; }
  void set_swap(bool swap) { swap_ = swap; }

  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes_.data() + pos_, sizeof(T));
    if (swap_) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) {
        const unsigned char t = b[i];
        b[i] = b[sizeof(T) - 1 - i];
        b[sizeof(T) - 1 - i] = t;
      }
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  int32_t i32(const char* what) { return get<int32_t>(what); }
  // An unsigned 64-bit count (Gmsh's size_t) that must fit in int64.
  int64_t u64(const char* what) {
    const size_t at = pos_;
    const uint64_t v = get<uint64_t>(what);
    if (v > static_cast<uint64_t>(INT64_MAX)) fail_at(at, std::string(what) + ": value too big");
    return static_cast<int64_t>(v);
  }
  double f64(const char* what) {
    const size_t at = pos_;
    const double v = get<double>(what);
    if (!std::isfinite(v)) fail_at(at, std::string(what) + ": non-finite value");
    return v;
  }
  void skip(uint64_t n, const char* what) {
    need(n, what);
    pos_ += static_cast<size_t>(n);
  }

  // The next n bytes must exist: a count read from the file is validated this way before
  // anything is allocated for it.
  void need(uint64_t n, const char* what) const {
    if (n > remaining()) {
      fail(std::string(what) + ": needs " + std::to_string(n) + " bytes but only " +
           std::to_string(remaining()) + " remain (file truncated?)");
    }
  }

  std::string where() const { return where_at(pos_); }
  std::string where_at(size_t at) const { return path_ + ": byte " + std::to_string(at); }
  [[noreturn]] void fail(const std::string& message) const { fail_at(pos_, message); }
  [[noreturn]] void fail_at(size_t at, const std::string& message) const {
    io_fail(where_at(at) + ": " + message);
  }

 private:
  const std::string& path_;
  std::string_view bytes_;
  size_t pos_;
  bool swap_;
};

}  // namespace tetmesh::io::detail
