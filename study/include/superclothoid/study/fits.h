#pragma once
// Section 4 of the comparison study: how many segments clothoids, arcs and polylines need at
// equal tolerance, over a synthetic corpus and the bundled sketches (the fitting of Fig. 1
// and of section 6.1 "Geometric accuracy and smoothness" of Bertails-Descoubes 2012: G2
// clothoids against G1 arcs).

#include <filesystem>
#include <string>
#include <vector>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/study/common.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

struct CorpusStroke {
  std::string corpus;  // "synthetic" or the sketch file name
  std::string name;
  std::vector<Vec2> points;  // pixels
  bool closed = false;
};

// Synthetic strokes in pixels (about 300-900 px long, a point every ~2 px): Euler spiral,
// circular arc (radius 150 px, 1.5 pi), sine wave, ellipse arc, Archimedean and logarithmic
// spirals, an S-curve and a sine with seeded Gaussian noise (sigma 0.5 px).
std::vector<CorpusStroke> syntheticCorpus();
// Every stroke of every .json / .svg sketch under `dir` (none when it does not exist), files
// in name order; sketches that fail to read are skipped and named in `skipped`.
std::vector<CorpusStroke> bundledCorpus(const std::filesystem::path& dir,
                                        std::vector<std::string>* skipped);

// The fitted models, in the order of the study's tables.
const std::vector<CurveModel>& fitModels();

struct FitCount {
  std::string corpus, stroke;
  std::size_t strokeIndex = 0;  // in FitStudy::strokes
  CurveModel model = CurveModel::Clothoid;
  double tolerance = 1.0;  // px RMS
  FitStatus status = FitStatus::Ok;
  int segments = 0;
  double rmsError = 0.0, maxError = 0.0;  // px
  double length = 0.0;                    // px, polyline length of the stroke
  double cpuSeconds = 0.0;
};

// fitStroke with model selection (the fewest segments, at most maxSegments, meeting the
// tolerance).
FitCount countSegments(const CorpusStroke& stroke, CurveModel model, double tolerance,
                       int maxSegments);

struct FitStudyOptions {
  std::vector<double> tolerances = {0.5, 1.0, 2.0};  // px RMS
  int maxSegments = 48;
  bool includeBundled = true;  // add every stroke of the sketches under sketchDir
  std::filesystem::path sketchDir;
  std::size_t maxStrokes = 0;  // keep only the first strokes of the corpus (0: all)
  int threads = 2;
};

struct StrokeName {
  std::string corpus, name;
};

struct FitStudy {
  FitStudyOptions options;
  std::vector<StrokeName> strokes;   // the corpus: synthetic first, then bundled
  std::size_t bundledStrokes = 0;    // how many of them came from the sketches
  std::vector<std::string> skipped;  // sketches that could not be read: "file: why"
  // One per stroke, tolerance and model (fitModels()), in that order. A fit that threw has
  // status Skipped and 0 segments.
  std::vector<FitCount> fits;

  const FitCount* find(std::size_t strokeIndex, double tolerance, CurveModel model) const;
};

// Throws std::invalid_argument naming a bad option.
FitStudy runFitStudy(const FitStudyOptions& options, const Progress& progress = {});

}  // namespace sc::study
