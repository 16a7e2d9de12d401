// Stroke and sketch fitting: clean, split at corners, close, resample, select the model.
#include "superclothoid/fitting/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "angle_segmentation.h"
#include "fit_internal.h"
#include "foot_projection.h"
#include "spline_fit.h"
#include "superclothoid/geometry/angles.h"

namespace sc::fitting {
using namespace sc::geometry;

using namespace detail;

namespace {

std::string fieldError(const char* field, const std::string& expected, double got) {
  std::ostringstream s;
  s << "FitOptions." << field << " must be " << expected << ", got " << got;
  return s.str();
}

struct PieceFit {
  AngleBasisCurve curve;
  // RMS and max of the raw points' distances to the curve; the curve's largest distance to
  // the raw polyline; max is the larger of the two maxima (the Hausdorff distance).
  double rms = 0.0, max = 0.0, maxPoint = 0.0, maxCurve = 0.0;
  double target = 0.0;  // the RMS model selection aimed at (input units)
  bool metTarget = true;
  // Missed the target with a fit whose solve stopped at the iteration limit (or failed): the
  // cause may be the solver, not the model.
  bool cutOff = false;
  SplineFitEnd end = SplineFitEnd::Converged;  // how the chosen fit's solve ended
  int iterations = 0;
};

// A noisy polyline averaged over clusters of consecutive points spanning `spacing`: the ends
// are kept, `raw[k]` is the input index that represents point k.
struct Denoised {
  std::vector<Vec2> points;
  std::vector<std::size_t> raw;
};

Denoised denoise(const std::vector<Vec2>& pts, double spacing) {
  Denoised out;
  const std::size_t n = pts.size();
  out.points.push_back(pts.front());
  out.raw.push_back(0);
  std::size_t i = 1;
  while (i + 1 < n) {
    std::size_t j = i + 1;
    if (spacing > 0.0)
      while (j + 1 < n && (pts[j] - pts[i]).norm() < spacing) ++j;
    Vec2 mean(0, 0);
    for (std::size_t q = i; q < j; ++q) mean += pts[q];
    out.points.push_back(mean / static_cast<double>(j - i));
    out.raw.push_back((i + j - 1) / 2);
    i = j;
  }
  if (n >= 2) {
    out.points.push_back(pts.back());
    out.raw.push_back(n - 1);
  }
  return out;
}

// The coarse scan of strokes below the noise floor: points, and the most segments it tries
// (enough points per segment for the segmentation to place them).
constexpr int kScanPoints = 32;
constexpr int kScanPointsPerSegment = 6;

struct ScanResult {
  SplineFitResult best;
  int iterations = 0;
  bool met = false;           // best meets the target
  bool reachedNoise = false;  // the noise floor ended the scan
};

// Fit N = first..last on `points` and keep the fewest segments that meet `target`; below it,
// with noise, the count the noise justifies.
//
// Every N starts from the segmentation's guess (a least-squares fit of the tangent-angle
// profile: it sees the whole stroke, so it finds the breaks of the truth), with a short
// fixed-feet phase for robustness. A count whose fit stays far above the target while
// converging slowly is stopped early (it only has to be shown insufficient).
//
// With noise, each extra segment must pay for its two parameters: the score
// m RMS^2 / sigma^2 + 2 N log m (BIC with the estimated noise variance) picks the count once
// the fits are near the floor, and two counts in a row that do not improve it end the scan.
// A spurious segment passes with probability P(chi2_2 > 2 log m), 1.6% for 64 points.
ScanResult scanSegments(const std::vector<Vec2>& points, const FitOptions& options,
                        SplineFitSettings settings, double target, double noise, int first,
                        int last) {
  ScanResult out;
  AngleSegmentation segmentation(points, options.model);
  last = std::min(last, segmentation.maxSegments());
  first = std::min(first, last);
  const double m = static_cast<double>(points.size());
  const bool scored = options.segments == 0 && noise > 0.0;
  auto score = [&](const SplineFitResult& r) {
    return m * (r.rms * r.rms) / (noise * noise) +
           2.0 * static_cast<double>(r.curve.elementCount()) * std::log(m);
  };
  // Far above the noise a count that does not help is a poor local fit, not the floor.
  const double floorBand = 2.0 * std::max(options.noiseFactor, 1.0) * noise;
  if (options.segments == 0) settings.stopAboveRms = 1.5 * target;
  double bestScore = 0.0;
  bool have = false;
  int sinceBest = 0;
  // Counts that do not lower the RMS by 1% four times in a row, far above the target, are
  // chasing what no spline follows (an outlier spike, a scribble): the scan ends there, short
  // of the target, instead of fitting every count up to `last`.
  double lowest = 0.0;
  int stalled = 0;
  constexpr int kStalledCounts = 4;
  for (int n = first; n <= last; ++n) {
    SplineFitResult r = fitSpline(points, segmentation.initialCurve(n), settings);
    out.iterations += r.iterations;
    if (r.rms <= target) {
      out.best = std::move(r);
      out.met = true;
      return out;
    }
    if (have && !(r.rms < 0.99 * lowest)) {
      if (++stalled >= kStalledCounts && !(r.rms <= floorBand)) {
        if (!scored && r.rms < out.best.rms) out.best = std::move(r);
        return out;
      }
    } else {
      stalled = 0;
    }
    lowest = have ? std::min(lowest, r.rms) : r.rms;
    if (scored) {
      const double sc = score(r);
      const bool nearFloor = r.rms <= floorBand;
      if (!have || sc < bestScore) {
        bestScore = sc;
        out.best = std::move(r);
        sinceBest = 0;
      } else if (nearFloor && ++sinceBest >= 2) {
        out.reachedNoise = true;
        return out;
      }
    } else if (!have || r.rms < out.best.rms) {
      out.best = std::move(r);
    }
    have = true;
  }
  return out;
}

// `count` points: the two ends, and between them the means of equal runs of consecutive raw
// points (noise sigma / sqrt(run) for i.i.d. noise sigma); `run` is the raw points per mean.
std::vector<Vec2> runMeans(const std::vector<Vec2>& raw, int count, double* run) {
  const std::size_t n = raw.size();
  const std::size_t bins = static_cast<std::size_t>(count) - 2;
  std::vector<Vec2> out;
  out.reserve(bins + 2);
  out.push_back(raw.front());
  const std::size_t interior = n - 2;
  for (std::size_t b = 0; b < bins; ++b) {
    const std::size_t from = 1 + b * interior / bins, to = 1 + (b + 1) * interior / bins;
    Vec2 mean(0, 0);
    for (std::size_t i = from; i < to; ++i) mean += raw[i];
    out.push_back(mean / static_cast<double>(to - from));
  }
  out.push_back(raw.back());
  *run = static_cast<double>(interior) / static_cast<double>(bins);
  return out;
}

// Chords from a corner to the ends of a window shorter than the stroke's own, relative to it:
// the noise of a leg's two ends shortens it by a few sigma (at most ~20% of a 15 sigma window:
// a noisy 300 x 5 rectangle, sigma 0.2 px, keeps its 4 corners), while a polyline whose length
// is noise has chords well under half its arc (100000 points with 0.3 px of noise: under 0.5).
constexpr double kStraightLegs = 0.7;

// The curve is sampled every kCurveSampleSpacing tolerances for its distance to the input
// polyline: the reported maximum is then within 0.05 tolerance of the supremum.
constexpr double kCurveSampleSpacing = 0.1;

// A sparse piece's points with points added along its long edges: an edge longer than 4 times
// the piece's spacing h (the larger of its median edge and its length over `count`) is split
// into parts of at most h. A long edge among short ones is straight in the drawing (a side of
// a polygon, a line of an SVG path); without points along it nothing keeps the curve from
// bulging between its ends. Adds at most `count` points; a piece of even edges is unchanged.
std::vector<Vec2> splitLongEdges(const std::vector<Vec2>& raw, int count) {
  if (raw.size() < 3) return raw;
  std::vector<double> edges;
  for (std::size_t i = 1; i < raw.size(); ++i) edges.push_back((raw[i] - raw[i - 1]).norm());
  std::vector<double> sorted = edges;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  double total = 0.0;
  for (double e : edges) total += e;
  const double h = std::max(sorted[sorted.size() / 2], total / static_cast<double>(count));
  if (!(h > 0.0)) return raw;
  std::vector<Vec2> out{raw.front()};
  for (std::size_t i = 1; i < raw.size(); ++i) {
    if (edges[i - 1] > 4.0 * h) {
      const int parts = static_cast<int>(std::ceil(edges[i - 1] / h));
      for (int k = 1; k < parts; ++k)
        out.push_back(raw[i - 1] + (raw[i] - raw[i - 1]) * (static_cast<double>(k) / parts));
    }
    out.push_back(raw[i]);
  }
  return out;
}

// Fit one corner-free piece in its own normalized frame: `raw` are its input points (the
// errors are reported on them), `noise` the stroke's estimated noise level (the
// model-selection floor).
PieceFit fitPiece(const std::vector<Vec2>& raw, const FitOptions& options, bool closed,
                  double noise) {
  PieceFit out;
  // The fit points. A sparse stroke is fitted on its own points (interpolating would put
  // points on its chords, off the curve). A dense one is resampled by arc length, or, where
  // the noise matters, replaced by the means of equal runs of its points: where the noise
  // sets the floor (noiseFactor sigma above the tolerance), or where it dominates the
  // polyline's own geometry (the polyline is 1.5 times longer than the means' one). Their
  // noise is then known exactly, sigma / sqrt(run), and the selection floor and score rest on
  // it; the averaging bias, kappa w^2 / 24 over a run of length w, is far below sigma there.
  // A forced segment count needs enough points per segment (3 angle samples per clothoid).
  const int count = std::max(options.fitPoints, 3 * options.segments + 4);
  const double rawLength = cumulativeLength(raw).back();
  double run = 1.0;
  bool average = false;
  std::vector<Vec2> samples;
  if (raw.size() <= static_cast<std::size_t>(count)) {
    samples = splitLongEdges(raw, count);
  } else {
    if (raw.size() >= 2 * static_cast<std::size_t>(count)) {
      samples = runMeans(raw, count, &run);
      average = options.noiseFactor * noise > options.tolerance ||
                rawLength > 1.5 * cumulativeLength(samples).back();
    }
    if (!average) {
      run = 1.0;
      samples = resample(raw, count);
    }
  }
  const Vec2 offset = raw.front();
  // Normalized by the raw polyline's length (for a noise-dominated stroke longer than the
  // curve: only a unit).
  const double scale = std::max(rawLength, 1e-300);
  auto normalized = [&](std::vector<Vec2> v) {
    for (Vec2& p : v) p = (p - offset) / scale;
    return v;
  };
  const std::vector<Vec2> fitPoints = normalized(samples);
  const double fitNoise = run > 1.0 ? noise / std::sqrt(run) / scale
                                    : std::max(noise / scale, estimateNoise(fitPoints));
  const double target = std::max(options.tolerance / scale, options.noiseFactor * fitNoise);

  SplineFitSettings settings;
  settings.model = options.model;
  settings.closed = closed;
  settings.maxIterations = options.maxIterations;
  int first = 1, last = options.maxSegments;
  if (options.segments > 0) first = last = options.segments;
  // A closed arc spline or polyline needs enough elements to close: 2 arcs, 3 segments.
  if (closed && options.segments == 0) {
    if (options.model == CurveModel::Arcs) first = std::min(2, last);
    if (options.model == CurveModel::Polyline) first = std::min(3, last);
  }

  // Below the noise floor only the tolerance decides, and whether a count meets it can be
  // seen on fewer points: scan on a coarse copy, then refine the chosen count on all fit points
  // from the coarse curve (a few iterations). A count that met the tolerance on the coarse
  // points but not on all of them continues the scan there.
  ScanResult scan;
  bool chosen = false;
  const bool coarse =
      !average && options.segments == 0 && static_cast<int>(fitPoints.size()) >= 2 * kScanPoints;
  if (coarse) {
    const std::vector<Vec2> scanPoints = resample(normalized(raw), kScanPoints);
    const ScanResult c = scanSegments(scanPoints, options, settings, target, fitNoise, first,
                                      std::min(last, kScanPoints / kScanPointsPerSegment));
    out.iterations += c.iterations;
    if (c.met) {
      SplineFitSettings refine = settings;
      refine.alternations = 0;
      SplineFitResult fine = fitSpline(fitPoints, c.best.curve, refine);
      out.iterations += fine.iterations;
      if (fine.rms <= target) {
        scan.best = std::move(fine);
        scan.met = chosen = true;
      }
    }
    first = std::max(first, static_cast<int>(c.best.curve.elementCount()));
  }
  if (!chosen) {
    scan = scanSegments(fitPoints, options, settings, target, fitNoise, first, last);
    out.iterations += scan.iterations;
  }
  const SplineFitResult& best = scan.best;
  out.curve = best.curve.mapped(scale, false, offset);
  out.metTarget = options.segments > 0 || scan.met || scan.reachedNoise;
  out.cutOff = !out.metTarget &&
               (best.end == SplineFitEnd::IterationLimit || best.end == SplineFitEnd::Failed);
  out.target = target * scale;
  out.end = best.end;
  // The reported errors (docs/DESIGN.md, Fitting, 10): every raw point to its nearest point of
  // the curve, and the curve to the raw polyline.
  const std::vector<double> d = pointDistances(out.curve, raw);
  double sum = 0.0;
  for (double v : d) {
    sum += v * v;
    out.maxPoint = std::max(out.maxPoint, v);
  }
  out.rms = std::sqrt(sum / static_cast<double>(d.size()));
  out.maxCurve =
      curveToPolylineDistance(out.curve, raw, kCurveSampleSpacing * options.tolerance).distance;
  out.max = std::max(out.maxPoint, out.maxCurve);
  return out;
}

}  // namespace

std::string FitOptions::validate() const {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return fieldError("tolerance", "finite and > 0", tolerance);
  if (segments < 0) return fieldError("segments", ">= 0", segments);
  if (maxSegments < 1) return fieldError("maxSegments", ">= 1", maxSegments);
  if (!(cornerAngleDegrees > 0.0 && cornerAngleDegrees <= 180.0))
    return fieldError("cornerAngleDegrees", "in (0, 180]", cornerAngleDegrees);
  if (!(closedThreshold >= 0.0) || !std::isfinite(closedThreshold))
    return fieldError("closedThreshold", "finite and >= 0", closedThreshold);
  if (!(noiseFactor >= 0.0) || !std::isfinite(noiseFactor))
    return fieldError("noiseFactor", "finite and >= 0", noiseFactor);
  if (fitPoints < 8) return fieldError("fitPoints", ">= 8", fitPoints);
  if (maxIterations < 1) return fieldError("maxIterations", ">= 1", maxIterations);
  return {};
}

const char* fitStatusName(FitStatus status) {
  switch (status) {
    case FitStatus::Ok: return "ok";
    case FitStatus::ToleranceNotMet: return "tolerance-not-met";
    case FitStatus::NotConverged: return "not-converged";
    case FitStatus::Skipped: return "skipped";
  }
  return "ok";
}

StrokeFit fitStroke(const std::vector<Vec2>& input, const FitOptions& options, bool closed) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument(problem);
  StrokeFit fit;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (!std::isfinite(input[i].x()) || !std::isfinite(input[i].y())) {
      fit.status = FitStatus::Skipped;
      fit.message = "point " + std::to_string(i) + " is not finite";
      return fit;
    }
  }
  BoundingBox box;
  if (!input.empty()) box = {input.front(), input.front()};
  for (const Vec2& p : input) box.extend(p);
  const double diagonal = (box.max - box.min).norm();
  // Near-repeated: closer than rounding noise of the stroke's own size.
  const double minSpacing =
      1e-9 * std::max({diagonal, box.max.cwiseAbs().maxCoeff(), box.min.cwiseAbs().maxCoeff()});
  std::vector<Vec2> points = dropRepeatedPoints(input, minSpacing);
  if (points.size() < 2 || !(diagonal > 0.0)) {
    fit.status = FitStatus::Skipped;
    fit.message = "fewer than 2 distinct points";
    return fit;
  }
  const double length = cumulativeLength(points).back();
  const double gap = (points.back() - points.front()).norm();
  if (!closed && points.size() >= 4 && gap <= options.closedThreshold &&
      length > 4.0 * std::max(gap, options.tolerance))
    closed = true;
  if (closed && points.size() < 3) closed = false;
  if (closed) {
    if (gap <= 1e-6 * length) points.back() = points.front();
    else points.push_back(points.front());
  }
  fit.noiseLevel = estimateNoise(points);
  // Where the noise is comparable to the point spacing the polyline's own length and angles
  // are noise: average clusters spanning 3 sigma (the fit then sees sigma / sqrt(cluster)).
  const double clusterSpan = 3.0 * fit.noiseLevel;

  // Corners, found on the denoised polyline; a closed stroke with corners is unrolled to start
  // at its first corner and split like an open one, its last piece joining its first.
  //
  // The window scales with the stroke (3% of its length), which hides corners closer together
  // than it: the two ends of a thin shape's short side (a 300 x 5 rectangle) fall in one
  // window, which sees one U-turn. So the corners are looked for at windows halving down to
  // the finest the noise allows (15 sigma, and half the tolerance: a detail below it hardly
  // changes the fit's error), finest first; a corner found with a wider window is kept where
  // no corner found before lies within that window (the same corner, seen wider). Below the
  // stroke's own window a corner must also have straight legs (chords of at least 0.7 of the
  // window): where the noise exceeds the point spacing, short windows see the zigzag of the
  // noise, whose polyline is much longer than its chords.
  auto findCorners = [&](const std::vector<Vec2>& pts, bool isClosed) {
    std::vector<int> found;
    if (!options.detectCorners || pts.size() < 3) return found;
    const std::vector<double> s = cumulativeLength(pts);
    const double len = s.back();
    const double window =
        std::min(std::max({0.03 * len, 15.0 * fit.noiseLevel, 2.0 * options.tolerance}), 0.2 * len);
    const double finest =
        std::min(window, std::max(15.0 * fit.noiseLevel, 0.5 * options.tolerance));
    std::vector<double> windows{window};
    while (windows.back() > 2.0 * finest) windows.push_back(0.5 * windows.back());
    if (windows.back() > finest) windows.push_back(finest);
    const double closedLength = isClosed ? len + (pts.back() - pts.front()).norm() : 0.0;
    // `found` stays sorted, so the corner nearest a new one is a neighbour in it (or, around
    // the seam of a closed stroke, its first or last): O(log) per corner, where comparing with
    // every corner found was quadratic in a polyline of many corners.
    auto distance = [&](int a, int b) {
      double d = std::abs(s[static_cast<std::size_t>(a)] - s[static_cast<std::size_t>(b)]);
      return isClosed ? std::min(d, closedLength - d) : d;
    };
    for (auto w = windows.rbegin(); w != windows.rend(); ++w) {
      std::vector<int> more;
      const double legs = *w < window ? kStraightLegs : 0.0;
      for (int c : detectCorners(pts, *w, options.cornerAngleDegrees * std::numbers::pi / 180.0,
                                 isClosed, fit.noiseLevel, legs)) {
        bool seen = false;
        if (!found.empty()) {
          const auto at = std::lower_bound(found.begin(), found.end(), c);
          if (at != found.end()) seen = seen || distance(c, *at) < *w;
          if (at != found.begin()) seen = seen || distance(c, *(at - 1)) < *w;
          if (isClosed)
            seen = seen || distance(c, found.front()) < *w || distance(c, found.back()) < *w;
        }
        if (!seen) more.push_back(c);
      }
      found.insert(found.end(), more.begin(), more.end());
      std::sort(found.begin(), found.end());
    }
    return found;
  };
  Denoised smooth = denoise(points, clusterSpan);
  std::vector<int> corners = findCorners(smooth.points, closed);
  bool wrapJoin = false;
  if (closed && !corners.empty()) {
    const std::size_t start = smooth.raw[static_cast<std::size_t>(corners.front())];
    std::vector<Vec2> rotated;
    const std::size_t m = points.size() - 1;  // points.back() == points.front()
    for (std::size_t q = 0; q <= m; ++q) rotated.push_back(points[(start + q) % m]);
    points = std::move(rotated);
    smooth = denoise(points, clusterSpan);
    corners = findCorners(smooth.points, false);
    closed = false;
    wrapJoin = true;
  }
  // Pieces as index ranges [a, b] of the denoised polyline.
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  std::size_t from = 0;
  for (int c : corners) {
    const std::size_t at = static_cast<std::size_t>(c);
    if (at > from && at + 1 < smooth.points.size()) {
      ranges.emplace_back(from, at);
      from = at;
    }
  }
  ranges.emplace_back(from, smooth.points.size() - 1);

  double sumSquares = 0.0;
  std::size_t count = 0;
  bool allMet = true;
  std::optional<std::size_t> cutOff;  // the first piece that missed its target, cut off
  PieceFit cutOffFit;
  for (const auto& [a, b] : ranges) {
    const std::vector<Vec2> raw(points.begin() + static_cast<std::ptrdiff_t>(smooth.raw[a]),
                                points.begin() + static_cast<std::ptrdiff_t>(smooth.raw[b]) + 1);
    PieceFit pf = fitPiece(raw, options, closed, fit.noiseLevel);
    allMet = allMet && pf.metTarget;
    if (pf.cutOff && !cutOff) {
      cutOff = fit.pieces.size();
      cutOffFit = pf;
    }
    CurveRecord record;
    record.closed = closed;
    record.curve = pf.curve;
    record.rmsError = pf.rms;
    record.maxError = pf.max;
    fit.maxPointError = std::max(fit.maxPointError, pf.maxPoint);
    fit.maxCurveError = std::max(fit.maxCurveError, pf.maxCurve);
    fit.segments += static_cast<int>(pf.curve.elementCount());
    fit.solverIterations += pf.iterations;
    fit.maxError = std::max(fit.maxError, pf.max);
    sumSquares += pf.rms * pf.rms * static_cast<double>(raw.size());
    count += raw.size();
    fit.pieces.push_back(std::move(record));
  }
  auto join = [&](std::size_t to, std::size_t from) {
    const AngleBasisCurve& prev = fit.pieces[from].curve;
    fit.pieces[to].joinedTo = static_cast<int>(from);
    fit.pieces[to].cornerAngle =
        wrapAngle(fit.pieces[to].curve.startAngle() - prev.nodeAngle(prev.elementCount()));
  };
  for (std::size_t k = 1; k < fit.pieces.size(); ++k) join(k, k - 1);
  if (wrapJoin && fit.pieces.size() >= 2) join(0, fit.pieces.size() - 1);
  if (wrapJoin && fit.pieces.size() == 1) join(0, 0);
  fit.rmsError = std::sqrt(sumSquares / static_cast<double>(std::max<std::size_t>(count, 1)));
  if (cutOff) {
    fit.status = FitStatus::NotConverged;
    std::ostringstream m;
    m << std::setprecision(3) << "the least-squares solve";
    if (fit.pieces.size() > 1) m << " of piece " << *cutOff + 1 << " of " << fit.pieces.size();
    if (cutOffFit.end == SplineFitEnd::Failed)
      m << " found no curve near the stroke that it could evaluate";
    else
      m << " stopped after " << options.maxIterations
        << (options.maxIterations == 1 ? " iteration" : " iterations") << " without converging";
    m << " (rms " << cutOffFit.rms << " px against a target of " << cutOffFit.target << " px)";
    fit.message = m.str();
  } else if (!allMet) {
    fit.status = FitStatus::ToleranceNotMet;
    fit.message =
        "RMS above the target with " + std::to_string(options.maxSegments) + " segments per piece";
  }
  return fit;
}

