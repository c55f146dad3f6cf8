// VTK .vtu reading: our own writer's output, and files laid out as VTK/ParaView write them
// (inline base64, appended raw or base64, UInt32/UInt64 headers, zlib compression, either
// byte order), mixed tets and triangles with a region array, and bad input.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/io_test_util.hpp"

namespace tetmesh::io::test {
namespace {

using VtuRead = IoTest;

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

struct Layout {
  std::string mode = "binary";  // ascii, binary, appended-raw, appended-base64
  bool uint64_header = true;
  bool compressed = false;
  bool big_endian = false;
};

// A tiny grid: one tet and one of its faces as a triangle, region 4 and tag 9.
class VtuBuilder {
 public:
  explicit VtuBuilder(Layout l) : l_(l) {}

  std::string build() {
    std::string body;
    body += "<?xml version=\"1.0\"?>\n<!-- written by a test -->\n";
    body += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
    body += l_.big_endian ? "BigEndian" : "LittleEndian";
    body += std::string("\" header_type=\"") + (l_.uint64_header ? "UInt64" : "UInt32") + "\"";
    if (l_.compressed) body += " compressor=\"vtkZLibDataCompressor\"";
    body += ">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">\n<Points>\n";
    const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.1, 0.2, 1.0 / 3.0};
    body += array("Float64", "Points", 3, values<double>(xyz, 12));
    body += "</Points>\n<Cells>\n";
    const int64_t conn[] = {0, 1, 2, 3, 0, 2, 1};
    const int64_t offs[] = {4, 7};
    const uint8_t types[] = {10, 5};
    body += array("Int64", "connectivity", 1, values<int64_t>(conn, 7));
    body += array("Int64", "offsets", 1, values<int64_t>(offs, 2));
    body += array("UInt8", "types", 1, values<uint8_t>(types, 2));
    body += "</Cells>\n<CellData>\n";
    const float quality[] = {0.5f, 0.25f};
    const int32_t phys[] = {4, 9};
    body += array("Float32", "quality", 1, values<float>(quality, 2));
    body += array("Int32", "gmsh:physical", 1, values<int32_t>(phys, 2));
    body += "</CellData>\n</Piece>\n</UnstructuredGrid>\n";
    if (l_.mode == "appended-raw") body += "<AppendedData encoding=\"raw\">\n_" + appended_ + "\n";
    if (l_.mode == "appended-base64") {
      body += "<AppendedData encoding=\"base64\">\n_" + appended_ + "\n";
    }
    if (l_.mode.rfind("appended", 0) == 0) body += "</AppendedData>\n";
    return body + "</VTKFile>\n";
  }

 private:
  template <typename T>
  std::vector<std::string> values(const T* v, size_t n) {
    std::vector<std::string> out;
    for (size_t i = 0; i < n; ++i) out.push_back(raw(v[i]));
    return out;
  }
  template <typename T>
  std::string raw(T v) const {
    std::string b(sizeof(T), '\0');
    std::memcpy(b.data(), &v, sizeof(T));
    if (l_.big_endian) std::reverse(b.begin(), b.end());
    return b;
  }
  std::string word(uint64_t v) const {
    return l_.uint64_header ? raw<uint64_t>(v) : raw<uint32_t>(static_cast<uint32_t>(v));
  }

  std::string array(const char* type, const char* name, int comps,
                    const std::vector<std::string>& items) {
    std::string head = std::string("<DataArray type=\"") + type + "\" Name=\"" + name +
                       "\" NumberOfComponents=\"" + std::to_string(comps) + "\"";
    if (l_.mode == "ascii") {
      std::string text;
      for (const std::string& item : items) {
        std::string host = item;
        if (l_.big_endian) std::reverse(host.begin(), host.end());
        text += " " + ascii_of(type, host);
      }
      return head + " format=\"ascii\">\n" + text + "\n</DataArray>\n";
    }
    std::string data;
    for (const std::string& item : items) data += item;
    std::string header;
    std::string payload;
    if (l_.compressed) {
      // Blocks of 16 bytes, so that arrays span several blocks.
      const size_t block = 16;
      std::vector<std::string> parts;
      for (size_t at = 0; at < data.size(); at += block) {
        const std::string part = data.substr(at, block);
        uLongf n = compressBound(part.size());
        std::string c(n, '\0');
        compress(reinterpret_cast<Bytef*>(c.data()), &n,
                 reinterpret_cast<const Bytef*>(part.data()), part.size());
        c.resize(n);
        parts.push_back(c);
      }
      header = word(parts.size()) + word(block) + word(data.size() % block);
      for (const std::string& p : parts) {
        header += word(p.size());
        payload += p;
      }
    } else {
      header = word(data.size());
      payload = data;
    }
    if (l_.mode == "binary") {
      const std::string encoded =
          l_.compressed ? base64(header) + base64(payload) : base64(header + payload);
      return head + " format=\"binary\">\n" + encoded + "\n</DataArray>\n";
    }
    const size_t offset = appended_.size();
    appended_ += l_.mode == "appended-raw" ? header + payload : base64(header) + base64(payload);
    return head + " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
  }

