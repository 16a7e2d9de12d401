#pragma once
// Internal: the worker threads of a World (StepOptions::threads; docs/DESIGN.md, Time
// stepping, "Threads"). run(count, task) calls task(k) once for every k in [0, count), on the
// workers and on the calling thread, and returns when all have returned. Which thread runs
// which k is left to scheduling: a task must write only what belongs to its k, so that the
// results do not depend on it. The caller takes tasks too and never waits for a worker that
// has not claimed one (on a loaded machine a worker may wake late: the caller then does the
// work itself).
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace sc::physics::detail {

// The threads a World uses for StepOptions::threads = `requested`: that many, or
// std::thread::hardware_concurrency (at least 1) for 0; always 1 in a WebAssembly build
// without pthreads (the studio engine), where no thread can be started.
int resolveThreads(int requested);

class WorkerPool {
 public:
  // `workers` threads besides the caller (>= 1).
  explicit WorkerPool(int workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int workers() const { return static_cast<int>(threads_.size()); }
  // An exception thrown by a task is rethrown here (that of the smallest k when several
  // throw), after every task has finished.
  void run(std::size_t count, const std::function<void(std::size_t)>& task);

 private:
  struct Job;
  void loop();
  static void work(Job& job);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<std::thread> threads_;
  std::shared_ptr<Job> job_;  // the current run (kept alive by the workers that took it)
  std::size_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace sc::physics::detail
