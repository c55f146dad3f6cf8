// Cost per call of the exact predicates (core/geometry), on random points (the filter
// decides) and on lattice points (mostly degenerate: the exact fallback runs).
// Run by hand: bench_predicates [calls [case 0-3]]. For instruction counts per call of one
// case: valgrind --tool=callgrind bench_predicates 100000 2 (and callgrind_annotate).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "geometry/predicates.hpp"

namespace {

template <typename F>
void run(const char* name, const std::vector<double>& pts, long calls, F predicate) {
  const size_t np = pts.size() / 3;
  long checksum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < calls; ++i) {
    const size_t k = static_cast<size_t>(i) * 5 % (np - 5);
    checksum += predicate(&pts[3 * k]);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%-28s %8.1f ns/call  (checksum %ld)\n", name, 1e9 * s / calls, checksum);
}

}  // namespace

int main(int argc, char** argv) {
  const long calls = argc > 1 ? std::atol(argv[1]) : 2000000;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> lattice(0, 2);
  std::vector<double> random_pts(3 * 100003), lattice_pts(3 * 100003);
  for (double& c : random_pts) c = u(rng);
  for (double& c : lattice_pts) c = 0.1 * lattice(rng);
  namespace g = tetmesh::geometry;
  const auto orient = [](const double* p) { return g::orient3d(p, p + 3, p + 6, p + 9); };
  const auto sphere = [](const double* p) { return g::insphere(p, p + 3, p + 6, p + 9, p + 12); };
  const int only = argc > 2 ? std::atoi(argv[2]) : -1;
  if (only < 0 || only == 0) run("orient3d random", random_pts, calls, orient);
  if (only < 0 || only == 1) run("insphere random", random_pts, calls, sphere);
  if (only < 0 || only == 2) run("orient3d lattice {0,.1,.2}", lattice_pts, calls, orient);
  if (only < 0 || only == 3) run("insphere lattice {0,.1,.2}", lattice_pts, calls, sphere);
  return 0;
}