  static std::string ascii_of(const char* type, const std::string& b) {
    const std::string t = type;
    if (t == "Float64") return std::to_string(get<double>(b));
    if (t == "Float32") return std::to_string(get<float>(b));
    if (t == "Int64") return std::to_string(get<int64_t>(b));
    if (t == "Int32") return std::to_string(get<int32_t>(b));
    return std::to_string(get<uint8_t>(b));
  }
  template <typename T>
  static T get(const std::string& b) {
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }

  Layout l_;
  std::string appended_;
};

void expect_tiny(const MeshData& m) {
  EXPECT_EQ(m.xyz.size(), 12u);
  EXPECT_NEAR(m.xyz[11], 1.0 / 3.0, 1e-6);  // ascii layouts print 6 digits
  EXPECT_EQ(m.tets, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(m.tet_refs, (std::vector<int32_t>{4}));
  EXPECT_EQ(m.tris, (std::vector<int32_t>{0, 2, 1}));
  EXPECT_EQ(m.tri_tags, (std::vector<int32_t>{9}));
  expect_valid_mesh(m);
}

TEST_F(VtuRead, EveryLayoutVtkWrites) {
  for (const char* mode : {"ascii", "binary", "appended-raw", "appended-base64"}) {
    for (const bool u64 : {false, true}) {
      for (const bool zlib : {false, true}) {
        for (const bool big : {false, true}) {
          if (std::string(mode) == "ascii" && zlib) continue;
          SCOPED_TRACE(std::string(mode) + (u64 ? " UInt64" : " UInt32") + (zlib ? " zlib" : "") +
                       (big ? " big-endian" : ""));
          const std::string text = VtuBuilder({mode, u64, zlib, big}).build();
          expect_tiny(read_mesh(write("t.vtu", text)));
        }
      }
    }
  }
}

TEST_F(VtuRead, ReadsWhatWeWrite) {
  // Our writer puts subnormals and huge values in base64: they come back bit-exactly.
  const MeshData m = sample_mesh();
  write_vtu(path("s.vtu"), m, {{"wcn", {1.5, 2.5}}});
  const MeshData back = read_vtu(path("s.vtu"));
  ASSERT_EQ(back.xyz.size(), m.xyz.size());
  EXPECT_EQ(0, std::memcmp(back.xyz.data(), m.xyz.data(), m.xyz.size() * sizeof(double)));
  EXPECT_EQ(back.tets, m.tets);
  EXPECT_EQ(back.tet_refs, m.tet_refs);
  EXPECT_TRUE(back.tris.empty());
  // An all-ASCII mesh of ours, through the dispatch.
  const MeshData cube = read_mesh(repo_data("formats/cube_two_regions_v41.msh"));
  write_mesh(path("c.vtu"), cube);
  const MeshData c = read_mesh(path("c.vtu"));
  EXPECT_EQ(c.xyz, cube.xyz);
  EXPECT_EQ(c.tets, cube.tets);
  EXPECT_EQ(c.tet_refs, cube.tet_refs);
}

TEST_F(VtuRead, BadInputNamesFileAndLine) {
  std::string good = VtuBuilder({"ascii", true, false, false}).build();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  std::string p = write("a.vtu", with(" 0 1 2 3 0 2 1", " 0 1 2 3 0 2 7"));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), p + ":12: cell 1: point id 7");
  p = write("b.vtu", with(" 10 5\n", " 12 5\n"));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), "cell 0: VTK type 12 with 4 nodes");
  p = write("c.vtu", with("NumberOfPoints=\"4\"", "NumberOfPoints=\"900000000\""));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), p + ":7: array 'Points': 2700000000 values");
  p = write("d.vtu", with(" 4 7\n", " 4 99\n"));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), p + ":12: DataArray: count 99 needs");
  p = write("e.vtu", with("UnstructuredGrid\" version", "PolyData\" version"));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), p + ":3: VTKFile type 'PolyData'");
  good = VtuBuilder({"binary", true, false, false}).build();
  const size_t at = good.find("format=\"binary\">\n") + 17;
  p = write("f.vtu", good.substr(0, at) + "AAA$" + good.substr(at + 4));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), "invalid base64 character '$'");
  good = VtuBuilder({"appended-raw", true, true, false}).build();
  p = write("g.vtu", good.substr(0, good.size() - 60));
  EXPECT_CONTAINS(error_of([&] { read_vtu(p); }), p + ":");
}

}  // namespace
}  // namespace tetmesh::io::test