SketchFit fitSketch(const Sketch& sketch, const FitOptions& options) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument(problem);
  SketchFit out;
  out.curves.width = sketch.width;
  out.curves.height = sketch.height;
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i) {
    const SketchStroke& stroke = sketch.strokes[i];
    const std::string name = stroke.name.empty() ? "stroke" + std::to_string(i) : stroke.name;
    const auto start = std::chrono::steady_clock::now();
    StrokeFit fit = fitStroke(stroke.points, options, stroke.closed);
    const auto stop = std::chrono::steady_clock::now();
    StrokeReport report;
    report.name = name;
    report.stroke = static_cast<int>(i);
    report.status = fit.status;
    report.message = fit.message;
    report.pieces = static_cast<int>(fit.pieces.size());
    report.segments = fit.segments;
    report.rmsError = fit.rmsError;
    report.maxError = fit.maxError;
    report.noiseLevel = fit.noiseLevel;
    report.seconds = std::chrono::duration<double>(stop - start).count();
    out.reports.push_back(report);
    const int base = static_cast<int>(out.curves.curves.size());
    for (std::size_t k = 0; k < fit.pieces.size(); ++k) {
      CurveRecord record = std::move(fit.pieces[k]);
      record.name = fit.pieces.size() == 1 ? name : name + "." + std::to_string(k);
      record.stroke = static_cast<int>(i);
      if (record.joinedTo) record.joinedTo = *record.joinedTo + base;
      record.color = stroke.color;
      record.strokeWidth = stroke.width;
      out.curves.curves.push_back(std::move(record));
    }
  }
  return out;
}

}  // namespace sc::fitting
