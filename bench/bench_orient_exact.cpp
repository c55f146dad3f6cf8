// Cost per call of orient3d's exact stage alone, on quadruples the floating-point filter
// cannot decide: CGAL's exact orientation (the old exact stage) against ours (expansion.cpp).
// Run by hand: bench_orient_exact CALLS METHOD SET, METHOD 0 = CGAL, 1 = expansion,
// 2 = orient3d (filter + expansion); SET 0 = lattice {0, .1, .2}^3 (exact differences),
// 1 = nearly coplanar random points (inexact differences), 2 = lattice shifted by 1000.1,
// 3 = the quadruples in the file FILE (4th argument: raw doubles, 12 a quadruple, e.g. the
// undecided calls of one tetmesh run, written by a temporary fwrite in orient3d).
// Instructions per call: callgrind at two CALLS values, difference / difference of CALLS.
// Compare times too: CGAL's interval stage switches the rounding mode, which costs far more
// cycles than its instruction count suggests.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <vector>

#include "geometry/expansion.hpp"
#include "geometry/predicates.hpp"

namespace {

namespace g = tetmesh::geometry;

// 4 points (12 doubles) a quadruple, only those the filter refers.
std::vector<double> undecided_quadruples(int set, size_t wanted) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> lattice(0, 2);
  std::vector<double> out;
  double q[12];
  while (out.size() < 12 * wanted) {
    if (set == 1) {
      for (int k = 0; k < 9; ++k) q[k] = u(rng);
      const double s = u(rng), t = u(rng);
      for (int k = 0; k < 3; ++k) q[9 + k] = q[k] + s * (q[3 + k] - q[k]) + t * (q[6 + k] - q[k]);
    } else {
      const double shift = set == 2 ? 1000.1 : 0;
      for (int k = 0; k < 12; ++k) q[k] = (k % 3 == 0 ? shift : 0) + 0.1 * lattice(rng);
    }
    if (g::orient3d_filtered(q, q + 3, q + 6, q + 9) == 2) out.insert(out.end(), q, q + 12);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const long calls = argc > 1 ? std::atol(argv[1]) : 1000000;
  const int method = argc > 2 ? std::atoi(argv[2]) : 1;
  const int set = argc > 3 ? std::atoi(argv[3]) : 0;
  std::vector<double> quads;
  if (set == 3 && argc > 4) {
    std::ifstream in(argv[4], std::ios::binary);
    in.seekg(0, std::ios::end);
    quads.resize(static_cast<size_t>(in.tellg()) / sizeof(double) / 12 * 12);
    in.seekg(0);
    in.read(reinterpret_cast<char*>(quads.data()), static_cast<std::streamsize>(quads.size() * 8));
  } else {
    quads = undecided_quadruples(set, 4096);
  }
  const size_t count = quads.size() / 12;
  size_t exact_differences = 0, zeros = 0;
  for (size_t i = 0; i < count; ++i) {
    const double* q = &quads[12 * i];
    bool exact = true;
    for (int p = 0; p < 3; ++p) {
      for (int k = 0; k < 3; ++k) {
        double head, tail;
        g::expansion::two_diff(q[3 * p + k], q[9 + k], head, tail);
        exact &= tail == 0;
      }
    }
    exact_differences += exact;
    zeros += g::orient3d_cgal(q, q + 3, q + 6, q + 9) == 0;
  }
  std::printf("%zu quadruples: %zu with exact differences, %zu coplanar\n", count,
              exact_differences, zeros);
  long checksum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < calls; ++i) {
    const double* q = &quads[12 * (static_cast<size_t>(i) % count)];
    if (method == 0) {
      checksum += g::orient3d_cgal(q, q + 3, q + 6, q + 9);
    } else if (method == 1) {
      checksum += g::orient3d_expansion(q, q + 3, q + 6, q + 9);
    } else {
      checksum += g::orient3d(q, q + 3, q + 6, q + 9);
    }
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("method %d set %d: %.1f ns/call (checksum %ld)\n", method, set, 1e9 * s / calls,
              checksum);
  return 0;
}
