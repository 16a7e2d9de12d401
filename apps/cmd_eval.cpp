// `superclothoid eval CURVES.json`: evaluate the curves of a curves file (length, box, nodes,
// samples uniform in arc length) and print them as JSON on stdout.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command.h"
#include "superclothoid/geometry/curves_file.h"
#include "support/checks.h"

namespace sc::app {
using namespace sc::geometry;
namespace {

struct EvalOptions {
  std::string input;
  std::size_t samples = 9;
};

int runEval(const EvalOptions& options) {
  const CurvesDocument doc = readCurvesFile(options.input);
  nlohmann::json out = nlohmann::json::array();
  for (const CurveRecord& record : doc.curves) {
    const AngleBasisCurve& curve = record.curve;
    const BoundingBox box = curve.boundingBox();
    nlohmann::json points = nlohmann::json::array();
    for (const Vec2& p : curve.sample(options.samples)) points.push_back({p.x(), p.y()});
    nlohmann::json nodes = nlohmann::json::array();
    for (const Vec2& p : curve.nodePositions()) nodes.push_back({p.x(), p.y()});
    out.push_back({{"name", record.name},
                   {"model", std::string(curveModelName(curve.model()))},
                   {"elements", curve.elementCount()},
                   {"length", curve.length()},
                   {"end_angle", curve.nodeAngle(curve.elementCount())},
                   {"bounding_box", {{box.min.x(), box.min.y()}, {box.max.x(), box.max.y()}}},
                   {"nodes", nodes},
                   {"samples", points}});
  }
  std::cout << out.dump(2) << "\n";
  return kExitOk;
}

const CommandRegistration kEval{
    "eval", "Evaluate the curves of a curves file (length, bounding box, nodes, samples)", 90,
    [](CLI::App& sub) -> CommandRun {
      auto options = std::make_shared<EvalOptions>();
      sub.add_option("curves", options->input, "Curves file (JSON, as written by fit)")->required();
      sub.add_option("--samples,-n", options->samples, "Points per curve, uniform in arc length")
          ->capture_default_str()
          ->check(numberIn(2, 1000000));
      return [options] { return runEval(*options); };
    }};

}  // namespace
}  // namespace sc::app
