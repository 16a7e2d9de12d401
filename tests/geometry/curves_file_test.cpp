#include "superclothoid/geometry/curves_file.h"

#include <filesystem>

#include <gtest/gtest.h>

namespace sc {
using namespace sc::geometry;
namespace {

CurvesDocument parse(const std::string& text) {
  const auto doc = JsonView::parseString(text, "curves.json");
  return parseCurvesDocument(doc.root());
}

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CurvesFile, RoundTripsThroughAFile) {
  CurvesDocument doc;
  doc.width = 640;
  doc.height = 480;
  CurveRecord a;
  a.name = "stem";
  a.stroke = 0;
  a.curve = AngleBasisCurve(CurveModel::Clothoid, Vec2(1, 2), 0.3, {10, 20}, {0.1, -0.2, 0.05});
  a.rmsError = 0.4;
  a.maxError = 0.9;
  a.color = "#336699";
  a.strokeWidth = 3;
  CurveRecord b;
  b.name = "leaf";
  b.stroke = 0;
  b.curve = AngleBasisCurve(CurveModel::Polyline, Vec2(3, 4), -1.0, {1, 2, 3}, {0.5, -0.25});
  b.joinedTo = 0;
  b.cornerAngle = 1.2;
  doc.curves = {a, b};
  const auto file = std::filesystem::path(::testing::TempDir()) / "roundtrip_curves.json";
  writeCurvesFile(file, doc);
  const CurvesDocument back = readCurvesFile(file);
  ASSERT_EQ(back.curves.size(), 2u);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.curves[0].name, "stem");
  EXPECT_EQ(back.curves[0].curve.coordinates(), a.curve.coordinates());
  EXPECT_EQ(back.curves[0].curve.lengths(), a.curve.lengths());
  EXPECT_EQ(back.curves[0].curve.origin(), a.curve.origin());
  EXPECT_EQ(back.curves[0].color.value(), "#336699");
  EXPECT_EQ(back.curves[1].curve.model(), CurveModel::Polyline);
  EXPECT_EQ(back.curves[1].joinedTo.value(), 0);
  EXPECT_DOUBLE_EQ(back.curves[1].cornerAngle.value(), 1.2);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
}

TEST(CurvesFile, ErrorsNameFilePathAndExpectation) {
  EXPECT_EQ(errorOf(R"({"curves": [{"model": "clothoid", "r0": [0, 0], "lengths": [1],
                                    "kappa": [0, 0]}]})"),
            "curves.json: $.curves[0]: missing required field \"theta0\"");
  EXPECT_EQ(errorOf(R"({"curves": [{"model": "clothoid", "r0": [0, 0], "theta0": 0,
                                    "lengths": [1, -2], "kappa": [0, 0, 0]}]})"),
            "curves.json: $.curves[0].lengths[1]: expected a number > 0, got -2");
  EXPECT_EQ(errorOf(R"({"curves": [{"model": "arcs", "r0": [0, 0], "theta0": 0,
                                    "lengths": [1, 2], "kappa": [0]}]})"),
            "curves.json: $.curves[0].kappa: a arcs curve with 2 elements needs 2 values, got 1");
  EXPECT_EQ(errorOf(R"({"curves": [{"model": "spline", "r0": [0, 0], "theta0": 0,
                                    "lengths": [1], "kappa": [0]}]})")
                .substr(0, 52),
            "curves.json: $.curves[0].model: unknown model \"splin");
  EXPECT_EQ(errorOf(R"({"curves": [{"model": "arcs", "r0": "here", "theta0": 0,
                                    "lengths": [1], "kappa": [0]}]})"),
            "curves.json: $.curves[0].r0: expected [x, y], got a string");
  EXPECT_EQ(errorOf(R"({"curves": 3})"), "curves.json: $.curves: expected an array, got 3");
  EXPECT_NE(errorOf("{\"curves\": [\n  {,}]}").find("curves.json: line 2, column 4: invalid JSON"),
            std::string::npos)
      << errorOf("{\"curves\": [\n  {,}]}");
}

// Found by the JSON fuzzer: a number beyond double range escaped as nlohmann's out_of_range
// (the tool printed the library's exception text; the fuzz target aborted).
TEST(CurvesFile, NumberBeyondDoubleRangeIsAnInputErrorAtItsPosition) {
  const std::string text = "{\"strokes\": [{\"points\": [[1, 2],\n [1e656, 0]]}]}";
  try {
    (void)JsonView::parseString(text, "big.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "big.json");
    EXPECT_EQ(e.where(), "line 2, column 3");
    EXPECT_NE(std::string(e.what()).find("1e656"), std::string::npos) << e.what();
  }
}

// The cases of issue 19 that hung `eval` (the bounding box swept every quarter turn): refused
// by the limits (limits.h) with the file, the JSON path, the value and the limit, readably.
std::string curveWith(const std::string& theta0, const std::string& lengths,
                      const std::string& kappa) {
  return R"({"curves": [{"model": "clothoid", "r0": [0, 0], "theta0": )" + theta0 +
         R"(, "lengths": )" + lengths + R"(, "kappa": )" + kappa + "}]}";
}

TEST(CurvesFile, ValuesPastTheLimitsAreRefusedByName) {
  EXPECT_EQ(errorOf(curveWith("0", "[1]", "[1e10, 1e10]")),
            "curves.json: $.curves[0].kappa[0]: element 0 (length 1) turns by 1e10 rad, beyond "
            "the limit of 128 rad per element (the turning limit)");
  EXPECT_EQ(errorOf(curveWith("1e308", "[1]", "[0, 0]")),
            "curves.json: $.curves[0].theta0: expected |theta0| <= 1e6 rad (the angle limit: "
            "beyond it an angle has no meaningful value in double precision), got 1e308");
  const std::string straight = errorOf(curveWith("1e17", "[1]", "[0, 0]"));
  EXPECT_NE(straight.find("curves.json: $.curves[0].theta0: expected |theta0| <= 1e6 rad"),
            std::string::npos)
      << straight;
  EXPECT_NE(straight.find("got 1e17"), std::string::npos) << straight;
  EXPECT_EQ(errorOf(curveWith("0", "[1e308]", "[1, 1]")),
            "curves.json: $.curves[0].lengths[0]: expected an element length <= 1e12 (the "
            "length limit), got 1e308");
  EXPECT_EQ(errorOf(curveWith("0", "[6e11, 6e11]", "[0, 0, 0]")),
            "curves.json: $.curves[0].lengths: expected a total length <= 1e12 (the length "
            "limit), got 1.2e12");
  // Just under the limits: read.
  EXPECT_EQ(errorOf(curveWith("-9.9e5", "[1]", "[0, 255.9]")), "no error");
}

TEST(CurvesFile, MissingFileIsAnInputError) {
  EXPECT_THROW(readCurvesFile("/nonexistent/curves.json"), InputError);
}

}  // namespace
}  // namespace sc
