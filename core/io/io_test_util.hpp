// Test helpers for core/io: a per-test temporary directory, error-message capture, a sample
// mesh with awkward doubles and a builder for hand-made binary GMF files.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "io/mesh_io.hpp"
#include "mesh/tet_mesh.hpp"

namespace tetmesh::io::test {

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = ::testing::TempDir() + "/tetmesh_io_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string write(const std::string& name, const std::string& contents) const {
    const std::string p = path(name);
    std::ofstream(p, std::ios::binary) << contents;
    return p;
  }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  std::string dir_;
};

// Message of the tetmesh::Error that f throws; fails the test on no throw or another status.
template <typename F>
std::string error_of(F&& f, Status expected = Status::kIoError) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.status()), static_cast<int>(expected)) << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a tetmesh::Error: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no exception";
  return "";
}

inline bool contains(const std::string& s, const std::string& piece) {
  return s.find(piece) != std::string::npos;
}

#define EXPECT_CONTAINS(s, piece) EXPECT_TRUE(::tetmesh::io::test::contains(s, piece)) << (s)

// Two tets sharing a face, with coordinates that exercise exact round trips.
inline MeshData sample_mesh() {
  MeshData m;
  // Signed zero, a huge value, a subnormal and digits that need 17 significant figures.
  // clang-format off
  m.xyz = {0.1,           1.0 / 3.0,         -0.0,
           1e300,         2.0 / 3.0,         0.2,
           -2.5e-310,     1.0,               0.0,
           6.02214076e23, 3.141592653589793, 1e-17,
           0.30000000000000004, -7.0,        123456789.0123456789};
  // clang-format on
  m.tets = {0, 1, 2, 3, 1, 2, 3, 4};
  m.tet_refs = {3, -7};
  m.tris = {0, 1, 2, 1, 2, 4};
  m.tri_tags = {10, 20};
  m.fixed_nodes = {0, 4};
  return m;
}

// A small input committed to the repository (tests/data/<relative>).
inline std::string repo_data(const std::string& relative) {
  return std::string(TETMESH_TEST_DATA_DIR) + "/" + relative;
}
// A large input of the shared data directory (outside the repository).
inline std::string shared_data(const std::string& relative) {
  return std::string(TETMESH_SHARED_DATA_DIR) + "/" + relative;
}
inline bool file_present(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return in.good();
}

// The arrays make a valid TetMesh: tets positive and conforming, every boundary triangle a
// face of the mesh.
inline void expect_valid_mesh(const MeshData& m) {
  try {
    TetMesh mesh = TetMesh::from_arrays(m.xyz, m.tets, m.tet_refs);
    if (!m.tris.empty()) mesh.set_boundary_triangles(m.tris, m.tri_tags);
    const MeshCheck check = mesh.check();
    EXPECT_TRUE(check.ok) << check.message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a valid mesh: " << e.what();
  }
}

// Distinct values of a tag array, sorted.
inline std::vector<int32_t> distinct(std::vector<int32_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

inline void expect_same_mesh(const MeshData& a, const MeshData& b) {
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  EXPECT_EQ(0, std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(double)))
      << "coordinates differ bitwise";
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.tet_refs, b.tet_refs);
  EXPECT_EQ(a.tris, b.tris);
  EXPECT_EQ(a.tri_tags, b.tri_tags);
  EXPECT_EQ(a.fixed_nodes, b.fixed_nodes);
}

// Hand-made binary GMF files: any version, either byte order.
class GmfBuilder {
 public:
  GmfBuilder(int version, bool swap) : version_(version), swap_(swap) {
    i32(1);
    i32(version);
  }
  void i32(int32_t v) { raw(&v, 4); }
  void i64(int64_t v) { raw(&v, 8); }
  void integer(int64_t v) {
    if (version_ >= 4) {
      i64(v);
    } else {
      i32(static_cast<int32_t>(v));
    }
  }
  void real(double v) {
    if (version_ == 1) {
      const float f = static_cast<float>(v);
      raw(&f, 4);
    } else {
      raw(&v, 8);
    }
  }
  void count(int64_t n) { integer(n); }
  // Starts a record; the previous one's next-position field is pointed here.
  void begin(int32_t keyword) {
    patch();
    i32(keyword);
    next_field_ = bytes_.size();
    if (version_ >= 3) {
      i64(0);
    } else {
      i32(0);
    }
  }
  void end() {
    begin(54);
    next_field_ = 0;
  }
  void vertices(const std::vector<double>& xyz) {
    begin(4);
    count(static_cast<int64_t>(xyz.size() / 3));
    for (size_t i = 0; i < xyz.size(); i += 3) {
      real(xyz[i]);
      real(xyz[i + 1]);
      real(xyz[i + 2]);
      integer(0);
    }
  }
  void elements(int32_t keyword, int nodes, const std::vector<int32_t>& ids0,
                const std::vector<int32_t>& refs) {
    begin(keyword);
    count(static_cast<int64_t>(ids0.size() / nodes));
    for (size_t i = 0; i < ids0.size() / nodes; ++i) {
      for (int k = 0; k < nodes; ++k) integer(ids0[i * nodes + k] + 1);
      if (!refs.empty()) integer(refs[i]);
    }
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void raw(const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (swap_) std::reverse(b.begin(), b.end());
    bytes_ += b;
  }
  void patch() {
    if (next_field_ == 0) return;
    std::string saved = std::move(bytes_);
    bytes_.clear();
    const int64_t pos = static_cast<int64_t>(saved.size());
    if (version_ >= 3) {
      i64(pos);
    } else {
      i32(static_cast<int32_t>(pos));
    }
    saved.replace(next_field_, bytes_.size(), bytes_);
    bytes_ = std::move(saved);
  }

  int version_;
  bool swap_;
  size_t next_field_ = 0;
  std::string bytes_;
};

}  // namespace tetmesh::io::test
