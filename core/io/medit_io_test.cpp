// Medit .mesh / .meshb: round trips, tolerated variants and bad input.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "io/io_internal.hpp"
#include "io/io_test_util.hpp"
#include "io/mesh_io.hpp"

namespace tetmesh::io::test {
namespace {

using MeditAscii = IoTest;
using MeditBinary = IoTest;

constexpr const char* kSmall =
    "MeshVersionFormatted 2\n"  // line 1
    "Dimension 3\n"
    "Vertices\n"
    "4\n"
    "0 0 0 1\n"  // line 5
    "1 0 0 1\n"
    "0 1 0 1\n"
    "0 0 1 1\n"
    "Tetrahedra\n"
    "1\n"  // line 10
    "1 2 3 4 5\n"
    "End\n";

struct BadCase {
  const char* name;
  std::string text;
  std::string expected;  // after "path:"
};

TEST_F(MeditAscii, RoundTripIsBitExact) {
  const MeshData m = sample_mesh();
  write_mesh(path("a.mesh"), m);
  expect_same_mesh(m, read_mesh(path("a.mesh")));
}

TEST_F(MeditAscii, EmptyRefsAreWrittenAsZero) {
  MeshData m = sample_mesh();
  m.tet_refs.clear();
  m.tri_tags.clear();
  m.fixed_nodes.clear();
  write_mesh(path("a.mesh"), m);
  const MeshData r = read_mesh(path("a.mesh"));
  EXPECT_EQ(r.tet_refs, std::vector<int32_t>(2, 0));
  EXPECT_EQ(r.tri_tags, std::vector<int32_t>(2, 0));
  EXPECT_TRUE(r.fixed_nodes.empty());
}

TEST_F(MeditAscii, SmallFile) {
  const MeshData m = read_mesh(write("s.mesh", kSmall));
  EXPECT_EQ(m.xyz, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{5}));
  EXPECT_TRUE(m.tris.empty());
  EXPECT_TRUE(m.tri_tags.empty());
}

TEST_F(MeditAscii, TokensSplitAcrossLinesCommentsAndSkippedBlocks) {
  const std::string text =
      "# leading comment\n"
      "MeshVersionFormatted\n1\n"
      "Dimension\n  3   # trailing comment\n"
      "Corners 2 1 2\n"
      "Vertices 4\n0 0 0 1 1 0 0 1\n0 1\n0 1 0 0 1\r\n1\n"
      "Edges\n2\n1 2 0\n2 3 0\n"
      "Normals 1 0.0 0.0 1.0 NormalAtVertices 1 1 1\n"
      "SomethingUnknown 3 1 2 3 4.5e-3\n"
      "AngleOfCornerBound 45\n"
      "tetrahedra\n1\n1\n2\n3\n4\n7\n"
      "Triangles 2 1 2 3 11 1 2 4 12\n"
      "RequiredVertices 2 4 1\n"
      "Ridges 0\n";  // no End: tolerated
  const MeshData m = read_mesh(write("split.mesh", text));
  EXPECT_EQ(m.xyz.size(), 12u);
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{7}));
  EXPECT_EQ(m.tris, (std::vector<int32_t>{0, 1, 2, 0, 1, 3}));
  EXPECT_EQ(m.tri_tags, (std::vector<int32_t>{11, 12}));
  EXPECT_EQ(m.fixed_nodes, (std::vector<int32_t>{3, 0}));
}

TEST_F(MeditAscii, ElementsBeforeVertices) {
  const std::string ok =
      "MeshVersionFormatted 2\nDimension 3\nTetrahedra\n1\n1 2 3 4 0\n"
      "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n";
  EXPECT_EQ(read_mesh(write("late.mesh", ok)).tets, (std::vector<int32_t>{0, 1, 2, 3}));
  const std::string bad =
      "MeshVersionFormatted 2\nDimension 3\nTetrahedra\n1\n1 2 3 5 0\n"
      "Vertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n";
  const std::string p = write("late_bad.mesh", bad);
  const std::string msg = error_of([&] { read_mesh(p); });
  EXPECT_CONTAINS(msg, p + ":3: Tetrahedra: node index 5 out of range [1, 4]");
}

