// Thread safety and determinism of the public C API (docs/c-abi.md, "Threads": different
// handles on different threads at the same time, no global mutable state, a thread-local
// last error).
// Links only libtetmesh (the C ABI) and Threads; meant to run under ThreadSanitizer too
// (-DTETMESH_SANITIZERS=thread), where any data race inside the library fails the test.
//
//  1. determinism: the same input optimized twice in a row gives bit-identical results;
//  2. 4 different jittered grids optimized one after another, then all at once on 4
//     std::threads (each with its own handle and its own options): bit-identical results
//     (coordinates, tets, refs, max cost, report counters), compared with memcmp;
//  3. errors are per thread: a failure on one thread sets its tetmesh_last_error() and leaves
//     another thread's message untouched (both empty-before and different-message cases);
//  4. the engine's own threads: tetmesh_optimize gives the same result on 1, 2 and 4;
//  5. the same for tetmesh_adapt on 1 and 2 (a coarsening and a refinement).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

std::mutex g_check_mutex;
#define CHECK_LOCK() g_check_mutex.lock()
#define CHECK_UNLOCK() g_check_mutex.unlock()
#include "check.h"
#include "grid_mesh.h"
#include "tetmesh.h"

namespace {

struct Mesh {
  int64_t nnodes = 0, ntets = 0;
  std::vector<double> xyz;
  std::vector<int32_t> tets;
};

Mesh make_grid(int n, double jitter, uint32_t seed) {
  grid_mesh g;
  Mesh m;
  if (grid_mesh_make(&g, n, jitter, seed) != 0) return m;
  m.nnodes = g.nnodes;
  m.ntets = g.ntets;
  m.xyz.assign(g.xyz, g.xyz + 3 * g.nnodes);
  m.tets.assign(g.tets, g.tets + 4 * g.ntets);
  grid_mesh_free(&g);
  return m;
}

struct Result {
  int status = -100;
  std::string error;  // tetmesh_last_error() when something failed
  int64_t nnodes = 0, ntets = 0;
  std::vector<double> xyz;
  std::vector<int32_t> tets, refs;
  double max_cost = -1;
  tetmesh_report report{};
};

// The mesh of h and its max cost into r; false (tetmesh_last_error() says why) on a failure.
bool read_back(const tetmesh_t* h, Result& r) {
  if (tetmesh_get_sizes(h, &r.nnodes, &r.ntets) != TETMESH_OK) return false;
  r.xyz.resize(3 * static_cast<size_t>(r.nnodes));
  r.tets.resize(4 * static_cast<size_t>(r.ntets));
  r.refs.resize(static_cast<size_t>(r.ntets));
  return tetmesh_get_nodes(h, r.nnodes, r.xyz.data()) == TETMESH_OK &&
         tetmesh_get_tets(h, r.ntets, r.tets.data(), r.refs.data()) == TETMESH_OK &&
         tetmesh_cost(h, 0, nullptr, &r.max_cost) == TETMESH_OK;
}

// Options differ per job (so each thread really uses its own option set); the same job
// always gets the same options.
Result optimize(const Mesh& m, int job) {
  Result r;
  tetmesh_t* h = nullptr;
  tetmesh_options_t* o = nullptr;
  auto fail = [&](const char* what) {
    r.status = -100;
    r.error = std::string(what) + ": " + tetmesh_last_error();
    tetmesh_options_destroy(o);
    tetmesh_destroy(h);
    return r;
  };
  if (tetmesh_create(&h, 0, m.nnodes, m.xyz.data(), m.ntets, m.tets.data(), nullptr) != TETMESH_OK)
    return fail("create");
  if (tetmesh_options_create(&o) != TETMESH_OK ||
      tetmesh_options_set_int(o, "cycles", 3 + job % 2) != TETMESH_OK ||
      tetmesh_options_set_int(o, "sweeps", 2 + job % 3) != TETMESH_OK ||
      tetmesh_options_set_real(o, "threshold", 0.15 + 0.05 * job) != TETMESH_OK)
    return fail("options");
  r.report.struct_size = sizeof r.report;
  r.status = tetmesh_optimize(h, o, &r.report, nullptr, nullptr);
  r.report.seconds = 0;  // wall time: the only field allowed to differ
  if (r.status < 0) return fail("optimize");
  if (!read_back(h, r)) return fail("read back");
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
  return r;
}

// The default options but `threads` engine threads.
Result optimize_threads(const Mesh& m, int threads) {
  Result r;
  tetmesh_t* h = nullptr;
  tetmesh_options_t* o = nullptr;
  if (tetmesh_create(&h, 0, m.nnodes, m.xyz.data(), m.ntets, m.tets.data(), nullptr) !=
          TETMESH_OK ||
      tetmesh_options_create(&o) != TETMESH_OK ||
      tetmesh_options_set_int(o, "threads", threads) != TETMESH_OK ||
      tetmesh_options_set_int(o, "cycles", 3) != TETMESH_OK) {
    r.error = tetmesh_last_error();
  } else {
    r.report.struct_size = sizeof r.report;
    r.status = tetmesh_optimize(h, o, &r.report, nullptr, nullptr);
    r.report.seconds = 0;
    if (r.status < 0 || !read_back(h, r)) r.error = tetmesh_last_error();
  }
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
  return r;
}

// A copy of m adapted to the uniform size h, the engine on `threads` threads. Only the mesh
// and its max cost are kept: the report fields of Result stay zero.
Result adapt_threads(const Mesh& m, double size, int threads) {
  Result r;
  tetmesh_t *h = nullptr, *out = nullptr;
  tetmesh_options_t* o = nullptr;
  tetmesh_sizing_t* sizing = nullptr;
  if (tetmesh_create(&h, 0, m.nnodes, m.xyz.data(), m.ntets, m.tets.data(), nullptr) !=
          TETMESH_OK ||
      tetmesh_options_create(&o) != TETMESH_OK ||
      tetmesh_options_set_int(o, "threads", threads) != TETMESH_OK ||
      tetmesh_sizing_create_uniform(size, nullptr, &sizing) != TETMESH_OK) {
    r.error = tetmesh_last_error();
  } else {
    tetmesh_adapt_report report{};
    report.struct_size = sizeof report;
    r.status = tetmesh_adapt(h, sizing, o, &report, nullptr, nullptr, &out);
    if (r.status < 0 || !read_back(out, r)) r.error = tetmesh_last_error();
  }
  tetmesh_destroy(out);
  tetmesh_sizing_destroy(sizing);
  tetmesh_options_destroy(o);
  tetmesh_destroy(h);
  return r;
}

bool same(const Result& a, const Result& b) {
  const tetmesh_report &x = a.report, &y = b.report;
  return a.status == b.status && a.nnodes == b.nnodes && a.ntets == b.ntets &&
         a.xyz.size() == b.xyz.size() && a.tets.size() == b.tets.size() &&
         std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(double)) == 0 &&
         std::memcmp(a.tets.data(), b.tets.data(), a.tets.size() * sizeof(int32_t)) == 0 &&
         std::memcmp(a.refs.data(), b.refs.data(), a.refs.size() * sizeof(int32_t)) == 0 &&
         std::memcmp(&a.max_cost, &b.max_cost, sizeof(double)) == 0 &&
         std::memcmp(&x.initial_max_cost, &y.initial_max_cost, sizeof(double)) == 0 &&
         std::memcmp(&x.final_max_cost, &y.final_max_cost, sizeof(double)) == 0 &&
         std::memcmp(&x.final_max_wcn, &y.final_max_wcn, sizeof(double)) == 0 &&
         x.flips_2_3 == y.flips_2_3 && x.flips_3_2 == y.flips_3_2 && x.flips_4_4 == y.flips_4_4 &&
         x.edge_removals == y.edge_removals && x.boundary_flips == y.boundary_flips &&
         x.node_moves == y.node_moves && x.cycles_run == y.cycles_run &&
         x.stop_reason == y.stop_reason;
}

