// Stroke pre-processing: repeated points, resampling, noise level, corners.
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

#include "fit_internal.h"
#include "superclothoid/geometry/angles.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

std::vector<Vec2> dropRepeatedPoints(const std::vector<Vec2>& points, double minSpacing) {
  std::vector<Vec2> kept;
  kept.reserve(points.size());
  for (const Vec2& p : points) {
    if (kept.empty() || (p - kept.back()).norm() > minSpacing) kept.push_back(p);
  }
  // Keep the true last point: it is an end of the stroke.
  if (!points.empty() && kept.size() >= 2 && kept.back() != points.back()) {
    if ((points.back() - kept[kept.size() - 2]).norm() > minSpacing) kept.back() = points.back();
  }
  return kept;
}

std::vector<double> cumulativeLength(const std::vector<Vec2>& points) {
  std::vector<double> s(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i)
    s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
  return s;
}

std::vector<Vec2> resample(const std::vector<Vec2>& points, int count) {
  if (points.size() <= 2 || count < 2) return points;
  const std::vector<double> s = cumulativeLength(points);
  const double total = s.back();
  if (!(total > 0.0)) return {points.front(), points.back()};
  const double spacing = total / (count - 1);
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(count));
  std::size_t k = 0;
  for (int i = 0; i < count; ++i) {
    const double target = (i == count - 1) ? total : spacing * i;
    while (k + 1 < s.size() - 1 && s[k + 1] < target) ++k;
    // Segment [k, k+1] contains target (s[k] <= target <= s[k+1] up to rounding).
    const double d0 = std::abs(target - s[k]);
    const double d1 = std::abs(s[k + 1] - target);
    if (std::min(d0, d1) <= 0.25 * spacing) {
      out.push_back(d0 <= d1 ? points[k] : points[k + 1]);
    } else {
      const double seg = s[k + 1] - s[k];
      const double t = seg > 0.0 ? (target - s[k]) / seg : 0.0;
      out.push_back(points[k] + t * (points[k + 1] - points[k]));
    }
  }
  out.front() = points.front();
  out.back() = points.back();
  // Snapping may repeat a point; drop repeats.
  std::vector<Vec2> unique;
  unique.reserve(out.size());
  for (const Vec2& p : out)
    if (unique.empty() || p != unique.back()) unique.push_back(p);
  if (unique.size() >= 2 && unique.back() != points.back()) unique.back() = points.back();
  return unique;
}

double estimateNoise(const std::vector<Vec2>& points) {
  if (points.size() < 8) return 0.0;
  std::vector<double> values;
  values.reserve(points.size());
  for (std::size_t i = 0; i + 3 < points.size(); ++i) {
    const Vec2 d3 = points[i + 3] - 3.0 * points[i + 2] + 3.0 * points[i + 1] - points[i];
    const Vec2 chord = points[i + 3] - points[i];
    const double len = chord.norm();
    if (!(len > 0.0)) continue;
    values.push_back(std::abs(perp(chord / len).dot(d3)));
  }
  if (values.size() < 5) return 0.0;
  auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  // median |N(0, 20 sigma^2)| = 0.6745 sqrt(20) sigma.
  return *mid / (0.67449 * std::sqrt(20.0));
}

namespace {

// Position at arc length `target` on the polyline (clamped). The cursor `k` is a segment index
// kept between calls: the targets of one scan move monotonically, so each cursor walks the
// polyline once (linear time, not a binary search per call).
Vec2 pointAt(const std::vector<Vec2>& points, const std::vector<double>& s, double target,
             std::size_t& k) {
  if (target <= 0.0 || target <= s.front()) return points.front();
  if (target >= s.back()) return points.back();
  while (k + 1 < s.size() - 1 && s[k + 1] <= target) ++k;
  while (k > 0 && s[k] > target) --k;
  const double seg = s[k + 1] - s[k];
  const double t = seg > 0.0 ? (target - s[k]) / seg : 0.0;
  return points[k] + t * (points[k + 1] - points[k]);
}

}  // namespace