TEST_F(MeditAscii, BadInputNamesFileAndLine) {
  const std::string small = kSmall;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = small;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const BadCase cases[] = {
      {"empty", "", "1: empty file, expected MeshVersionFormatted"},
      {"comments_only", "# nothing\n\n", "3: empty file"},
      {"wrong_header", "MeshVersion 2\n", "1: expected MeshVersionFormatted, got 'MeshVersion'"},
      {"bad_version", replace("Formatted 2", "Formatted 7"), "1: MeshVersionFormatted 7"},
      {"dimension2", replace("Dimension 3", "Dimension 2"), "2: Dimension 2 not supported"},
      {"out_of_range", replace("1 2 3 4 5", "1 2 3 9001 5"),
       "11: Tetrahedra: node index 9001 out of range [1, 4] (tetrahedron 1)"},
      {"zero_index", replace("1 2 3 4 5", "0 2 3 4 5"), "11: Tetrahedra: node index 0"},
      {"negative_index", replace("1 2 3 4 5", "1 -2 3 4 5"), "11: Tetrahedra: node index -2"},
      {"nan", replace("1 0 0 1\n", "1 nan 0 1\n"), "6: Vertices: non-finite value 'nan'"},
      {"inf", replace("1 0 0 1\n", "1 -inf 0 1\n"), "6: Vertices: non-finite value '-inf'"},
      {"overflow", replace("1 0 0 1\n", "1 1e999 0 1\n"), "6: Vertices: non-finite"},
      {"garbage_number", replace("0 1 0 1", "0 1x 0 1"),
       "7: Vertices: expected a number, got '1x'"},
      {"float_index", replace("1 2 3 4 5", "1 2.5 3 4 5"),
       "11: Tetrahedra: expected an integer, got '2.5'"},
      {"negative_count", replace("Tetrahedra\n1", "Tetrahedra\n-1"),
       "10: Tetrahedra: negative count -1"},
      {"huge_count", replace("Vertices\n4", "Vertices\n2000000000"),
       "4: Vertices: count 2000000000 needs at least"},
      {"giant_count", replace("Vertices\n4", "Vertices\n99999999999999999999"),
       "4: Vertices: integer '99999999999999999999' out of range"},
      {"truncated", small.substr(0, small.find("0 0 1 1")),
       "4: Vertices: count 4 needs at least 31 more bytes but only 25 remain (file truncated?)"},
      {"truncated_eof", small.substr(0, small.find("5\nEnd")) + "# cut\n",
       "12: Tetrahedra: unexpected end of file (file truncated?)"},
      {"truncated_count", replace("Tetrahedra\n1", "Tetrahedra\n3"), "10: Tetrahedra: count 3"},
      {"duplicate", replace("End", "Vertices 0"), "12: duplicate Vertices section"},
      {"stray_number", replace("End", "17"), "12: expected a keyword, got '17'"},
      {"ref_too_big", replace("1 2 3 4 5", "1 2 3 4 5000000000"), "11: Tetrahedra: value"},
      {"no_tets", small.substr(0, small.find("Tetrahedra")) + "End\n", " no Tetrahedra section"},
      {"no_vertices", "MeshVersionFormatted 1\nDimension 3\nEnd\n", " no Vertices section"},
      {"binary_garbage", std::string("\x01\0\0\0\x02\0\0\0\x03\xff", 10),
       "1: expected MeshVersionFormatted, got '" + std::string(10, '?') + "'"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string p = write(std::string(c.name) + ".mesh", c.text);
    const std::string msg = error_of([&] { read_mesh(p); });
    EXPECT_CONTAINS(msg, p + ":" + c.expected);
  }
}

TEST_F(MeditAscii, MissingFileNamesPath) {
  const std::string p = path("missing.mesh");
  EXPECT_CONTAINS(error_of([&] { read_mesh(p); }), "cannot open '" + p + "'");
}

TEST_F(MeditAscii, EveryTruncationFailsCleanly) {
  write_mesh(path("full.mesh"), sample_mesh());
  const std::string full = slurp(path("full.mesh"));
  for (size_t n = 0; n < full.size(); ++n) {
    try {
      // Cuts inside the last block may still parse (a missing End is tolerated).
      detail::parse_medit_ascii("cut.mesh", full.substr(0, n), true);
    } catch (const Error& e) {
      EXPECT_CONTAINS(std::string(e.what()), "cut.mesh:");
    }
  }
}

TEST_F(MeditAscii, RandomCorruptionNeverCrashes) {
  write_mesh(path("full.mesh"), sample_mesh());
  const std::string full = slurp(path("full.mesh"));
  std::mt19937 rng(42);
  const char junk[] = "0123456789-+.eE \n#xnan";
  for (int iter = 0; iter < 3000; ++iter) {
    std::string s = full;
    for (int k = 0; k < 3; ++k) s[rng() % s.size()] = junk[rng() % (sizeof junk - 1)];
    try {
      const MeshData m = detail::parse_medit_ascii("fuzz.mesh", s, true);
      for (int32_t id : m.tets) ASSERT_TRUE(id >= 0 && id < int32_t(m.xyz.size() / 3));
    } catch (const Error&) {
    }
  }
}

TEST_F(MeditBinary, RoundTripIsBitExact) {
  const MeshData m = sample_mesh();
  write_mesh(path("a.meshb"), m);
  expect_same_mesh(m, read_mesh(path("a.meshb")));
  // Version 2 header, native byte order, End record last.
  const std::string b = slurp(path("a.meshb"));
  int32_t head[2];
  std::memcpy(head, b.data(), 8);
  EXPECT_EQ(head[0], 1);
  EXPECT_EQ(head[1], 2);
  int32_t last[2];
  std::memcpy(last, b.data() + b.size() - 8, 8);
  EXPECT_EQ(last[0], 54);
  EXPECT_EQ(last[1], 0);
}

TEST_F(MeditBinary, AsciiToBinaryToAscii) {
  const MeshData m = sample_mesh();
  write_mesh(path("a.mesh"), m);
  write_mesh(path("b.meshb"), read_mesh(path("a.mesh")));
  write_mesh(path("c.mesh"), read_mesh(path("b.meshb")));
  EXPECT_EQ(slurp(path("a.mesh")), slurp(path("c.mesh")));
}

// Versions 1 to 4, both byte orders, with keywords to skip.
TEST_F(MeditBinary, AllVersionsAndByteOrders) {
  const MeshData m = sample_mesh();
  for (int version = 1; version <= 4; ++version) {
    for (bool swap : {false, true}) {
      SCOPED_TRACE("version " + std::to_string(version) + (swap ? " swapped" : ""));
      std::vector<double> xyz = m.xyz;
      xyz[3] = 1e30;  // fits in a float
      xyz[6] = 0.25;
      GmfBuilder g(version, swap);
      g.begin(3);
      g.i32(3);
      g.begin(5);  // Edges: skipped through the next-position field
      g.count(1);
      g.integer(1);
      g.integer(2);
      g.integer(0);
      g.vertices(xyz);
      g.begin(99);  // unknown keyword with some payload
      g.i64(-1);
      g.elements(8, 4, m.tets, m.tet_refs);
      g.elements(6, 3, m.tris, m.tri_tags);
      g.elements(15, 1, m.fixed_nodes, {});
      g.end();
      const std::string p = write("v.meshb", g.bytes());
      const MeshData r = read_mesh(p);
      ASSERT_EQ(r.xyz.size(), xyz.size());
      for (size_t i = 0; i < xyz.size(); ++i) {
        const double expect = version == 1 ? double(float(xyz[i])) : xyz[i];
        EXPECT_EQ(r.xyz[i], expect) << i;
      }
      EXPECT_EQ(r.tets, m.tets);
      EXPECT_EQ(r.tet_refs, m.tet_refs);
      EXPECT_EQ(r.tris, m.tris);
      EXPECT_EQ(r.tri_tags, m.tri_tags);
      EXPECT_EQ(r.fixed_nodes, m.fixed_nodes);
    }
  }
}

TEST_F(MeditBinary, BadInputNamesFileRecordAndByte) {
  const MeshData m = sample_mesh();
  auto build = [&](auto&& edit) {
    GmfBuilder g(2, false);
    g.begin(3);
    g.i32(3);
    edit(g);
    g.end();
    return g.bytes();
  };
  const std::string good = build([&](GmfBuilder& g) {
    g.vertices(m.xyz);
    g.elements(8, 4, m.tets, m.tet_refs);
  });
  // Header 8 bytes; Dimension record at 8; Vertices record at 20 (count at 28, data at 32,
  // 5 * 28 bytes); Tetrahedra record at 172 (count at 180, data at 184); End at 224.
  const BadCase cases[] = {
      {"empty", "", " header at byte 0: file truncated (0 bytes, no GMF header)"},
      {"code", std::string("\x07\0\0\0\x02\0\0\0", 8), " header at byte 0: not a binary"},
      {"version", std::string("\x01\0\0\0\x09\0\0\0", 8), " header at byte 4: unsupported GMF"},
      {"truncated", good.substr(0, good.size() - 30),
       " record 3 (keyword 8 Tetrahedra) at byte 176: next keyword position 224 beyond the end "
       "of the file at byte 202 (file truncated)"},
      {"truncated_last",
       [&] {
         GmfBuilder g(2, false);
         g.vertices(m.xyz);  // last record: next position 0
         return g.bytes().substr(0, 100);
       }(),
       " record 1 (keyword 4 Vertices) at byte 20: count 5 needs 140 bytes but only 80 are left "
       "(file truncated)"},
      {"truncated_keyword", good.substr(0, 22), " record 2 at byte 20: file truncated"},
      {"out_of_range", build([&](GmfBuilder& g) {
         g.vertices(m.xyz);
         g.elements(8, 4, {0, 1, 2, 9000}, {0});
       }),
       " record 3 (keyword 8 Tetrahedra) at byte 196: Tetrahedra: node index 9001 out of range "
       "[1, 5] (tetrahedron 1)"},
      {"negative_count", build([&](GmfBuilder& g) {
         g.begin(4);
         g.count(-3);
       }),
       " record 2 (keyword 4 Vertices) at byte 28: negative count -3"},
      {"huge_count", build([&](GmfBuilder& g) {
         g.begin(4);
         g.count(2000000000);
       }),
       " record 2 (keyword 4 Vertices) at byte 32: count 2000000000 needs 56000000000 bytes"},
      {"nan", build([&](GmfBuilder& g) {
         g.vertices({0, NAN, 0});
       }),
       " record 2 (keyword 4 Vertices) at byte 40: vertex 1 has a non-finite coordinate"},
      {"next_backwards",
       [&] {
         std::string s = good;
         const int32_t back = 8;
         std::memcpy(&s[24], &back, 4);
         return s;
       }(),
       " record 2 (keyword 4 Vertices) at byte 24: next keyword position 8 points before byte 28"},
      {"next_past_end",
       [&] {
         std::string s = good;
         const int32_t far = 1 << 30;
         std::memcpy(&s[24], &far, 4);
         return s;
       }(),
       " record 2 (keyword 4 Vertices) at byte 24: next keyword position 1073741824 beyond"},
      {"no_vertices", build([](GmfBuilder&) {}), " no Vertices keyword"},
      {"no_tets", build([&](GmfBuilder& g) { g.vertices(m.xyz); }), " no Tetrahedra keyword"},
      {"duplicate", build([&](GmfBuilder& g) {
         g.vertices(m.xyz);
         g.vertices(m.xyz);
       }),
       " record 3 (keyword 4 Vertices) at byte 172: duplicate Vertices keyword"},
      {"dimension",
       [&] {
         GmfBuilder g(2, false);
         g.begin(3);
         g.i32(2);
         g.end();
         return g.bytes();
       }(),
       " record 1 (keyword 3 Dimension) at byte 16: Dimension 2 not supported"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string p = write(std::string(c.name) + ".meshb", c.text);
    const std::string msg = error_of([&] { read_mesh(p); });
    EXPECT_CONTAINS(msg, p + ":" + c.expected);
  }
}

TEST_F(MeditBinary, EveryTruncationAndCorruptionFailsCleanly) {
  write_mesh(path("full.meshb"), sample_mesh());
  const std::string full = slurp(path("full.meshb"));
  for (size_t n = 0; n < full.size(); ++n) {
    EXPECT_CONTAINS(
        error_of([&] { detail::parse_medit_binary("cut.meshb", full.substr(0, n), true); }),
        "cut.meshb: ");
  }
  std::mt19937 rng(7);
  for (int iter = 0; iter < 5000; ++iter) {
    std::string s = full;
    for (int k = 0; k < 2; ++k) s[rng() % s.size()] = static_cast<char>(rng());
    try {
      const MeshData m = detail::parse_medit_binary("fuzz.meshb", s, true);
      for (int32_t id : m.tets) ASSERT_TRUE(id >= 0 && id < int32_t(m.xyz.size() / 3));
    } catch (const Error&) {
    }
  }
}

TEST_F(MeditBinary, WriteRejectsInconsistentMesh) {
  MeshData m = sample_mesh();
  m.tets[5] = 17;
  const std::string p = path("bad.meshb");
  const std::string msg = error_of([&] { write_mesh(p, m); }, Status::kInvalidArgument);
  EXPECT_CONTAINS(msg, "cannot write '" + p + "': tet 1: node index 17 out of range [0, 5)");
  m = sample_mesh();
  m.xyz[4] = NAN;
  EXPECT_CONTAINS(error_of([&] { write_mesh(path("bad.mesh"), m); }, Status::kInvalidArgument),
                  "node 1 has a non-finite coordinate");
  m = sample_mesh();
  m.tet_refs.push_back(1);
  EXPECT_CONTAINS(error_of([&] { write_mesh(path("bad.mesh"), m); }, Status::kInvalidArgument),
                  "tet_refs");
}

}  // namespace
}  // namespace tetmesh::io::test
