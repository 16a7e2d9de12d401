#pragma once
// The measured speed-accuracy front that the model choice (pipeline/include/superclothoid/pipeline/model_choice.h,
// "model no more than a scene needs") picks from: every undamped swinging-cantilever point of
// the study. The study writes it as model_choice.json; the build turns that file into the
// table compiled into the tool (cmake/model_choice_table.cmake).
//
// model_choice.json, one point per line:
//   {
//     "description": "...",
//     "generated_by": "superclothoid compare -o docs/results",
//     "scenario": {"length_m": 0.4, "gravity_number": 10, "duration_s": 2,
//                  "reference_elements": 64},
//     "time_step_s": 0.0005,
//     "front": [
//       {"model": "super-clothoid", "elements": 1, "rms_error_over_L": 0.0500561,
//        "cpu_per_simulated_s": 0.00482297},
//       ...
//     ]
//   }
// Numbers carry 6 significant digits; points whose run failed are left out.

#include <string>
#include <vector>

#include "superclothoid/physics/rod.h"
#include "superclothoid/study/swing.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::physics;

struct FrontEntry {
  RodModel model = RodModel::SuperClothoid;
  int elements = 1;
  double error = 0.0;                  // RMS centreline distance to the reference / L
  double cpuPerSimulatedSecond = 0.0;  // s of thread CPU per simulated s
};

struct FrontFile {
  std::string generatedBy;     // the command line of the run
  double length = 0.0;         // m
  double gravityNumber = 0.0;  // rhoS g L^3 / EI
  double duration = 0.0;       // s simulated
  int referenceElements = 0;
  double timeStep = 0.0;  // s
  std::vector<FrontEntry> front;
};

// The undamped points of the study with a finite error, in the study's order.
FrontFile modelFront(const SwingStudy& study, const std::string& generatedBy);
// The text of model_choice.json.
std::string modelFrontJson(const FrontFile& file);

}  // namespace sc::study
