#pragma once
// Wall time of the pipeline's stages (StageReport::seconds).

#include <chrono>

namespace sc::pipeline::detail {

using Clock = std::chrono::steady_clock;

// Seconds since `start`.
inline double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace sc::pipeline::detail
