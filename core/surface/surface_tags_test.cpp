#include "surface/surface_tags.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "common/status.hpp"

namespace tetmesh::surface {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

Status status_of(const std::string& path, size_t n, std::string* message = nullptr) {
  try {
    read_tags(path, n);
  } catch (const Error& e) {
    if (message != nullptr) *message = e.what();
    return e.status();
  }
  return Status::kOk;
}

TEST(SurfaceTags, ReadsOnePerLineAndToleratesBlankLinesAndComments) {
  const std::string p = write_temp("good.tags", "1\n2\r\n\n  3 4\n# note\n-7\n");
  EXPECT_EQ(read_tags(p, 5), (std::vector<int32_t>{1, 2, 3, 4, -7}));
}

TEST(SurfaceTags, BadFilesNameTheFileAndLine) {
  std::string m;
  EXPECT_EQ(status_of(write_temp("few.tags", "1\n2\n"), 3, &m), Status::kInvalidMesh);
  EXPECT_NE(m.find("2 tags for 3 triangles"), std::string::npos) << m;
  EXPECT_EQ(status_of(write_temp("many.tags", "1\n2\n3\n"), 2, &m), Status::kInvalidMesh);
  EXPECT_NE(m.find("many.tags:3: more tags"), std::string::npos) << m;
  EXPECT_EQ(status_of(write_temp("word.tags", "1\nwall\n"), 2, &m), Status::kInvalidMesh);
  EXPECT_NE(m.find("word.tags:2: expected an integer"), std::string::npos) << m;
  EXPECT_EQ(status_of(write_temp("float.tags", "1.5\n"), 1, &m), Status::kInvalidMesh);
  EXPECT_EQ(status_of(write_temp("big.tags", "99999999999\n"), 1, &m), Status::kInvalidMesh);
  EXPECT_EQ(status_of(::testing::TempDir() + "missing.tags", 1, &m), Status::kIoError);
  EXPECT_EQ(status_of("/dev/zero", 1, &m), Status::kIoError);
  EXPECT_NE(m.find("not a regular file"), std::string::npos) << m;
}

}  // namespace
}  // namespace tetmesh::surface
