#pragma once
// Broad phase of contact detection (docs/DESIGN.md, 6. Constraints and contact): the pairs of
// axis-aligned boxes that overlap, by sweep and prune along x (sort the boxes by their lower
// x, sweep with the set of boxes still open). O(n log n + k) for n boxes and k pairs when the
// boxes are spread along x, as rods in a drawing are.

#include <cstddef>
#include <utility>
#include <vector>

#include "superclothoid/geometry/types.h"

namespace sc::physics {

// Every pair (i, j), i < j, of boxes that overlap (closed boxes: touching counts), sorted.
std::vector<std::pair<std::size_t, std::size_t>> overlappingPairs(
    const std::vector<sc::geometry::BoundingBox>& boxes);

// The same by checking every pair (the reference of the tests).
std::vector<std::pair<std::size_t, std::size_t>> overlappingPairsBruteForce(
    const std::vector<sc::geometry::BoundingBox>& boxes);

// Whether two closed boxes overlap.
inline bool boxesOverlap(const sc::geometry::BoundingBox& a, const sc::geometry::BoundingBox& b) {
  return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() && a.min.y() <= b.max.y() &&
         b.min.y() <= a.max.y();
}

}  // namespace sc::physics
