#pragma once
// Section 5 of the comparison study: the case of Fig. 1 and Fig. 6 of Bertails-Descoubes
// 2012 (a cat's tail). One stroke fitted with arcs and with clothoids, simulated as a
// super-circle and as a super-clothoid, with the curvature jumps at the nodes measured along
// the motion (G1 arcs jump, G2 clothoids do not).

#include <filesystem>
#include <string>
#include <vector>

#include "superclothoid/fitting/fit.h"
#include "superclothoid/physics/rod.h"
#include "superclothoid/study/common.h"
#include "superclothoid/study/fits.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;

struct Fig1Options {
  double tolerance = 1.0;         // px RMS for both fits
  double pixelsPerMeter = 1000;   // sketch px -> world m (y flipped)
  double gravityNumber = 3.0;     // rhoS g L^3 / EI
  double massPerLength = 0.02;    // kg/m
  double internalDamping = 0.01;  // s
  double duration = 1.5;          // s
  double dt = 1e-3;               // s, fixed
  double frameInterval = 0.02;    // s
  int samples = 81;               // centreline points per frame
};

struct Fig1Track {
  CurveModel fitModel = CurveModel::Clothoid;
  RodModel rodModel = RodModel::SuperClothoid;
  int segments = 0;
  double fitRms = 0.0;                    // px
  std::vector<Vec2> fitSamples;           // px, 600 points along the fit
  std::vector<Vec2> fitNodes;             // px, the fit's nodes
  std::vector<double> times;              // s, frame 0 at t = 0
  std::vector<std::vector<Vec2>> frames;  // world m
  std::vector<std::vector<Vec2>> nodes;   // world m, node positions per frame
  std::vector<double> maxJump;            // max over interior nodes of |kappa+ - kappa-| L
  std::vector<double> rmsJump;            // RMS over interior nodes, times L
  std::vector<double> arcLength;          // m, where the last frame's curvature is sampled
  std::vector<double> curvature;          // 1/m at arcLength, last frame
  double length = 0.0;                    // m
  bool ok = true;
  std::string message;  // why the run stopped, when !ok
};

// The stroke fitted with `fitModel` (no corner splitting: one rod), mapped to metres,
// clamped at its first point with its rest shape as drawn, simulated with the matching rod.
Fig1Track runFig1Track(const CorpusStroke& stroke, CurveModel fitModel, const Fig1Options& options);

struct Fig1StudyOptions {
  Fig1Options simulation;
  // The tail of cat.svg under this folder when it is there; else the synthetic
  // "log-spiral-curl" of syntheticCorpus() (also when empty).
  std::filesystem::path sketchDir;
  int threads = 2;
};

// The stroke Fig1StudyOptions::sketchDir selects.
CorpusStroke fig1Stroke(const std::filesystem::path& sketchDir);

struct Fig1Study {
  Fig1StudyOptions options;
  CorpusStroke stroke;
  Fig1Track arcs, clothoids;
};

Fig1Study runFig1Study(const Fig1StudyOptions& options, const Progress& progress = {});

}  // namespace sc::study