std::vector<int> detectCorners(const std::vector<Vec2>& points, double window, double angle,
                               bool closed, double noise, double straightLegs) {
  std::vector<int> corners;
  const std::size_t n = points.size();
  if (n < 3 || !(window > 0.0)) return corners;
  // A closed stroke is unrolled three times so windows wrap around the seam.
  std::vector<Vec2> ring;
  std::size_t offset = 0;
  if (closed) {
    const std::size_t m = (points.front() - points.back()).norm() == 0.0 ? n - 1 : n;
    for (int rep = 0; rep < 3; ++rep)
      for (std::size_t i = 0; i < m; ++i) ring.push_back(points[i]);
    offset = m;
  } else {
    ring = points;
  }
  const std::vector<double> s = cumulativeLength(ring);
  const std::size_t count = closed ? (ring.size() / 3) : n;
  std::vector<double> turn(count, 0.0);
  std::size_t before = 0, after = 0, before3 = 0, after3 = 0;  // pointAt cursors
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = k + offset;
    if (!closed && (s[i] < window || s.back() - s[i] < window)) continue;
    const Vec2& p = ring[i];
    const Vec2 a = pointAt(ring, s, s[i] - window, before);
    const Vec2 b = pointAt(ring, s, s[i] + window, after);
    if (straightLegs > 0.0 && std::min((p - a).norm(), (b - p).norm()) < straightLegs * window)
      continue;
    const double wide = std::abs(turnAngle(p - a, b - p));
    if (wide <= angle) continue;
    const Vec2 a3 = pointAt(ring, s, s[i] - window / 3.0, before3);
    const Vec2 b3 = pointAt(ring, s, s[i] + window / 3.0, after3);
    const double narrow = std::abs(turnAngle(p - a3, b3 - p));
    if (narrow <= 0.8 * angle) continue;
    // The vertex stands out of the chord by more than the noise could push it.
    const Vec2 chord = b - a;
    const double offset =
        chord.norm() > 0.0 ? std::abs(perp(chord.normalized()).dot(p - a)) : (p - a).norm();
    if (offset <= 5.0 * noise) continue;
    // The vertex itself must turn: a corner sits on a vertex of the polyline.
    turn[k] = narrow;
  }
  // Non-maximum suppression within one window: candidate k is kept when no other candidate
  // nearer than the window (around the seam for a closed stroke) turns more (ties: the first).
  // The candidates in arc-length order (for a closed stroke with copies one period before and
  // after) and the sliding-window maximum of a monotone deque answer every window in O(c)
  // total for c candidates, where comparing every pair was quadratic (a sawtooth of 3e4
  // vertices, every one a candidate, took 9 s).
  struct Candidate {
    double s;
    double turn;
    std::size_t k;
    bool copy;
  };
  // The order of the maximum: more turn first, then the lower index.
  auto beats = [](const Candidate& x, const Candidate& y) {
    return x.turn > y.turn || (x.turn == y.turn && x.k < y.k);
  };
  const double period = closed ? s[offset + count] - s[offset] : 0.0;
  std::vector<Candidate> sorted;
  for (int copy = closed ? -1 : 0; copy <= (closed ? 1 : 0); ++copy)
    for (std::size_t k = 0; k < count; ++k)
      if (turn[k] > 0.0) sorted.push_back({s[k + offset] + copy * period, turn[k], k, copy != 0});
  // Already in s order: copies -1, 0, +1 each ascending and (at least) a period apart.
  const std::size_t c = sorted.size();
  std::deque<std::size_t> inWindow;  // candidates in (s - w, s + w), each beating those after it
  std::size_t next = 0;              // the first candidate not yet pushed
  for (std::size_t j = 0; j < c; ++j) {
    const Candidate& me = sorted[j];
    if (me.copy) continue;
    while (next < c && sorted[next].s < me.s + window) {
      while (!inWindow.empty() && !beats(sorted[inWindow.back()], sorted[next]))
        inWindow.pop_back();
      inWindow.push_back(next++);
    }
    while (sorted[inWindow.front()].s <= me.s - window) inWindow.pop_front();
    // A copy of itself in the window (a stroke shorter than two windows) is not another.
    if (sorted[inWindow.front()].k == me.k) corners.push_back(static_cast<int>(me.k));
  }
  std::sort(corners.begin(), corners.end());
  return corners;
}

}  // namespace sc::fitting::detail
