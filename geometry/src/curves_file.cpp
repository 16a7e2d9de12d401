#include "superclothoid/geometry/curves_file.h"

#include <stdexcept>

#include "superclothoid/geometry/curve_limits.h"

namespace sc::geometry {

AngleBasisCurve parseCurve(const JsonView& view, std::optional<CurveModel> modelFallback) {
  view.requireObject();
  std::optional<CurveModel> model = modelFallback;
  if (auto m = view.find("model")) {
    model = parseCurveModel(m->string());
    if (!model)
      m->fail("unknown model \"" + m->string() +
              "\" (expected clothoid, arcs, polyline, super-clothoid, super-circle or "
              "rigid-chain)");
  }
  if (!model) view.fail("missing required field \"model\"");
  const Vec2 r0 = view.at("r0").vec2();
  const double theta0 = view.at("theta0").number();
  const JsonView lengthsView = view.at("lengths");
  std::vector<double> lengths;
  for (const JsonView& l : lengthsView.elements()) lengths.push_back(l.positiveNumber());
  if (lengths.empty()) lengthsView.fail("expected at least one element length");
  const JsonView kappaView = view.at("kappa");
  std::vector<double> kappa = kappaView.numbers();
  const std::size_t expected = coordinateCount(*model, lengths.size());
  if (kappa.size() != expected)
    kappaView.fail("a " + std::string(curveModelName(*model)) + " curve with " +
                   std::to_string(lengths.size()) + " elements needs " + std::to_string(expected) +
                   " values, got " + std::to_string(kappa.size()));
  if (const auto bad = checkCurveLimits(*model, r0, theta0, lengths, kappa)) {
    JsonView where = view.at(bad->field);
    if (bad->index) where = where.at(*bad->index);
    where.fail(bad->message);
  }
  try {
    return AngleBasisCurve(*model, r0, theta0, std::move(lengths), std::move(kappa));
  } catch (const std::invalid_argument& e) {
    view.fail(e.what());
  }
}

CurveRecord parseCurveRecord(const JsonView& view) {
  CurveRecord record;
  record.curve = parseCurve(view);
  record.name = view.string("name", "");
  if (auto s = view.find("stroke")) record.stroke = static_cast<int>(s->integer());
  record.closed = view.boolean("closed", false);
  record.rmsError = view.number("rms_error", 0.0);
  record.maxError = view.number("max_error", 0.0);
  if (auto j = view.find("joined_to")) record.joinedTo = static_cast<int>(j->integer());
  if (auto a = view.find("corner_angle")) record.cornerAngle = a->number();
  if (auto c = view.find("color")) record.color = c->string();
  if (auto w = view.find("width")) record.strokeWidth = w->positiveNumber();
  return record;
}

CurvesDocument parseCurvesDocument(const JsonView& root) {
  root.requireObject();
  CurvesDocument doc;
  doc.width = root.number("width", 0.0);
  doc.height = root.number("height", 0.0);
  const JsonView curves = root.at("curves");
  for (const JsonView& c : curves.elements()) doc.curves.push_back(parseCurveRecord(c));
  for (std::size_t i = 0; i < doc.curves.size(); ++i) {
    const auto& joined = doc.curves[i].joinedTo;
    if (joined && (*joined < 0 || static_cast<std::size_t>(*joined) >= doc.curves.size()))
      curves.at(i)
          .at("joined_to")
          .fail("refers to curve " + std::to_string(*joined) + ", but the file has " +
                std::to_string(doc.curves.size()) + " curves");
  }
  return doc;
}

CurvesDocument readCurvesFile(const std::filesystem::path& file) {
  const JsonView::Document doc = JsonView::parseFile(file);
  return parseCurvesDocument(doc.root());
}

nlohmann::json toJson(const AngleBasisCurve& curve) {
  return {{"model", std::string(curveModelName(curve.model()))},
          {"r0", {curve.origin().x(), curve.origin().y()}},
          {"theta0", curve.startAngle()},
          {"lengths", curve.lengths()},
          {"kappa", curve.coordinates()}};
}

nlohmann::json toJson(const CurveRecord& record) {
  nlohmann::json j = toJson(record.curve);
  j["name"] = record.name;
  j["stroke"] = record.stroke;
  j["closed"] = record.closed;
  j["rms_error"] = record.rmsError;
  j["max_error"] = record.maxError;
  if (record.joinedTo) j["joined_to"] = *record.joinedTo;
  if (record.cornerAngle) j["corner_angle"] = *record.cornerAngle;
  if (record.color) j["color"] = *record.color;
  if (record.strokeWidth) j["width"] = *record.strokeWidth;
  return j;
}

nlohmann::json toJson(const CurvesDocument& document) {
  nlohmann::json j;
  if (document.width > 0) j["width"] = document.width;
  if (document.height > 0) j["height"] = document.height;
  j["curves"] = nlohmann::json::array();
  for (const CurveRecord& r : document.curves) j["curves"].push_back(toJson(r));
  return j;
}

void writeCurvesFile(const std::filesystem::path& file, const CurvesDocument& document) {
  writeFileAtomically(file, toJson(document).dump(2) + "\n");
}

}  // namespace sc::geometry
