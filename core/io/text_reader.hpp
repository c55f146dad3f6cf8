// Internal to core/io: whole-file buffers, a token reader that keeps line numbers, and a
// string builder for fast text output. Not part of the public API.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

#include "common/status.hpp"

namespace tetmesh::io::detail {

[[noreturn]] inline void io_fail(const std::string& message) {
  throw Error(Status::kIoError, message);
}

// Whole file as bytes; throws kIoError naming the path and the OS error.
std::string read_file(const std::string& path);
// Writes (truncates) the file; throws kIoError naming the path and the OS error.
void write_file(const std::string& path, std::string_view data);
bool file_exists(const std::string& path);
// True for an existing regular file (not a directory, device, FIFO or socket).
bool is_regular_file(const std::string& path);

// ASCII case-insensitive comparison for keywords.
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

// Token as 'text' for messages: at most 40 bytes, control bytes shown as '?', since
// garbage input can hold anything.
std::string quote(std::string_view token);

// Whitespace-separated tokens of an in-memory text with '#' comments (optional) and the
// 1-based line of every token, for "path:line: what" messages.
class TextReader {
 public:
  // first_line: the line of text[0] in the file, when text is a part of it.
  TextReader(const std::string& path, std::string_view text, bool hash_comments = true,
             int64_t first_line = 1)
      : line_(first_line),
        token_line_(first_line),
        path_(path),
        begin_(text.data()),
        p_(text.data()),
        end_(text.data() + text.size()),
        comments_(hash_comments) {}