// Two threads taking turns: step k of thread 0, then step k of thread 1, ...
class TakeTurns {
 public:
  void wait_for(int turn) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return turn_ == turn; });
  }
  void next() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++turn_;
    }
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int turn_ = 0;
};

void test_error_isolation() {
  TakeTurns turns;
  std::string a_first, a_last, b_first, b_after_a, b_last;
  std::thread a([&] {
    turns.wait_for(0);
    // Fails: NULL output pointer.
    CHECK(tetmesh_create(nullptr, 0, 0, nullptr, 0, nullptr, nullptr) ==
          TETMESH_ERROR_INVALID_ARGUMENT);
    a_first = tetmesh_last_error();
    turns.next();
    turns.wait_for(2);
    // B failed differently meanwhile; A's message must still be A's.
    a_last = tetmesh_last_error();
    turns.next();
  });
  std::thread b([&] {
    turns.wait_for(1);
    b_first = tetmesh_last_error();  // nothing failed on this thread yet
    CHECK(tetmesh_options_set_int(nullptr, "cycles", 1) == TETMESH_ERROR_INVALID_ARGUMENT);
    b_after_a = tetmesh_last_error();
    turns.next();
    turns.wait_for(3);
    b_last = tetmesh_last_error();
    turns.next();
  });
  a.join();
  b.join();
  CHECK(!a_first.empty());
  CHECK(b_first.empty());
  CHECK(!b_after_a.empty());
  CHECK(a_first != b_after_a);
  CHECK(a_last == a_first);
  CHECK(b_last == b_after_a);
  // And nothing of either thread shows up on the main thread.
  CHECK(std::string(tetmesh_last_error()).empty());
}

