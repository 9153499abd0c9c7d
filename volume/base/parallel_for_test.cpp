#include "volume/base/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace dc {
namespace {

// Counts, per index, how often parallelFor(count, threads, grain) visited it.
std::vector<int> visits(std::int64_t count, int threads, std::int64_t grain) {
  std::vector<std::atomic<int>> seen(static_cast<std::size_t>(count));
  parallelFor(count, threads, grain, [&](std::int64_t i) { seen[i].fetch_add(1); });
  std::vector<int> out;
  for (auto& s : seen) out.push_back(s.load());
  return out;
}

// Every index is visited exactly once, for empty, single, fewer-than-threads and large counts.
TEST(ParallelFor, VisitsEveryIndexOnce) {
  for (const std::int64_t count : {0, 1, 3, 100000}) {
    for (const int threads : {1, 4, 8}) {
      for (const std::int64_t grain : {1, 7}) {
        const std::vector<int> seen = visits(count, threads, grain);
        ASSERT_EQ(seen.size(), static_cast<std::size_t>(count));
        for (std::int64_t i = 0; i < count; ++i)
          ASSERT_EQ(seen[i], 1) << "index " << i << " of " << count << ", " << threads
                                << " threads, grain " << grain;
      }
    }
  }
}

// The (begin, end) form covers [0, count) with disjoint chunks of `grain` (the last shorter).
TEST(ParallelFor, ChunksTileTheRange) {
  std::mutex m;
  std::set<std::pair<std::int64_t, std::int64_t>> chunks;
  parallelFor(23, 3, 5, [&](std::int64_t b, std::int64_t e) {
    std::lock_guard lock(m);
    chunks.emplace(b, e);
  });
  const std::set<std::pair<std::int64_t, std::int64_t>> want{
      {0, 5}, {5, 10}, {10, 15}, {15, 20}, {20, 23}};
  EXPECT_EQ(chunks, want);
}

// Worker indices stay below parallelWorkers, which never exceeds the chunk count.
TEST(ParallelFor, WorkerIndexWithinParallelWorkers) {
  EXPECT_EQ(parallelWorkers(0, 4), 1);
  EXPECT_EQ(parallelWorkers(3, 8), 3);
  EXPECT_EQ(parallelWorkers(100, 8, 50), 2);
  EXPECT_EQ(parallelWorkers(100, 1), 1);
  const int workers = parallelWorkers(1000, 4);
  EXPECT_EQ(workers, 4);
  std::vector<std::atomic<int>> perWorker(static_cast<std::size_t>(workers));
  std::atomic<bool> outOfRange{false};
  parallelFor(1000, 4, [&](std::int64_t b, std::int64_t e, int worker) {
    if (worker < 0 || worker >= workers) {
      outOfRange = true;
      return;
    }
    perWorker[worker].fetch_add(static_cast<int>(e - b));
  });
  EXPECT_FALSE(outOfRange);
  int total = 0;
  for (auto& w : perWorker) total += w.load();
  EXPECT_EQ(total, 1000);
}

// Work is shared out dynamically: while one worker is stuck on a slow chunk, the other takes
// every remaining chunk (a static split would leave half of them behind the slow one).
TEST(ParallelFor, SlowChunkDoesNotHoldOthers) {
  std::vector<std::thread::id> owner(64);
  std::atomic<int> done{0};
  parallelFor(64, 2, [&](std::int64_t i) {
    owner[i] = std::this_thread::get_id();
    if (i == 0) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (done.load() < 63 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } else {
      done.fetch_add(1);
    }
  });
  int withSlow = 0;
  for (const auto& id : owner) withSlow += id == owner[0] ? 1 : 0;
  EXPECT_EQ(withSlow, 1);
}

// A thread count of 1 runs everything on the calling thread.
TEST(ParallelFor, OneThreadRunsInline) {
  const auto caller = std::this_thread::get_id();
  std::vector<std::thread::id> ran(50);
  parallelFor(50, 1, [&](std::int64_t i) { ran[i] = std::this_thread::get_id(); });
  for (const auto& id : ran) EXPECT_EQ(id, caller);
}

// The calling thread takes part in the work: helpers hold their first item until the caller
// has run one (10 s at most), so however the threads are scheduled, work is left for it.
TEST(ParallelFor, CallerTakesPart) {
  const auto caller = std::this_thread::get_id();
  std::atomic<bool> callerRan{false};
  parallelFor(64, 4, [&](std::int64_t) {
    if (std::this_thread::get_id() == caller) {
      callerRan = true;
      return;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!callerRan.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  EXPECT_TRUE(callerRan);
}

// A parallelFor inside another's body runs inline on that body's thread and completes.
TEST(ParallelFor, NestedCallRunsInline) {
  std::vector<std::atomic<int>> seen(8 * 100);
  std::atomic<bool> moved{false};
  parallelFor(8, 4, [&](std::int64_t outer) {
    const auto self = std::this_thread::get_id();
    parallelFor(100, 4, [&](std::int64_t inner) {
      if (std::this_thread::get_id() != self) moved = true;
      seen[outer * 100 + inner].fetch_add(1);
    });
  });
  EXPECT_FALSE(moved);
  for (auto& s : seen) EXPECT_EQ(s.load(), 1);
}

// An exception thrown by fn on any worker reaches the caller, and the pool still works after.
TEST(ParallelFor, ExceptionReachesCaller) {
  for (const int threads : {1, 4}) {
    EXPECT_THROW(parallelFor(1000, threads,
                             [](std::int64_t i) {
                               if (i == 777) throw std::runtime_error("chunk 777");
                             }),
                 std::runtime_error);
  }
  try {
    parallelFor(100, 4, [](std::int64_t) { throw std::logic_error("every chunk"); });
    ADD_FAILURE() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "every chunk");
  }
  const std::vector<int> seen = visits(500, 4, 1);
  for (int s : seen) EXPECT_EQ(s, 1);
}

// Several threads may call parallelFor at once; each call sees all of its own indices.
TEST(ParallelFor, ConcurrentCallers) {
  std::vector<std::vector<int>> results(4);
  {
    std::vector<std::jthread> callers;
    for (int c = 0; c < 4; ++c) callers.emplace_back([&, c] { results[c] = visits(20000, 3, 3); });
  }
  for (const auto& r : results) {
    ASSERT_EQ(r.size(), 20000u);
    for (int s : r) ASSERT_EQ(s, 1);
  }
}

// threads <= 0 means the hardware's concurrency; a positive request is kept.
TEST(ParallelFor, ResolveThreads) {
  EXPECT_EQ(resolveThreads(3), 3);
  EXPECT_EQ(resolveThreads(0), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_EQ(resolveThreads(-2), resolveThreads(0));
}

}  // namespace
}  // namespace dc
