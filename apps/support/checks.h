#pragma once
// Option checks with one readable line per rejection (CLI11's PositiveNumber and Range print
// the largest double in full, 300 digits), and the options that raise a run's limits
// (physics/limits.h; docs/DESIGN.md, Errors and failures).
#include <cmath>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/physics/limits.h"

namespace sc::app {

// A number in [lo, hi] (hi = inf: no upper bound); `open` excludes lo.
inline CLI::Validator numberIn(double lo, double hi = std::numeric_limits<double>::infinity(),
                               bool open = false) {
  using geometry::readableNumber;
  std::string description = open ? "> " + readableNumber(lo) : ">= " + readableNumber(lo);
  if (hi < std::numeric_limits<double>::infinity())
    description = (open ? "in (" : "in [") + readableNumber(lo) + ", " + readableNumber(hi) + "]";
  return CLI::Validator(
      [lo, hi, open, description](std::string& text) -> std::string {
        double x = 0.0;
        if (!CLI::detail::lexical_cast(text, x) || !std::isfinite(x))
          return "expected a number " + description + ", got \"" + text + "\"";
        if (open ? !(x > lo) : !(x >= lo))
          return "expected a number " + description + ", got " + text;
        if (!(x <= hi)) return "expected a number " + description + ", got " + text;
        return {};
      },
      "NUMBER " + description);
}
inline CLI::Validator positive() {
  return numberIn(0.0, std::numeric_limits<double>::infinity(), true);
}
inline CLI::Validator nonNegative() { return numberIn(0.0); }

// --max-frames, --max-steps, --max-elements and --time-limit (group "Limits").
inline void addRunLimitOptions(CLI::App& sub, physics::RunLimits& limits, double& timeLimit) {
  sub.add_option("--max-frames", limits.frames, "Most frames a run may record")
      ->capture_default_str()
      ->check(numberIn(1))
      ->group("Limits");
  sub.add_option("--max-steps", limits.steps, "Most time steps (duration / dt) a run may ask for")
      ->capture_default_str()
      ->check(numberIn(1))
      ->group("Limits");
  sub.add_option("--max-elements", limits.elements, "Most elements per rod")
      ->capture_default_str()
      ->check(numberIn(1))
      ->group("Limits");
  sub.add_option_function<double>(
         "--max-memory", [&limits](double gb) { limits.recordBytes = gb * 1e9; },
         "Most memory the recorded frames may take, GB (default 2)")
      ->check(positive())
      ->group("Limits");
  sub.add_option("--time-limit", timeLimit,
                 "Stop the simulation after this many seconds of wall-clock time, keeping what "
                 "it has (0: none)")
      ->capture_default_str()
      ->check(nonNegative())
      ->group("Limits");
}

}  // namespace sc::app
