#pragma once
// Part 3 of the comparison study: how many segments clothoids, arcs and polylines need at
// equal tolerance, over the bundled sketches and a synthetic corpus; and the paper's Fig. 1
// case: one stroke fitted with arcs and with clothoids, simulated as a super-circle and a
// super-clothoid, with the curvature jumps at the nodes measured along the motion.

#include <filesystem>
#include <string>
#include <vector>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/physics/rod.h"

namespace sc::study {

struct CorpusStroke {
  std::string corpus;  // "synthetic" or the sketch file name
  std::string name;
  std::vector<Vec2> points;  // pixels
  bool closed = false;
};

// Synthetic strokes in pixels (about 300-900 px long, a point every ~2 px): Euler spiral,
// circular arc, sine wave, ellipse arc, Archimedean and logarithmic spirals, an S-curve and a
// sine with seeded Gaussian noise (sigma 0.5 px).
std::vector<CorpusStroke> syntheticCorpus();
// Every stroke of every .json / .svg sketch under `dir` (none when it does not exist);
// sketches that fail to read are skipped and named in `skipped`.
std::vector<CorpusStroke> bundledCorpus(const std::filesystem::path& dir,
                                        std::vector<std::string>* skipped);

struct FitCount {
  std::string corpus, stroke;
  CurveModel model = CurveModel::Clothoid;
  double tolerance = 1.0;  // px RMS
  FitStatus status = FitStatus::Ok;
  int segments = 0;
  double rmsError = 0.0, maxError = 0.0;  // px
  double length = 0.0;                   // px, polyline length of the stroke
  double cpuSeconds = 0.0;
};

FitCount countSegments(const CorpusStroke& stroke, CurveModel model, double tolerance,
                       int maxSegments);

// The Fig. 1 experiment.
struct Fig1Options {
  double tolerance = 1.0;        // px RMS for both fits
  double pixelsPerMeter = 1000;  // sketch px -> world m (y flipped)
  double gravityNumber = 3.0;    // rhoS g L^3 / EI
  double massPerLength = 0.02;   // kg/m
  double internalDamping = 0.01; // s
  double duration = 1.5;         // s
  double dt = 1e-3;              // s, fixed
  double frameInterval = 0.02;   // s
  int samples = 81;
};

struct Fig1Track {
  CurveModel fitModel = CurveModel::Clothoid;
  RodModel rodModel = RodModel::SuperClothoid;
  AngleBasisCurve fit;                      // px, as fitted
  int segments = 0;
  double fitRms = 0.0;                      // px
  std::vector<double> times;                // s
  std::vector<std::vector<Vec2>> frames;    // world m
  std::vector<std::vector<Vec2>> nodes;     // world m, node positions per frame
  std::vector<double> maxJump;              // max over interior nodes of |kappa+ - kappa-| L
  std::vector<double> rmsJump;              // RMS over interior nodes, times L
  std::vector<double> arcLength;            // s samples of the last frame's curvature
  std::vector<double> curvature;            // 1/m at arcLength, last frame
  double length = 0.0;                      // m
  bool ok = true;
  std::string message;
};

struct Fig1Result {
  CorpusStroke stroke;
  Fig1Track arcs, clothoids;
};

// One half of it: the stroke fitted with `fitModel` and simulated with the matching rod.
Fig1Track runFig1Track(const CorpusStroke& stroke, CurveModel fitModel, const Fig1Options& options);
Fig1Result runFig1(const CorpusStroke& stroke, const Fig1Options& options);

}  // namespace sc::study
