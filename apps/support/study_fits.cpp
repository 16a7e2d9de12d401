#include "support/study_fits.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <random>

#include "superclothoid/fitting/sketch.h"
#include "superclothoid/physics/world.h"
#include "support/study_common.h"

namespace sc::study {
namespace {

double polylineLength(const std::vector<Vec2>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}

// Points of a parametric curve, resampled to one every `spacing` px of arc length.
template <class F>
std::vector<Vec2> sampleCurve(F f, double t0, double t1, double spacing) {
  std::vector<Vec2> dense;
  const int n = 4000;
  for (int i = 0; i <= n; ++i) dense.push_back(f(t0 + (t1 - t0) * i / n));
  std::vector<Vec2> out{dense.front()};
  double carried = 0.0;
  for (std::size_t i = 1; i < dense.size(); ++i) {
    carried += (dense[i] - dense[i - 1]).norm();
    if (carried >= spacing) {
      out.push_back(dense[i]);
      carried = 0.0;
    }
  }
  if ((out.back() - dense.back()).norm() > 1e-9) out.push_back(dense.back());
  return out;
}

// An Euler spiral by direct quadrature: theta = a s^2 / 2.
std::vector<Vec2> eulerSpiral(double length, double endCurvature, double spacing) {
  std::vector<Vec2> pts{Vec2(100, 400)};
  const int n = static_cast<int>(length / spacing);
  const double h = length / n;
  const double a = endCurvature / length;
  Vec2 p = pts.front();
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) * h;
    const double th = 0.5 * a * s * s;
    p += h * Vec2(std::cos(th), -std::sin(th));
    pts.push_back(p);
  }
  return pts;
}

}  // namespace

std::vector<CorpusStroke> syntheticCorpus() {
  const double sp = 2.0;
  std::vector<CorpusStroke> c;
  auto add = [&](std::string name, std::vector<Vec2> pts) {
    c.push_back({"synthetic", std::move(name), std::move(pts), false});
  };
  add("euler-spiral", eulerSpiral(600.0, 0.02, sp));
  add("circle-arc", sampleCurve([](double t) { return Vec2(400 + 150 * std::cos(t), 400 - 150 * std::sin(t)); },
                                0.0, 1.5 * M_PI, sp));
  add("sine", sampleCurve([](double t) { return Vec2(100 + t, 300 + 60 * std::sin(2 * M_PI * t / 250)); },
                          0.0, 500.0, sp));
  add("ellipse-arc", sampleCurve([](double t) { return Vec2(400 + 250 * std::cos(t), 300 + 90 * std::sin(t)); },
                                 0.1, 0.1 + 1.6 * M_PI, sp));
  add("archimedean-spiral",
      sampleCurve([](double t) { return Vec2(400 + 12 * t * std::cos(t), 400 + 12 * t * std::sin(t)); },
                  M_PI, 5 * M_PI, sp));
  add("log-spiral-curl",
      sampleCurve([](double t) {
        const double r = 260 * std::exp(-0.25 * t);
        return Vec2(400 + r * std::cos(t), 400 - r * std::sin(t));
      }, 0.0, 2.5 * M_PI, sp));
  add("s-curve", sampleCurve([](double t) { return Vec2(100 + t, 300 + 120 * std::tanh((t - 250) / 60)); },
                             0.0, 500.0, sp));
  std::mt19937 rng(12345);
  std::normal_distribution<double> noise(0.0, 0.5);
  auto noisy = sampleCurve([](double t) { return Vec2(100 + t, 300 + 60 * std::sin(2 * M_PI * t / 250)); },
                           0.0, 500.0, sp);
  for (Vec2& p : noisy) p += Vec2(noise(rng), noise(rng));
  add("noisy-sine", std::move(noisy));
  return c;
}

std::vector<CorpusStroke> bundledCorpus(const std::filesystem::path& dir,
                                        std::vector<std::string>* skipped) {
  std::vector<CorpusStroke> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".json" || ext == ".svg") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    try {
      const Sketch sketch = readSketch(file);
      for (std::size_t i = 0; i < sketch.strokes.size(); ++i) {
        const SketchStroke& s = sketch.strokes[i];
        if (s.points.size() < 3) continue;
        out.push_back({file.filename().string(),
                       s.name.empty() ? "stroke" + std::to_string(i) : s.name, s.points,
                       s.closed});
      }
    } catch (const std::exception& e) {
      if (skipped) skipped->push_back(file.filename().string() + ": " + e.what());
    }
  }
  return out;
}

