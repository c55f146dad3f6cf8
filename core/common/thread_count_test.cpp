#include "common/thread_count.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace tetmesh {
namespace {

TEST(ThreadCount, PositiveCountIsTakenAsGiven) {
  EXPECT_EQ(resolve_thread_count(1), 1);
  EXPECT_EQ(resolve_thread_count(3), 3);
  EXPECT_EQ(resolve_thread_count(64), 64);
}

TEST(ThreadCount, ZeroOrNegativeMeansTheHardwareConcurrencyAndAtLeastOne) {
  const int hardware = static_cast<int>(std::thread::hardware_concurrency());
  for (int requested : {0, -1, -8}) {
    EXPECT_GE(resolve_thread_count(requested), 1);
    if (hardware > 0) {
      EXPECT_EQ(resolve_thread_count(requested), hardware);
    }
  }
}

}  // namespace
}  // namespace tetmesh
