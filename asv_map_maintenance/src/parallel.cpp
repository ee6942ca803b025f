#include "parallel.h"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace asv_map_maintenance {

namespace {

// The helpers of every loop: created when a loop first asks for them, asleep on a condition
// variable between loops, joined at exit.
class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool pool;
    return pool;
  }

  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }

  // False when the pool is busy with another thread's loop (the caller then runs serially).
  bool run(std::int64_t n, std::int64_t chunk, int threads,
           const std::function<void(std::int64_t, std::int64_t, int)>& body) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || job_.body != nullptr) return false;
    while (static_cast<int>(helpers_.size()) < threads - 1) {
      const int index = static_cast<int>(helpers_.size()) + 1;
      helpers_.emplace_back([this, index] { helperLoop(index); });
    }
    job_ = Job{&body, n, chunk, threads - 1};
    next_.store(0);
    job_open_ = true;
    error_ = nullptr;
    ++generation_;
    lock.unlock();
    wake_.notify_all();
    claimChunks(0);
    lock.lock();
    // Helpers that have not woken yet stay out: the loop waits only for those with chunks.
    job_open_ = false;
    done_.wait(lock, [this] { return running_helpers_ == 0; });
    job_ = Job{};
    const std::exception_ptr error = error_;
    error_ = nullptr;
    lock.unlock();
    if (error) std::rethrow_exception(error);
    return true;
  }

 private:
  struct Job {
    const std::function<void(std::int64_t, std::int64_t, int)>* body = nullptr;
    std::int64_t n = 0;
    std::int64_t chunk = 1;
    int helpers = 0;  // helpers 1..helpers take part
  };

  void helperLoop(int index) {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      if (!job_open_ || index > job_.helpers) continue;
      ++running_helpers_;
      lock.unlock();
      claimChunks(index);
      lock.lock();
      if (--running_helpers_ == 0) done_.notify_one();
    }
  }

  void claimChunks(int worker) {
    inside_loop() = true;
    try {
      for (;;) {
        const std::int64_t begin = next_.fetch_add(job_.chunk);
        if (begin >= job_.n) break;
        (*job_.body)(begin, std::min(job_.n, begin + job_.chunk), worker);
      }
    } catch (...) {
      next_.store(job_.n);  // the others stop at their next chunk
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
    inside_loop() = false;
  }

 public:
  static bool& inside_loop() {
    static thread_local bool inside = false;
    return inside;
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;  // a new loop, or the end
  std::condition_variable done_;  // the last helper finished its chunks
  std::vector<std::thread> helpers_;
  Job job_;
  std::atomic<std::int64_t> next_{0};  // first item of the next chunk
  bool job_open_ = false;              // helpers may still join the current loop
  int running_helpers_ = 0;            // helpers inside the current loop
  std::uint64_t generation_ = 0;
  bool stopping_ = false;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

}  // namespace

int workerThreads(int configured) {
  if (configured > 0) return configured;
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof(cpus), &cpus) == 0) return std::max(1, CPU_COUNT(&cpus));
  return std::max(1u, std::thread::hardware_concurrency());
}

void parallelFor(std::int64_t n, std::int64_t chunk, int threads,
                 const std::function<void(std::int64_t, std::int64_t, int)>& body) {
  if (n <= 0) return;
  chunk = std::max<std::int64_t>(1, chunk);
  const std::int64_t chunks = (n + chunk - 1) / chunk;
  threads = static_cast<int>(std::min<std::int64_t>(std::max(1, threads), chunks));
  if (threads > 1 && !WorkerPool::inside_loop() &&
      WorkerPool::instance().run(n, chunk, threads, body)) {
    return;
  }
  for (std::int64_t begin = 0; begin < n; begin += chunk)
    body(begin, std::min(n, begin + chunk), 0);
}

}  // namespace asv_map_maintenance
