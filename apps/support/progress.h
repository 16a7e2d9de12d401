#pragma once
// A one-line progress bar on stderr, redrawn in place; only when stderr is a terminal.
#include <unistd.h>

#include <iostream>
#include <string>

namespace sc::app {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled)
      : label_(std::move(label)), enabled_(enabled && ::isatty(STDERR_FILENO)) {}
  void update(int done, int total) {
    if (!enabled_) return;
    constexpr int kCells = 40;
    const int filled = total > 0 ? done * kCells / total : kCells;
    std::cerr << "\r" << label_ << " [" << std::string(filled, '#')
              << std::string(kCells - filled, '.') << "] " << done << "/" << total << std::flush;
    drawn_ = done < total;
    if (done == total) std::cerr << "\n";
  }
  // Ends a bar left unfinished (a run that stopped early), so the next line starts clean.
  void finish() {
    if (enabled_ && drawn_) std::cerr << "\n";
    drawn_ = false;
  }

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace sc::app
