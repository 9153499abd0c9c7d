// One parallel loop for the whole program: a thread pool made once per process, chunks of an
// index range handed out through an atomic counter (so uneven work, such as ray casting where
// some tiles are empty, still spreads over all workers), the calling thread taking part.
#pragma once

#include <concepts>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>

namespace dc {

// The worker count a request means: threads <= 0 is the hardware's concurrency (at least 1).
[[nodiscard]] int resolveThreads(int threads);

// How many workers parallelFor(count, threads, grain, ...) may use: the worker index it passes
// lies in [0, parallelWorkers(...)), so per-worker accumulators can be sized by it. At least 1.
[[nodiscard]] int parallelWorkers(std::int64_t count, int threads, std::int64_t grain = 1);

namespace detail {
using ChunkCall = void (*)(void* fn, std::int64_t begin, std::int64_t end, int worker);
void parallelChunks(std::int64_t count, int threads, std::int64_t grain, ChunkCall call, void* fn);
}  // namespace detail

// Runs fn over [0, count) in chunks of `grain` indices (the last one shorter), on up to
// parallelWorkers(count, threads, grain) threads, and returns when all are done. fn is one of
//   fn(index)                  called for every index,
//   fn(begin, end)             called once per chunk [begin, end),
//   fn(begin, end, worker)     the same with the worker's index, for per-worker accumulators.
// Chunks run in no set order; results must not depend on it. With one worker, or when called
// from inside another parallelFor's fn (nested), everything runs inline on the calling thread.
// An exception from fn stops handing out chunks and is rethrown here once the running chunks
// are done (the first one, if several threads throw).
template <class F>
void parallelFor(std::int64_t count, int threads, std::int64_t grain, F&& fn) {
  using Fn = std::remove_reference_t<F>;
  const detail::ChunkCall call = [](void* p, std::int64_t begin, std::int64_t end, int worker) {
    Fn& f = *static_cast<Fn*>(p);
    if constexpr (std::invocable<Fn&, std::int64_t, std::int64_t, int>) {
      f(begin, end, worker);
    } else if constexpr (std::invocable<Fn&, std::int64_t, std::int64_t>) {
      f(begin, end);
    } else {
      static_assert(std::invocable<Fn&, std::int64_t>,
                    "parallelFor: fn takes (index), (begin, end) or (begin, end, worker)");
      for (std::int64_t i = begin; i < end; ++i) f(i);
    }
  };
  detail::parallelChunks(count, threads, grain, call,
                         const_cast<void*>(static_cast<const void*>(std::addressof(fn))));
}

// Chunks of one index each: tiles, slices, rows.
template <class F>
void parallelFor(std::int64_t count, int threads, F&& fn) {
  parallelFor(count, threads, 1, std::forward<F>(fn));
}

}  // namespace dc
