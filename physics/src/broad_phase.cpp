// Sweep and prune over boxes (broad_phase.h).
#include "superclothoid/physics/broad_phase.h"

#include <algorithm>
#include <numeric>

namespace sc::physics {
using namespace sc::geometry;

std::vector<std::pair<std::size_t, std::size_t>> overlappingPairs(
    const std::vector<BoundingBox>& boxes) {
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return boxes[a].min.x() < boxes[b].min.x() || (boxes[a].min.x() == boxes[b].min.x() && a < b);
  });
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<std::size_t> open;  // boxes whose x interval may still reach the sweep line
  for (const std::size_t i : order) {
    const double x = boxes[i].min.x();
    std::size_t kept = 0;
    for (const std::size_t j : open) {
      if (boxes[j].max.x() < x) continue;  // closed before this box starts: never again
      open[kept++] = j;
      if (boxes[i].min.y() <= boxes[j].max.y() && boxes[j].min.y() <= boxes[i].max.y())
        pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
    open.resize(kept);
    open.push_back(i);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<std::pair<std::size_t, std::size_t>> overlappingPairsBruteForce(
    const std::vector<BoundingBox>& boxes) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      if (boxesOverlap(boxes[i], boxes[j])) pairs.emplace_back(i, j);
  return pairs;
}

}  // namespace sc::physics
