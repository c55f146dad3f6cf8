#include "sizing/sizing_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/status.hpp"

namespace tetmesh::sizing {
namespace {

TEST(UniformSizing, SameSizeEverywhereAndInBatch) {
  const UniformSizing field(0.25);
  const double p[3] = {1e6, -3.0, 0.5};
  EXPECT_EQ(field.size_at(p), 0.25);
  std::vector<double> xyz = {0, 0, 0, 1, 2, 3, -7, 8, 1e-9};
  std::vector<double> h(3, -1.0);
  field.evaluate(3, xyz.data(), h.data());
  for (double v : h) EXPECT_EQ(v, 0.25);
  EXPECT_EQ(field.hmin(), 0.25);
  EXPECT_EQ(field.hmax(), 0.25);
  EXPECT_EQ(field.hgrad(), 1.0);
}

TEST(UniformSizing, RefusesNonPositiveOrNanSizes) {
  for (double h : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      UniformSizing field(h);
      ADD_FAILURE() << "accepted h = " << h;
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find("size"), std::string::npos);
    }
  }
}

TEST(SizingParams, ValidateNamesTheBadParameter) {
  auto message = [](SizingParams p) {
    try {
      validate(p);
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::kInvalidArgument);
      return std::string(e.what());
    }
    return std::string();
  };
  SizingParams p;
  EXPECT_EQ(message(p), "");
  p.hgrad = 0.9;
  EXPECT_NE(message(p).find("hgrad"), std::string::npos);
  p = SizingParams{};
  p.hmin = -1.0;
  EXPECT_NE(message(p).find("hmin"), std::string::npos);
  p = SizingParams{};
  p.hmin = 2.0;
  p.hmax = 1.0;
  EXPECT_NE(message(p).find("larger than hmax"), std::string::npos);
  p = SizingParams{};
  p.hmax = std::nan("");
  EXPECT_NE(message(p).find("hmax"), std::string::npos);
  p = SizingParams{};
  p.max_voxels = 1;
  EXPECT_NE(message(p).find("max_voxels"), std::string::npos);
}

}  // namespace
}  // namespace tetmesh::sizing
