// Tests of the text reader's integer fast path and the text writer's own buffer: both must
// give what the general parser and std::to_chars into a std::string give.
#include "io/text_reader.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <string>

namespace tetmesh::io::detail {
namespace {

std::string message_of_reading(const std::string& text) {
  const std::string path = "in.txt";
  TextReader r(path, text);
  try {
    r.read_int("value");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(TextReader, PlainDigitRunsReadLikeTheGeneralParser) {
  const std::string path = "in.txt";
  const std::string text =
      "  007\t+5 -3 123456789012345678 1234567890123456789 12#comment\n 0\r\n9";
  TextReader r(path, text);
  EXPECT_EQ(r.read_int("a"), 7);
  EXPECT_EQ(r.read_int("b"), 5);
  EXPECT_EQ(r.read_int("c"), -3);
  EXPECT_EQ(r.read_int("d"), 123456789012345678);   // 18 digits: the fast path's longest
  EXPECT_EQ(r.read_int("e"), 1234567890123456789);  // 19 digits: the general path
  EXPECT_EQ(r.read_int("f"), 12);                   // ends at a comment
  EXPECT_EQ(r.line(), 1);
  EXPECT_FALSE(r.more_on_line());
  EXPECT_EQ(r.read_int("g"), 0);
  EXPECT_EQ(r.line(), 2);
  EXPECT_EQ(r.read_int("h"), 9);  // ends at the end of the text
  EXPECT_EQ(r.line(), 3);
}

TEST(TextReader, MalformedAndHugeIntegersFailWithTheGeneralMessages) {
  EXPECT_EQ(message_of_reading("\n 12x"), "in.txt:2: value: expected an integer, got '12x'");
  EXPECT_EQ(message_of_reading("12.0"), "in.txt:1: value: expected an integer, got '12.0'");
  EXPECT_EQ(message_of_reading("99999999999999999999"),
            "in.txt:1: value: integer '99999999999999999999' out of range");
  EXPECT_EQ(message_of_reading("  "), "in.txt:1: value: unexpected end of file (file truncated?)");
}

TEST(TextWriter, GrowsPastItsReserveAndKeepsEveryByte) {
  TextWriter w;
  w.reserve(3);
  std::string expected;
  for (int i = 0; i < 2000; ++i) {
    const double x = i * 0.1 - 7e-300 * i;
    w.put_int(-i).put(' ').put_double(x).put(" end\n");
    char buf[32];
    expected.append(buf, std::to_chars(buf, buf + sizeof buf, static_cast<int64_t>(-i)).ptr);
    expected += ' ';
    expected.append(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
    expected += " end\n";
  }
  EXPECT_EQ(w.str(), expected);
}

}  // namespace
}  // namespace tetmesh::io::detail
