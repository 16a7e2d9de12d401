#include "superclothoid/study/fig1.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "superclothoid/physics/world.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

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
  const AngleBasisCurve& fitted = fit.pieces.front().curve;
  track.segments = static_cast<int>(fitted.elementCount());
  track.fitRms = fit.pieces.front().rmsError;
  track.fitSamples = fitted.sample(600);
  track.fitNodes = fitted.nodePositions();
  const AngleBasisCurve world = fitted.mapped(1.0 / o.pixelsPerMeter, true, Vec2(0.0, 0.0));
  track.length = world.length();
  Material material;
  material.massPerLength = o.massPerLength;
  material.bendingStiffness = o.massPerLength * 9.81 * std::pow(track.length, 3) / o.gravityNumber;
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

CorpusStroke fig1Stroke(const std::filesystem::path& sketchDir) {
  // The paper's Fig. 1 / Fig. 6 subject is a cat's tail: the bundled cat sketch's tail when
  // present, else the synthetic curl.
  CorpusStroke stroke;
  for (const CorpusStroke& s : syntheticCorpus())
    if (s.name == "log-spiral-curl") stroke = s;
  for (const CorpusStroke& s : bundledCorpus(sketchDir, nullptr))
    if (s.corpus == "cat.svg" && s.name == "tail") stroke = s;
  return stroke;
}

Fig1Study runFig1Study(const Fig1StudyOptions& options, const Progress& progress) {
  if (progress) progress("Fig. 1: arcs + super-circle against clothoids + super-clothoid");
  Fig1Study study;
  study.options = options;
  study.stroke = fig1Stroke(options.sketchDir);
  std::vector<std::function<void()>> jobs;
  jobs.push_back(
      [&] { study.arcs = runFig1Track(study.stroke, CurveModel::Arcs, options.simulation); });
  jobs.push_back([&] {
    study.clothoids = runFig1Track(study.stroke, CurveModel::Clothoid, options.simulation);
  });
  runParallel(jobs, options.threads);
  return study;
}

}  // namespace sc::study
