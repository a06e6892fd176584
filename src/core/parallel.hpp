#pragma once
// When a loop is worth a team of OpenMP threads, and how the pair loops share theirs.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace sphfsi {

/// Loops of a few operations per value that read fewer values than this stay on one thread:
/// starting and joining a team costs a few microseconds, as much as one thread's work on a few
/// thousand values (docs/performance.md, "Fewer parallel regions"). Either way each value is
/// computed the same, so results do not depend on it.
inline constexpr std::size_t parallel_from = 8192;

inline bool worth_a_team(std::size_t values) { return values >= parallel_from; }

/// Shares the indices [split(0, n), split(n, n)) among the threads of the enclosing parallel
/// region, in n blocks (one per thread, at most max_blocks): split(t, n) is where block t of n
/// starts, and split(n, n) the end. Thread t first works through its own block from the front,
/// a chunk at a time, then takes chunks from the back of the other blocks while any are left.
/// Its own block keeps a thread on the particles whose fields it wrote itself (static loops over
/// the same ranges); taking over the rest keeps it busy when the other core is slowed down (a
/// shared host). Each index runs exactly once, on whichever thread, so results cannot depend on
/// the sharing.
class BlockSchedule {
 public:
  /// Blocks for up to max_blocks threads (more share them: correct, less local).
  static constexpr int max_blocks = 64;

  template <class Split> BlockSchedule(int threads, Split&& split, std::int64_t chunk)
      : threads_(std::clamp(threads, 1, max_blocks)), chunk_(chunk) {
    for (int t = 0; t < threads_; ++t) {
      Block& b = blocks_[t];
      b.begin = split(t, threads_);
      b.end = split(t + 1, threads_);
      b.chunks.store(pack(0, std::uint32_t(std::max<std::int64_t>(0, b.end - b.begin + chunk - 1) / chunk)));
    }
  }

  /// Runs body(i) for this thread's share; every thread of the region calls it.
  template <class Body> void run(Body&& body) {
    const int me = omp_get_thread_num() % threads_;
    for (int k = 0; k < threads_; ++k) {
      Block& b = blocks_[(me + k) % threads_];
      for (std::int64_t c; (c = b.take(k == 0)) >= 0;)
        for (std::int64_t i = b.begin + c * chunk_, e = std::min(b.end, i + chunk_); i < e; ++i) body(i);
    }
  }

 private:
  /// The chunks of a block not yet taken, [front, back), in one atomic word: the owner takes
  /// from the front and helpers from the back, and never the same chunk.
  struct alignas(64) Block {
    std::int64_t begin = 0, end = 0;
    std::atomic<std::uint64_t> chunks{0};
    std::int64_t take(bool front) {
      std::uint64_t old = chunks.load(std::memory_order_relaxed);
      for (;;) {
        const std::uint32_t f = std::uint32_t(old), b = std::uint32_t(old >> 32);
        if (f >= b) return -1;
        if (chunks.compare_exchange_weak(old, front ? pack(f + 1, b) : pack(f, b - 1), std::memory_order_relaxed))
          return front ? f : b - 1;
      }
    }
  };
  static std::uint64_t pack(std::uint32_t front, std::uint32_t back) { return std::uint64_t(back) << 32 | front; }

  int threads_;
  std::int64_t chunk_;
  Block blocks_[max_blocks];  // no allocation: a schedule is made per sweep
};

}  // namespace sphfsi
