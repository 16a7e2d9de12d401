#pragma once
// The curves file (docs/FORMATS.md, Curves file): what `superclothoid fit` writes and the
// simulator and renderer read.
//
// {"width": W, "height": H,            (canvas of the sketch, optional)
//  "curves": [{"name", "stroke", "model": "clothoid"|"arcs"|"polyline", "closed",
//              "r0": [x, y], "theta0", "lengths": [...], "kappa": [...],
//              "rms_error", "max_error",
//              "joined_to", "corner_angle",      (optional: pieces split at a corner)
//              "color", "width"}]}               (optional: stroke style from the SVG)

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/json_view.h"

namespace sc::geometry {

struct CurveRecord {
  std::string name;
  int stroke = -1;  // index of the input stroke; pieces split at corners share it
  bool closed = false;
  AngleBasisCurve curve;
  double rmsError = 0.0;  // RMS distance of the input points to the curve (input units)
  double maxError = 0.0;
  // This piece starts where curve `joinedTo` (index in the file) ends, turning by
  // cornerAngle = theta0(this) - theta_end(previous), wrapped to (-pi, pi].
  std::optional<int> joinedTo;
  std::optional<double> cornerAngle;
  std::optional<std::string> color;   // "#rrggbb"
  std::optional<double> strokeWidth;  // input units
};

struct CurvesDocument {
  double width = 0.0;  // canvas size in input units; 0 when unknown
  double height = 0.0;
  std::vector<CurveRecord> curves;
};

CurveRecord parseCurveRecord(const JsonView& view);
CurvesDocument parseCurvesDocument(const JsonView& root);
CurvesDocument readCurvesFile(const std::filesystem::path& file);

nlohmann::json toJson(const AngleBasisCurve& curve);  // model, r0, theta0, lengths, kappa
nlohmann::json toJson(const CurveRecord& record);
nlohmann::json toJson(const CurvesDocument& document);
void writeCurvesFile(const std::filesystem::path& file, const CurvesDocument& document);

// An angle-basis curve from the fields model, r0, theta0, lengths, kappa of `view`; the
// model may be given by `modelFallback` when the object has none.
AngleBasisCurve parseCurve(const JsonView& view,
                           std::optional<CurveModel> modelFallback = std::nullopt);

}  // namespace sc::geometry
