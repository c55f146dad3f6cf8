#include "smoothing/worker_pool.hpp"

#include <algorithm>
#include <chrono>

namespace tetmesh {

namespace {

// Polls before sleeping: the loops are short (one colour of a sweep, often well under a
// millisecond), and a futex wake-up costs about as much as a small loop. The poll is bounded
// in time, not in yields: 2000 yields kept a worker spinning through most of the serial work
// between loops (2 threads burnt 1.69x the CPU of one), since a yield returns at once when
// nothing else waits for the core.
constexpr auto kSpinTime = std::chrono::microseconds(50);
// Polls between clock reads.
constexpr int kPollsPerClockRead = 64;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

// Polls `ready` for up to kSpinTime; true once it holds.
template <class Ready>
bool spin_until(const Ready& ready) {
  const auto deadline = std::chrono::steady_clock::now() + kSpinTime;
  for (;;) {
    for (int k = 0; k < kPollsPerClockRead; ++k) {
      if (ready()) return true;
      cpu_relax();
    }
    if (std::chrono::steady_clock::now() >= deadline) return ready();
  }
}

}  // namespace

WorkerPool::WorkerPool(int threads) {
  const int n = std::max(1, threads);
  errors_.resize(static_cast<size_t>(n));
  ranges_ = std::make_unique<GrainRange[]>(static_cast<size_t>(n));
  workers_.reserve(static_cast<size_t>(n - 1));
  for (int k = 1; k < n; ++k) workers_.emplace_back([this, k] { work(k); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

bool WorkerPool::claim(GrainRange& range, bool from_back, uint64_t& grain_index) {
  uint64_t span = range.span.load(std::memory_order_relaxed);
  for (;;) {
    const uint64_t front = span & 0xffffffffu, back = span >> 32;
    if (front >= back) return false;
    const uint64_t next = from_back ? front | (back - 1) << 32 : (front + 1) | back << 32;
    if (range.span.compare_exchange_weak(span, next, std::memory_order_relaxed)) {
      grain_index = from_back ? back - 1 : front;
      return true;
    }
  }
}

void WorkerPool::run_chunk(int worker) {
  if (worker >= threads_) return;
  if (grain_ > 0) {
    try {
      // Its own part first, then the other parts' far ends, the next thread's first.
      for (int k = 0; k < threads_; ++k) {
        const int owner = (worker + k) % threads_;
        GrainRange& range = ranges_[static_cast<size_t>(owner)];
        uint64_t g = 0;
        while (claim(range, owner != worker, g)) {
          const size_t begin = static_cast<size_t>(g) * grain_;
          (*body_)(begin, std::min(count_, begin + grain_), worker);
        }
      }
    } catch (...) {
      errors_[static_cast<size_t>(worker)] = std::current_exception();
      // The others stop early: every part is emptied.
      for (int k = 0; k < threads_; ++k)
        ranges_[static_cast<size_t>(k)].span.store(0, std::memory_order_relaxed);
    }
    return;
  }
  const size_t chunk = (count_ + static_cast<size_t>(threads_) - 1) / static_cast<size_t>(threads_);
  const size_t begin = std::min(count_, static_cast<size_t>(worker) * chunk);
  const size_t end = std::min(count_, begin + chunk);
  if (begin >= end) return;
  try {
    (*body_)(begin, end, worker);
  } catch (...) {
    errors_[static_cast<size_t>(worker)] = std::current_exception();
  }
}

void WorkerPool::work(int worker) {
  uint64_t seen = 0;
  for (;;) {
    const bool ready =
        spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; });
    if (!ready) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock,
                 [&] { return stop_ || generation_.load(std::memory_order_acquire) != seen; });
      if (stop_) return;
    }
    seen = generation_.load(std::memory_order_acquire);
    run_chunk(worker);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      std::lock_guard<std::mutex> lock(mutex_);  // so the caller cannot miss the wake-up
      done_.notify_one();
    }
  }
}

void WorkerPool::run(size_t count, int threads, const Body& body) {
  start(count, threads, 0, body);
}

void WorkerPool::run_shared(size_t count, int threads, size_t grain, const Body& body) {
  start(count, threads, std::max<size_t>(1, grain), body);
}

void WorkerPool::start(size_t count, int threads, size_t grain, const Body& body) {
  const int n = std::max(1, std::min(threads, size()));
  if (n == 1 || count < 2) {
    if (count > 0) body(0, count, 0);
    return;
  }
  body_ = &body;
  count_ = count;
  threads_ = n;
  grain_ = grain;
  if (grain > 0) {
    // The grains of each part, as 32-bit indices (a grain large enough for that).
    grain_ = std::max(grain, count / 0xffffffffu + 1);
    const uint64_t grains = (count + grain_ - 1) / grain_;
    const uint64_t per_thread = (grains + static_cast<uint64_t>(n) - 1) / static_cast<uint64_t>(n);
    for (int k = 0; k < n; ++k) {
      const uint64_t front = std::min(grains, static_cast<uint64_t>(k) * per_thread);
      const uint64_t back = std::min(grains, front + per_thread);
      ranges_[static_cast<size_t>(k)].span.store(front | back << 32, std::memory_order_relaxed);
    }
  }
  for (std::exception_ptr& e : errors_) e = nullptr;
  pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  run_chunk(0);
  const bool finished = spin_until([&] { return pending_.load(std::memory_order_acquire) == 0; });
  if (!finished) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
  }
  body_ = nullptr;
  for (std::exception_ptr& e : errors_)
    if (e) std::rethrow_exception(e);
}

}  // namespace tetmesh
