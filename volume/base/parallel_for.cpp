#include "volume/base/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace dc {
namespace {

// A request beyond this is capped: more threads than this only add switching.
constexpr int kMaxWorkers = 256;

// Set while this thread runs a pooled parallelFor's chunks: a nested call then runs inline.
thread_local bool tInsidePool = false;

struct Job {
  Job(std::int64_t count, std::int64_t grain, detail::ChunkCall call, void* fn)
      : count(count), grain(grain), call(call), fn(fn) {}

  const std::int64_t count;
  const std::int64_t grain;
  const detail::ChunkCall call;
  void* const fn;
  std::atomic<std::int64_t> next{0};
  std::atomic<int> nextWorker{1};  // 0 is the caller
  std::atomic<bool> failed{false};
  std::exception_ptr error;  // the first exception; written under Pool::mutex_
  int running = 0;           // helpers inside runChunks; guarded by Pool::mutex_
};

class Pool {
 public:
  static Pool& instance() {
    static Pool pool;
    return pool;
  }

  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    work_.notify_all();
    for (auto& t : threads_) t.join();
  }

  // Runs job on the caller and on up to `helpers` pool threads; returns when no thread is
  // inside it any more.
  void run(Job& job, int helpers) {
    {
      std::lock_guard lock(mutex_);
      while (static_cast<int>(threads_.size()) < helpers) threads_.emplace_back([this] { loop(); });
      for (int i = 0; i < helpers; ++i) queue_.push_back(&job);
    }
    if (helpers == 1)
      work_.notify_one();
    else
      work_.notify_all();
    runChunks(job, 0);
    std::unique_lock lock(mutex_);
    // Helpers that have not started yet (the pool is busy with other callers) are not needed.
    std::erase(queue_, &job);
    done_.wait(lock, [&] { return job.running == 0; });
    if (job.error) std::rethrow_exception(job.error);
  }

 private:
  Pool() = default;

  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      work_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      Job* job = queue_.front();
      queue_.pop_front();
      ++job->running;
      lock.unlock();
      runChunks(*job, job->nextWorker.fetch_add(1));
      lock.lock();
      // The caller may return (and its job go) as soon as running is 0: touch it no more.
      if (--job->running == 0) done_.notify_all();
    }
  }

  void runChunks(Job& job, int worker) {
    const bool outer = tInsidePool;
    tInsidePool = true;
    while (!job.failed.load(std::memory_order_relaxed)) {
      const std::int64_t begin = job.next.fetch_add(job.grain);
      if (begin >= job.count) break;
      try {
        job.call(job.fn, begin, std::min(job.count, begin + job.grain), worker);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!job.error) job.error = std::current_exception();
        job.failed = true;
      }
    }
    tInsidePool = outer;
  }

  std::mutex mutex_;
  std::condition_variable work_;
  std::condition_variable done_;
  std::deque<Job*> queue_;
  std::vector<std::thread> threads_;
  bool stop_ = false;
};

}  // namespace

int resolveThreads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int parallelWorkers(std::int64_t count, int threads, std::int64_t grain) {
  grain = std::max<std::int64_t>(grain, 1);
  const std::int64_t chunks = count > 0 ? (count - 1) / grain + 1 : 0;
  const std::int64_t wanted = std::min<std::int64_t>(resolveThreads(threads), kMaxWorkers);
  return static_cast<int>(std::max<std::int64_t>(1, std::min(wanted, chunks)));
}

namespace detail {

void parallelChunks(std::int64_t count, int threads, std::int64_t grain, ChunkCall call, void* fn) {
  if (count <= 0) return;
  grain = std::max<std::int64_t>(grain, 1);
  const int workers = parallelWorkers(count, threads, grain);
  if (workers == 1 || tInsidePool) {
    for (std::int64_t begin = 0; begin < count; begin += grain)
      call(fn, begin, std::min(count, begin + grain), 0);
    return;
  }
  Job job(count, grain, call, fn);
  Pool::instance().run(job, workers - 1);
}

}  // namespace detail
}  // namespace dc
