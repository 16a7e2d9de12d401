// Stroke and sketch fitting: clean, split at corners, close, resample, select the model.
#include "superclothoid/fitting/fit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "fit_internal.h"

namespace sc {

using namespace fit_detail;

namespace {

std::string fieldError(const char* field, const std::string& expected, double got) {
  std::ostringstream s;
  s << "FitOptions." << field << " must be " << expected << ", got " << got;
  return s.str();
}

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

struct PieceFit {
  AngleBasisCurve curve;
  double rms = 0.0, max = 0.0;
  bool metTarget = true;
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

// Fit one corner-free piece in its own normalized frame: `points` are fitted (denoised),
// `raw` are the input points the errors are reported on; `noise` is the noise level of
// `points` (the model-selection floor).
PieceFit fitPiece(const std::vector<Vec2>& points, const std::vector<Vec2>& raw,
                  const FitOptions& options, bool closed, double noise) {
  PieceFit out;
  const Vec2 offset = points.front();
  const std::vector<double> s = cumulativeLength(points);
  const double scale = std::max(s.back(), 1e-300);
  std::vector<Vec2> local(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) local[i] = (points[i] - offset) / scale;
  // A forced segment count needs enough points per segment (3 angle samples per clothoid).
  const int resampled = std::max(options.fitPoints, 3 * options.segments + 4);
  const std::vector<Vec2> fitPoints = resample(local, resampled);

  SplineFitSettings settings;
  settings.model = options.model;
  settings.closed = closed;
  settings.maxIterations = options.maxIterations;
  AngleSegmentation segmentation(fitPoints, options.model);
  // The floor is the noise of the points actually fitted: measured on them (denoising
  // averages clusters of unknown effective size), and at least what averaging can give.
  const double fitNoise = std::max(noise / scale, estimateNoise(fitPoints));
  const double target = std::max(options.tolerance / scale, options.noiseFactor * fitNoise);

  int first = 1, last = std::min(options.maxSegments, segmentation.maxSegments());
  if (options.segments > 0) first = last = std::min(options.segments, segmentation.maxSegments());
  // A closed arc spline or polyline needs enough elements to close: 2 arcs, 3 segments.
  if (closed && options.segments == 0) {
    if (options.model == CurveModel::Arcs) first = std::min(2, last);
    if (options.model == CurveModel::Polyline) first = std::min(3, last);
  }
  bool have = false;
  SplineFitResult best, previous;
  const double noiseTarget = options.noiseFactor * fitNoise;
  bool reachedNoise = false;
  // previous: the fit with the fewest segments that the later ones have not beaten by 5%.
  int stalled = 0;
  for (int n = first; n <= last; ++n) {
    SplineFitResult r = fitSpline(fitPoints, segmentation.initialCurve(n), settings);
    out.iterations += r.iterations;
    if (!have || r.rms < best.rms) best = r;
    have = true;
    if (r.rms <= target) {
      best = r;
      break;
    }
    // Segments that buy less than 5% of RMS near the noise level fit noise (with ~64 points
    // the noise alone gives ~2% per segment): after two such, keep the earlier count.
    if (n > first && options.segments == 0 && previous.rms <= 3.0 * noiseTarget &&
        r.rms > 0.95 * previous.rms) {
      if (++stalled == 2) {
        best = previous;
        reachedNoise = true;
        break;
      }
    } else {
      previous = r;
      stalled = 0;
    }
    if (n == first) previous = r;
  }
  out.curve = best.curve.mapped(scale, false, offset);
  out.metTarget = options.segments > 0 || best.rms <= target || reachedNoise;
  const std::vector<double> d = pointDistances(out.curve, raw);
  double sum = 0.0;
  for (double v : d) {
    sum += v * v;
    out.max = std::max(out.max, v);
  }
  out.rms = std::sqrt(sum / static_cast<double>(d.size()));
  return out;
}

}  // namespace

std::string FitOptions::validate() const {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance)) return fieldError("tolerance", "finite and > 0", tolerance);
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
  const double minSpacing = 1e-9 * std::max({diagonal, box.max.cwiseAbs().maxCoeff(), box.min.cwiseAbs().maxCoeff()});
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
  auto findCorners = [&](const std::vector<Vec2>& pts, bool isClosed) {
    std::vector<int> found;
    if (!options.detectCorners || pts.size() < 3) return found;
    const double len = cumulativeLength(pts).back();
    const double window = std::min(std::max({0.03 * len, 15.0 * fit.noiseLevel, 2.0 * options.tolerance}),
                                   0.2 * len);
    return detectCorners(pts, window, options.cornerAngleDegrees * std::numbers::pi / 180.0, isClosed,
                         fit.noiseLevel);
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
  for (const auto& [a, b] : ranges) {
    const std::vector<Vec2> piece(smooth.points.begin() + static_cast<std::ptrdiff_t>(a),
                                  smooth.points.begin() + static_cast<std::ptrdiff_t>(b) + 1);
    const std::vector<Vec2> raw(points.begin() + static_cast<std::ptrdiff_t>(smooth.raw[a]),
                                points.begin() + static_cast<std::ptrdiff_t>(smooth.raw[b]) + 1);
    const double perCluster = static_cast<double>(raw.size()) / static_cast<double>(piece.size());
    PieceFit pf = fitPiece(piece, raw, options, closed, fit.noiseLevel / std::sqrt(std::max(perCluster, 1.0)));
    allMet = allMet && pf.metTarget;
    CurveRecord record;
    record.closed = closed;
    record.curve = pf.curve;
    record.rmsError = pf.rms;
    record.maxError = pf.max;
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
  if (!allMet) {
    fit.status = FitStatus::ToleranceNotMet;
    fit.message = "RMS above the target with " + std::to_string(options.maxSegments) +
                  " segments per piece";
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

}  // namespace sc
