// A small pool of persistent worker threads for the optimizer's parallel loops.
//
// Starting std::threads for every colour of every smoothing sweep cost more than the moves
// they ran (2 threads were no faster than one); these workers are started once per pool and
// woken for each loop. A loop's range is cut into one contiguous chunk per thread, the calling
// thread taking the first, so which item runs where is fixed by the count alone. The pool is
// owned by one optimizer run: no global state, so concurrent runs do not share it.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace tetmesh {

class WorkerPool {
 public:
  // The body of a loop: the items [begin, end) on thread `worker` (0 is the caller).
  using Body = std::function<void(size_t begin, size_t end, int worker)>;

  // `threads` - 1 workers are started (none for threads <= 1).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs body over [0, count) on min(size(), threads) threads and returns when all chunks are
  // done. An exception thrown by a chunk is rethrown here (the first one, by worker index).
  // Not reentrant: one loop at a time, from the thread that owns the pool.
  void run(size_t count, int threads, const Body& body);
  // The same, but the items are handed out `grain` at a time to whichever thread is free, for
  // loops whose items take very different times (most of a sweep's nodes are skipped in
  // microseconds, a few take a long search). Which thread runs an item then varies from run
  // to run: a body's result must depend on the item only, not on the thread or its order.
  // Each thread starts on its own contiguous part and, once that is done, takes grains from
  // the far end of another's: items near in the range are near in the mesh, and threads
  // taking turns at one counter worked on the same cache lines (2 threads spent 25-40% more
  // CPU on a smoothing sweep than one).
  void run_shared(size_t count, int threads, size_t grain, const Body& body);

 private:
  void work(int worker);
  void run_chunk(int worker);
  void start(size_t count, int threads, size_t grain, const Body& body);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::atomic<uint64_t> generation_{0};  // bumped for each loop
  std::atomic<int> pending_{0};          // workers still in the current loop
  bool stop_ = false;                    // guarded by mutex_
  // The current loop; written before generation_ is bumped, read by the workers after.
  const Body* body_ = nullptr;
  size_t count_ = 0;
  int threads_ = 1;
  size_t grain_ = 0;  // 0: one fixed chunk per thread
  // run_shared: per thread, the grains of its part not yet handed out, [front, back) packed
  // as front | back << 32 so that the owner (from the front) and a thief (from the back)
  // claim with one compare-and-swap. On a cache line of its own.
  struct alignas(64) GrainRange {
    std::atomic<uint64_t> span{0};
  };
  bool claim(GrainRange& range, bool from_back, uint64_t& grain_index);
  std::unique_ptr<GrainRange[]> ranges_;
  std::vector<std::exception_ptr> errors_;  // per worker
};

}  // namespace tetmesh
