#include "superclothoid/study/fits.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>

#include "superclothoid/fitting/sketch.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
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

void validate(const FitStudyOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("FitStudyOptions: ") + what);
  };
  require(!o.tolerances.empty(), "tolerances is empty");
  for (double t : o.tolerances) require(t > 0.0 && std::isfinite(t), "tolerances must be > 0");
  require(o.maxSegments >= 1, "maxSegments must be >= 1");
}

}  // namespace

std::vector<CorpusStroke> syntheticCorpus() {
  const double sp = 2.0;
  std::vector<CorpusStroke> c;
  auto add = [&](std::string name, std::vector<Vec2> pts) {
    c.push_back({"synthetic", std::move(name), std::move(pts), false});
  };
  add("euler-spiral", eulerSpiral(600.0, 0.02, sp));
  add("circle-arc",
      sampleCurve([](double t) { return Vec2(400 + 150 * std::cos(t), 400 - 150 * std::sin(t)); },
                  0.0, 1.5 * M_PI, sp));
  add("sine",
      sampleCurve([](double t) { return Vec2(100 + t, 300 + 60 * std::sin(2 * M_PI * t / 250)); },
                  0.0, 500.0, sp));
  add("ellipse-arc",
      sampleCurve([](double t) { return Vec2(400 + 250 * std::cos(t), 300 + 90 * std::sin(t)); },
                  0.1, 0.1 + 1.6 * M_PI, sp));
  add("archimedean-spiral",
      sampleCurve(
          [](double t) { return Vec2(400 + 12 * t * std::cos(t), 400 + 12 * t * std::sin(t)); },
          M_PI, 5 * M_PI, sp));
  add("log-spiral-curl", sampleCurve(
                             [](double t) {
                               const double r = 260 * std::exp(-0.25 * t);
                               return Vec2(400 + r * std::cos(t), 400 - r * std::sin(t));
                             },
                             0.0, 2.5 * M_PI, sp));
  add("s-curve",
      sampleCurve([](double t) { return Vec2(100 + t, 300 + 120 * std::tanh((t - 250) / 60)); },
                  0.0, 500.0, sp));
  std::mt19937 rng(12345);
  std::normal_distribution<double> noise(0.0, 0.5);
  auto noisy =
      sampleCurve([](double t) { return Vec2(100 + t, 300 + 60 * std::sin(2 * M_PI * t / 250)); },
                  0.0, 500.0, sp);
  for (Vec2& p : noisy) p += Vec2(noise(rng), noise(rng));
  add("noisy-sine", std::move(noisy));
  return c;
}

std::vector<CorpusStroke> bundledCorpus(const std::filesystem::path& dir,
                                        std::vector<std::string>* skipped) {
  std::vector<CorpusStroke> out;
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return out;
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
                       s.name.empty() ? "stroke" + std::to_string(i) : s.name, s.points, s.closed});
      }
    } catch (const std::exception& e) {
      if (skipped) skipped->push_back(file.filename().string() + ": " + e.what());
    }
  }
  return out;
}

const std::vector<CurveModel>& fitModels() {
  static const std::vector<CurveModel> models = {CurveModel::Clothoid, CurveModel::Arcs,
                                                 CurveModel::Polyline};
  return models;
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

const FitCount* FitStudy::find(std::size_t strokeIndex, double tolerance, CurveModel model) const {
  for (const FitCount& f : fits)
    if (f.strokeIndex == strokeIndex && f.tolerance == tolerance && f.model == model) return &f;
  return nullptr;
}

FitStudy runFitStudy(const FitStudyOptions& options, const Progress& progress) {
  validate(options);
  FitStudy study;
  study.options = options;
  std::vector<CorpusStroke> corpus = syntheticCorpus();
  if (options.includeBundled) {
    std::vector<CorpusStroke> bundled = bundledCorpus(options.sketchDir, &study.skipped);
    study.bundledStrokes = bundled.size();
    corpus.insert(corpus.end(), bundled.begin(), bundled.end());
  }
  if (options.maxStrokes > 0 && corpus.size() > options.maxStrokes)
    corpus.resize(options.maxStrokes);
  for (const CorpusStroke& s : corpus) study.strokes.push_back({s.corpus, s.name});

  for (std::size_t i = 0; i < corpus.size(); ++i)
    for (double tol : options.tolerances)
      for (CurveModel m : fitModels()) {
        FitCount f;
        f.corpus = corpus[i].corpus;
        f.stroke = corpus[i].name;
        f.strokeIndex = i;
        f.model = m;
        f.tolerance = tol;
        study.fits.push_back(f);
      }
  if (progress)
    progress("fits: " + std::to_string(study.fits.size()) + " fits over " +
             std::to_string(corpus.size()) + " strokes");
  std::vector<std::function<void()>> jobs;
  for (FitCount& f : study.fits)
    jobs.push_back([&f, &corpus, &options] {
      try {
        const std::size_t index = f.strokeIndex;
        f = countSegments(corpus[index], f.model, f.tolerance, options.maxSegments);
        f.strokeIndex = index;
      } catch (const std::exception&) {
        f.status = FitStatus::Skipped;
        f.segments = 0;
      }
    });
  runParallel(jobs, options.threads);
  return study;
}

}  // namespace sc::study
