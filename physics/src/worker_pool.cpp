// The worker threads of a World (worker_pool.h).
#include "worker_pool.h"

#include <atomic>
#include <limits>

namespace sc::physics::detail {

int resolveThreads(int requested) {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  (void)requested;
  return 1;
#else
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
#endif
}

struct WorkerPool::Job {
  const std::function<void(std::size_t)>* task = nullptr;
  std::size_t count = 0;
  std::atomic<std::size_t> next{0};  // the next unclaimed k
  std::atomic<std::size_t> done{0};  // finished tasks
  std::mutex mutex;
  std::condition_variable finished;
  std::exception_ptr error;
  std::size_t errorIndex = std::numeric_limits<std::size_t>::max();
};

WorkerPool::WorkerPool(int workers) {
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int k = 0; k < workers; ++k) threads_.emplace_back([this] { loop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

// Claims and runs tasks until none is left. A task claimed (k < count) is finished before
// run returns, so `job.task` is alive while it runs; a late worker claims k >= count and
// touches nothing else.
void WorkerPool::work(Job& job) {
  for (;;) {
    const std::size_t k = job.next.fetch_add(1);
    if (k >= job.count) return;
    try {
      (*job.task)(k);
    } catch (...) {
      std::lock_guard<std::mutex> lock(job.mutex);
      if (k < job.errorIndex) {
        job.errorIndex = k;
        job.error = std::current_exception();
      }
    }
    if (job.done.fetch_add(1) + 1 == job.count) {
      std::lock_guard<std::mutex> lock(job.mutex);
      job.finished.notify_all();
    }
  }
}

void WorkerPool::loop() {
  std::size_t seen = 0;
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
    }
    if (job) work(*job);  // null: the run ended before this worker woke
  }
}

void WorkerPool::run(std::size_t count, const std::function<void(std::size_t)>& task) {
  if (count == 0) return;
  auto job = std::make_shared<Job>();
  job->task = &task;
  job->count = count;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = job;
    ++generation_;
  }
  wake_.notify_all();
  work(*job);
  {
    std::unique_lock<std::mutex> lock(job->mutex);
    job->finished.wait(lock, [&] { return job->done.load() == job->count; });
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (job_ == job) job_.reset();
  }
  if (job->error) std::rethrow_exception(job->error);
}

}  // namespace sc::physics::detail