// Many threads failing and succeeding at the same time: each only ever sees its own message.
void test_error_isolation_stress() {
  constexpr int kThreads = 4, kRounds = 200;
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([t, &wrong] {
      const std::string key = "no_such_key_" + std::to_string(t);
      tetmesh_options_t* o = nullptr;
      if (tetmesh_options_create(&o) != TETMESH_OK) {
        ++wrong;
        return;
      }
      for (int i = 0; i < kRounds; ++i) {
        if (tetmesh_options_set_int(o, key.c_str(), 1) != TETMESH_ERROR_INVALID_ARGUMENT) ++wrong;
        const std::string msg = tetmesh_last_error();
        // The message names the offending key (or at least is not another thread's).
        for (int u = 0; u < kThreads; ++u)
          if (u != t && msg.find("no_such_key_" + std::to_string(u)) != std::string::npos) ++wrong;
        if (msg.empty()) ++wrong;
        if (tetmesh_options_set_int(o, "cycles", 2) != TETMESH_OK) ++wrong;
      }
      tetmesh_options_destroy(o);
    });
  for (auto& th : threads) th.join();
  CHECK(wrong.load() == 0);
}

}  // namespace

int main() {
  CHECK(tetmesh_version() == TETMESH_VERSION_NUMBER);

  constexpr int kJobs = 4;
  std::vector<Mesh> meshes;
  for (int j = 0; j < kJobs; ++j) {
    meshes.push_back(make_grid(5 + j % 2, 0.3 + 0.05 * j, 1000u + 77u * static_cast<uint32_t>(j)));
    CHECK(meshes.back().nnodes > 0);
  }
  if (g_failures) return 1;

  // 1. determinism: twice the same input, one after the other.
  const Result first = optimize(meshes[0], 0);
  const Result again = optimize(meshes[0], 0);
  CHECK(first.error.empty());
  if (!first.error.empty()) std::fprintf(stderr, "%s\n", first.error.c_str());
  CHECK(same(first, again));
  CHECK(first.report.final_max_cost < first.report.initial_max_cost);  // it did something

  // 2. sequential reference, then all at once.
  std::vector<Result> sequential, parallel(kJobs);
  for (int j = 0; j < kJobs; ++j) sequential.push_back(optimize(meshes[j], j));
  {
    std::atomic<int> ready{0};
    std::vector<std::thread> threads;
    for (int j = 0; j < kJobs; ++j)
      threads.emplace_back([&, j] {
        ++ready;
        while (ready.load() < kJobs) std::this_thread::yield();  // start together
        parallel[j] = optimize(meshes[j], j);
      });
    for (auto& t : threads) t.join();
  }
  for (int j = 0; j < kJobs; ++j) {
    CHECK(sequential[j].error.empty());
    CHECK(parallel[j].error.empty());
    if (!parallel[j].error.empty())
      std::fprintf(stderr, "job %d: %s\n", j, parallel[j].error.c_str());
    CHECK(same(sequential[j], parallel[j]));
    std::printf("job %d: %lld nodes %lld tets, max cost %.6f -> %.6f, %lld moves, %s\n", j,
                static_cast<long long>(sequential[j].nnodes),
                static_cast<long long>(sequential[j].ntets), sequential[j].report.initial_max_cost,
                sequential[j].report.final_max_cost,
                static_cast<long long>(sequential[j].report.node_moves),
                same(sequential[j], parallel[j]) ? "identical on 4 threads" : "DIFFERS");
  }
  CHECK(same(first, sequential[0]));
  // The jobs really differ from each other.
  for (int j = 1; j < kJobs; ++j) CHECK(!same(sequential[0], sequential[j]));

  // 4. the engine's own threads (option "threads", smoothing colour by colour): the same
  // result on 1, 2 and 4 of them, also while other jobs run (TSan checks the sharing).
  {
    const Mesh big = make_grid(16, 0.3, 4242u);
    CHECK(big.nnodes > 0);
    std::vector<Result> by_threads;
    for (int threads : {1, 2, 4}) by_threads.push_back(optimize_threads(big, threads));
    for (const Result& r : by_threads) {
      CHECK(r.error.empty());
      if (!r.error.empty()) std::fprintf(stderr, "%s\n", r.error.c_str());
    }
    CHECK(same(by_threads[0], by_threads[1]));
    CHECK(same(by_threads[0], by_threads[2]));
    CHECK(by_threads[0].report.final_max_cost < by_threads[0].report.initial_max_cost);
    std::printf("grid 16: %lld moves, %s on 1, 2 and 4 engine threads\n",
                static_cast<long long>(by_threads[0].report.node_moves),
                same(by_threads[0], by_threads[1]) && same(by_threads[0], by_threads[2])
                    ? "identical"
                    : "DIFFERS");
  }

  // 5. adaptation on the engine's threads (the passes' local cycles, the final optimizer): a
  // coarsening and a refinement give the same mesh on 1 and 2 threads.
  for (double size : {2.2, 0.7}) {
    const Mesh grid = make_grid(10, 0.3, 777u);
    CHECK(grid.nnodes > 0);
    const Result one = adapt_threads(grid, size, 1), two = adapt_threads(grid, size, 2);
    CHECK(one.error.empty() && two.error.empty());
    if (!one.error.empty()) std::fprintf(stderr, "%s\n", one.error.c_str());
    if (!two.error.empty()) std::fprintf(stderr, "%s\n", two.error.c_str());
    CHECK(one.ntets > 0 && one.ntets != grid.ntets);
    CHECK(same(one, two));
    std::printf("adapt grid 10 to h = %.1f: %lld -> %lld tets, %s on 1 and 2 engine threads\n",
                size, static_cast<long long>(grid.ntets), static_cast<long long>(one.ntets),
                same(one, two) ? "identical" : "DIFFERS");
  }

  // 3. errors per thread.
  test_error_isolation();
  test_error_isolation_stress();

  return check_summary("concurrency_test");
}