FitCount countSegments(const CorpusStroke& stroke, CurveModel model, double tolerance,
                       int maxSegments) {
  FitCount r;
  r.corpus = stroke.corpus;
  r.stroke = stroke.name;
  r.model = model;
  r.tolerance = tolerance;
  r.length = polylineLength(stroke.points);
  FitOptions options;
  options.model = model;
  options.tolerance = tolerance;
  options.maxSegments = maxSegments;
  // Resample finely enough that a polyline of maxSegments still has points to fit.
  options.fitPoints = std::max(64, 4 * maxSegments);
  const double start = threadCpuSeconds();
  const StrokeFit fit = fitStroke(stroke.points, options, stroke.closed);
  r.cpuSeconds = threadCpuSeconds() - start;
  r.status = fit.status;
  r.segments = fit.segments;
  r.rmsError = fit.rmsError;
  r.maxError = fit.maxError;
  return r;
}

Fig1Track runFig1Track(const CorpusStroke& stroke, CurveModel fitModel, const Fig1Options& o) {
  Fig1Track track;
  track.fitModel = fitModel;
  track.rodModel = toRodModel(fitModel);
  FitOptions fo;
  fo.model = fitModel;
  fo.tolerance = o.tolerance;
  fo.detectCorners = false;  // one rod per stroke
  const StrokeFit fit = fitStroke(stroke.points, fo, false);
  if (fit.pieces.empty()) {
    track.ok = false;
    track.message = "fit produced no curve: " + fit.message;
    return track;
  }
  track.fit = fit.pieces.front().curve;
  track.segments = static_cast<int>(track.fit.elementCount());
  track.fitRms = fit.pieces.front().rmsError;
  const AngleBasisCurve world = track.fit.mapped(1.0 / o.pixelsPerMeter, true, Vec2(0.0, 0.0));
  track.length = world.length();
  Material material;
  material.massPerLength = o.massPerLength;
  material.bendingStiffness =
      o.massPerLength * 9.81 * std::pow(track.length, 3) / o.gravityNumber;
  material.internalDamping = o.internalDamping;
  World w(Vec2(0.0, -9.81));
  w.addRod(Rod("fig1", track.rodModel, world, material));
  w.options().maxStep = o.dt;
  w.options().adaptive = false;
  const Rod& rod = w.rod(0);
  auto record = [&](double t) {
    track.times.push_back(t);
    track.frames.push_back(rod.sample(static_cast<std::size_t>(o.samples)));
    const AngleBasisCurve& c = rod.curve();
    track.nodes.push_back(c.nodePositions());
    const auto& s = c.nodeAbscissae();
    const double delta = 1e-9 * track.length;
    double maxJ = 0.0, sum = 0.0;
    const std::size_t interior = s.size() >= 2 ? s.size() - 2 : 0;
    for (std::size_t j = 1; j + 1 < s.size(); ++j) {
      const double jump =
          std::abs(c.curvature(s[j] + delta) - c.curvature(s[j] - delta)) * track.length;
      maxJ = std::max(maxJ, jump);
      sum += jump * jump;
    }
    track.maxJump.push_back(maxJ);
    track.rmsJump.push_back(interior ? std::sqrt(sum / double(interior)) : 0.0);
  };
  try {
    record(0.0);
    const int frames = static_cast<int>(std::lround(o.duration / o.frameInterval));
    for (int k = 1; k <= frames; ++k) {
      w.advanceTo(k * o.frameInterval);
      record(k * o.frameInterval);
    }
  } catch (const std::exception& e) {
    track.ok = false;
    track.message = e.what();
  }
  const AngleBasisCurve& c = rod.curve();
  const int n = 800;
  for (int i = 0; i <= n; ++i) {
    const double s = track.length * i / n;
    track.arcLength.push_back(s);
    track.curvature.push_back(c.curvature(s));
  }
  return track;
}

Fig1Result runFig1(const CorpusStroke& stroke, const Fig1Options& options) {
  Fig1Result r;
  r.stroke = stroke;
  r.arcs = runFig1Track(stroke, CurveModel::Arcs, options);
  r.clothoids = runFig1Track(stroke, CurveModel::Clothoid, options);
  return r;
}

}  // namespace sc::study