  const std::string& path() const { return path_; }
  // Byte offset of the cursor, and a jump over binary data embedded in a text file (Gmsh);
  // lines are not counted across the jump.
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  void seek(size_t offset) {
    const size_t size = static_cast<size_t>(end_ - begin_);
    p_ = begin_ + (offset < size ? offset : size);
  }
  // The rest of the current line without its newline (and '\r'); the cursor moves to the
  // newline.
  std::string_view rest_of_line() {
    const char* b = p_;
    while (p_ < end_ && *p_ != '\n') ++p_;
    const char* e = p_;
    if (e > b && e[-1] == '\r') --e;
    return {b, static_cast<size_t>(e - b)};
  }
  // Moves past the end of the current line (the newline included), for binary data that
  // starts on the next byte.
  void skip_past_newline() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  int64_t line() const { return token_line_; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

  // Skips blanks, newlines and comments; false at end of input.
  bool skip_blank() {
    while (p_ < end_) {
      const char c = *p_;
      if (c == '\n') {
        ++line_;
        ++p_;
      } else if (is_space(c)) {
        ++p_;
      } else if (c == '#' && comments_) {
        while (p_ < end_ && *p_ != '\n') ++p_;
      } else {
        return true;
      }
    }
    return false;
  }

  // Next token, empty at end of input.
  std::string_view token() {
    const bool more = skip_blank();
    token_line_ = line_;
    if (!more) return {};
    const char* begin = p_;
    while (p_ < end_ && !is_delimiter(*p_)) ++p_;
    return {begin, static_cast<size_t>(p_ - begin)};
  }

  std::string_view peek() {
    const char* p = p_;
    const int64_t line = line_, token_line = token_line_;
    const std::string_view t = token();
    p_ = p;
    line_ = line;
    token_line_ = token_line;
    return t;
  }

  // True if a token follows on the current line (for line-oriented formats).
  bool more_on_line() {
    while (p_ < end_) {
      const char c = *p_;
      if (c == '\n') return false;
      if (c == '#' && comments_) {
        while (p_ < end_ && *p_ != '\n') ++p_;
        return false;
      }
      if (!is_space(c)) return true;
      ++p_;
    }
    return false;
  }

  // Drops the rest of the current line (the newline itself is counted by skip_blank).
  void skip_line() {
    while (p_ < end_ && *p_ != '\n') ++p_;
  }

  int64_t read_int(const char* what) {
    // Fast path for the common case, a plain run of at most 18 digits (always fits in 64
    // bits) ending at a delimiter; anything else (signs, long or malformed tokens) takes the
    // general path below, which gives the same value or the same message.
    if (skip_blank()) {
      const char* p = p_;
      const char* const limit = end_ - p_ > 18 ? p_ + 18 : end_;
      uint64_t v = 0;
      while (p < limit && static_cast<unsigned char>(*p - '0') < 10)
        v = 10 * v + static_cast<unsigned>(*p++ - '0');
      if (p > p_ && (p == end_ || is_delimiter(*p))) {
        token_line_ = line_;
        p_ = p;
        return static_cast<int64_t>(v);
      }
    }
    const std::string_view t = token();
    if (t.empty()) fail_eof(what);
    return parse_int(t, what);
  }
  double read_double(const char* what) {
    const std::string_view t = token();
    if (t.empty()) fail_eof(what);
    return parse_double(t, what);
  }
  int32_t read_int32(const char* what) {
    const int64_t v = read_int(what);
    if (v < INT32_MIN || v > INT32_MAX) {
      fail(std::string(what) + ": value " + std::to_string(v) + " does not fit in 32 bits");
    }
    return static_cast<int32_t>(v);
  }
  // Same, but the value must be on the current line.
  int64_t read_int_on_line(const char* what) {
    if (!more_on_line()) fail_missing(what);
    return read_int(what);
  }
  double read_double_on_line(const char* what) {
    if (!more_on_line()) fail_missing(what);
    return read_double(what);
  }

  int64_t parse_int(std::string_view t, const char* what) const {
    const char* b = t.data();
    const char* e = b + t.size();
    if (b < e && *b == '+' && b + 1 < e && b[1] != '-') ++b;
    int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (ec == std::errc::result_out_of_range) {
      fail(std::string(what) + ": integer " + quote(t) + " out of range");
    }
    if (ec != std::errc() || ptr != e) {
      fail(std::string(what) + ": expected an integer, got " + quote(t));
    }
    return v;
  }

  double parse_double(std::string_view t, const char* what) const {
    const char* b = t.data();
    const char* e = b + t.size();
    if (b < e && *b == '+' && b + 1 < e && b[1] != '-') ++b;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(b, e, v);
    if (ec == std::errc::result_out_of_range && ptr == e) {
      // Underflow is a valid tiny number, overflow is not: let strtod tell them apart.
      v = std::strtod(std::string(b, e).c_str(), nullptr);
    } else if (ec != std::errc() || ptr != e) {
      fail(std::string(what) + ": expected a number, got " + quote(t));
    }
    if (!std::isfinite(v)) fail(std::string(what) + ": non-finite value " + quote(t));
    return v;
  }

  // Validates a block count of items made of `numbers` numbers each against the bytes left,
  // so that a huge or negative count fails before anything is allocated. `line`: where the
  // count was read, if not at the last token.
  int32_t check_count(int64_t count, int numbers, const char* what, int64_t line = 0) const {
    if (line == 0) line = token_line_;
    if (count < 0) fail_at(line, std::string(what) + ": negative count " + std::to_string(count));
    if (count > INT32_MAX) {
      fail_at(line, std::string(what) + ": count " + std::to_string(count) + " exceeds 2^31-1");
    }
    // Each number takes at least one character and one separator.
    const uint64_t need = static_cast<uint64_t>(count) * static_cast<uint64_t>(2 * numbers);
    if (need > remaining() + 1) {
      fail_at(line, std::string(what) + ": count " + std::to_string(count) + " needs at least " +
                        std::to_string(need - 1) + " more bytes but only " +
                        std::to_string(remaining()) + " remain (file truncated?)");
    }
    return static_cast<int32_t>(count);
  }

  [[noreturn]] void fail(const std::string& message) const { fail_at(token_line_, message); }
  [[noreturn]] void fail_at(int64_t line, const std::string& message) const {
    io_fail(path_ + ":" + std::to_string(line) + ": " + message);
  }
  [[noreturn]] void fail_eof(const char* what) const {
    io_fail(path_ + ":" + std::to_string(line_) + ": " + what +
            ": unexpected end of file (file truncated?)");
  }
  [[noreturn]] void fail_missing(const char* what) const {
    io_fail(path_ + ":" + std::to_string(line_) + ": " + what + ": missing value on this line");
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
  }
  bool is_delimiter(char c) const { return c == '\n' || is_space(c) || (c == '#' && comments_); }

  int64_t line_;
  int64_t token_line_;
  const std::string& path_;
  const char* begin_;
  const char* p_;
  const char* end_;
  bool comments_;
};

// Appends numbers as text; doubles in the shortest form that reads back bit-exactly. Writes
// into a buffer it grows itself, so an append is a bounds check and a copy (std::string's
// append re-checked capacity and length through a generic replace on every call).
class TextWriter {
 public:
  void reserve(size_t n) {
    if (n > buffer_.size()) buffer_.resize(n);
  }
  TextWriter& put(std::string_view s) {
    std::memcpy(room(s.size()), s.data(), s.size());
    used_ += s.size();
    return *this;
  }
  TextWriter& put(char c) {
    *room(1) = c;
    ++used_;
    return *this;
  }
  TextWriter& put_int(int64_t v) {
    char* p = room(24);
    used_ = static_cast<size_t>(std::to_chars(p, p + 24, v).ptr - buffer_.data());
    return *this;
  }
  TextWriter& put_double(double v) {
    char* p = room(32);  // the shortest round-trip form of a double takes at most 24
    used_ = static_cast<size_t>(std::to_chars(p, p + 32, v).ptr - buffer_.data());
    return *this;
  }
  std::string_view str() const { return {buffer_.data(), used_}; }

 private:
  // At least n writable bytes at the end of the text.
  char* room(size_t n) {
    if (buffer_.size() - used_ < n) buffer_.resize(std::max(2 * buffer_.size(), used_ + n));
    return buffer_.data() + used_;
  }
  std::string buffer_;
  size_t used_ = 0;
};

}  // namespace tetmesh::io::detail
