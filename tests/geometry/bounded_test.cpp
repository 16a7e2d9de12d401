// Bounded geometry (issue 19): the bounding box takes time independent of the turning and
// contains the curve, exactly up to four turns of a spiral and within a stated margin beyond;
// the limits of limits.h are checked with messages that name the value and the limit.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/curve_limits.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/limits.h"

namespace sc {
using namespace sc::geometry;
namespace {

// Curve points are evaluated to ~1e-13 of the element's length (the generalized Fresnel
// bound, docs/DESIGN.md, 3); a sample may stand outside the box by that much.
constexpr double kContainTol = 1e-12;

// Brute force: `count` points of every element, uniform in its abscissa.
BoundingBox denseBox(const AngleBasisCurve& curve, int count) {
  BoundingBox box{curve.origin(), curve.origin()};
  for (std::size_t e = 0; e < curve.elementCount(); ++e) {
    const ClothoidElement& el = curve.element(e);
    for (int i = 0; i <= count; ++i) box.extend(el.position(el.length * i / count));
  }
  return box;
}

bool contains(const BoundingBox& outer, const BoundingBox& inner, double tol) {
  return (inner.min.array() >= outer.min.array() - tol).all() &&
         (inner.max.array() <= outer.max.array() + tol).all();
}

double excess(const BoundingBox& outer, const BoundingBox& inner) {
  return (inner.min - outer.min).cwiseAbs().maxCoeff() +
         (outer.max - inner.max).cwiseAbs().maxCoeff();
}

struct Case {
  const char* name;
  CurveModel model;
  std::vector<double> lengths;
  std::vector<double> coordinates;
  // The box's largest excess over the dense samples, relative to the box's size.
  double margin;
};

// Elements just under the turning limit (128 rad): spirals winding in (|kappa| growing),
// winding out, an S through an inflection, an arc of 20 turns, a spiral that starts curved.
// Margins: where the spiral turns at most four times from its least |kappa| the box is exact
// (the dense samples, 4e5 per element, reach each extremum to spacing^2 kappa / 8 < 1e-9 of
// the size); beyond, the osculating circle after four turns is nested in the earlier turns
// for these spirals, so the box stays exact; the arc's circle is exact. Measured: at most 7e-11
// absolute (boxes of 0.01-0.5), the sampling error.
const Case kCases[] = {
    {"wind-in", CurveModel::Clothoid, {1.0}, {0.0, 254.0}, 1e-8},
    {"wind-out", CurveModel::Clothoid, {1.0}, {254.0, 0.0}, 1e-8},
    {"inflection", CurveModel::Clothoid, {1.0}, {-250.0, 250.0}, 1e-8},
    {"arc", CurveModel::Arcs, {1.0}, {127.0}, 1e-8},
    {"curved-start", CurveModel::Clothoid, {1.0}, {100.0, 154.0}, 1e-8},
    {"two elements", CurveModel::Clothoid, {0.5, 0.5}, {-200.0, 60.0, 250.0}, 1e-8},
};

TEST(BoundedGeometry, BoxOfLargeTurningContainsDenseSamplesAndIsTight) {
  for (const Case& c : kCases) {
    const AngleBasisCurve curve(c.model, Vec2(0.2, -0.1), 0.7, c.lengths, c.coordinates);
    for (std::size_t e = 0; e < curve.elementCount(); ++e)
      ASSERT_LE(elementTurning(curve.element(e)), limits::kGeometryMaxElementTurning) << c.name;
    ASSERT_FALSE(
        checkCurveLimits(c.model, curve.origin(), curve.startAngle(), c.lengths, c.coordinates))
        << c.name << ": just under the limits";
    const BoundingBox box = curve.boundingBox();
    const BoundingBox dense = denseBox(curve, 400000);
    EXPECT_TRUE(contains(box, dense, kContainTol)) << c.name;
    const double size = std::max(box.width(), box.height());
    EXPECT_LE(excess(box, dense), c.margin * size) << c.name;
  }
}

// Far beyond the limit (the constructor does not check it; a solver's trial curve may turn
// like this): the box still comes at once (a hang here before: one Fresnel evaluation per
// quarter turn) and contains every sample. 1e6 rad is 159155 turns.
TEST(BoundedGeometry, BoxOfHugeTurningIsBoundedAndContainsTheCurve) {
  for (const auto& coordinates : {std::vector<double>{0.0, 2e6}, std::vector<double>{2e6, 0.0},
                                  std::vector<double>{-2e6, 2e6}}) {
    const AngleBasisCurve spiral(CurveModel::Clothoid, Vec2(0, 0), 0.0, {1.0}, coordinates);
    EXPECT_GT(elementTurning(spiral.element(0)), 9e5);
    const BoundingBox box = spiral.boundingBox();
    EXPECT_TRUE(contains(box, denseBox(spiral, 100000), kContainTol));
    // The spiral's outer turns (radius 1 / kappa near the least |kappa|) hold it: the box is
    // no larger than the unit element could reach.
    EXPECT_LE(std::max(box.width(), box.height()), 2.0);
  }
  const AngleBasisCurve arc(CurveModel::Arcs, Vec2(1, 2), 0.0, {1.0}, {1e10});
  const BoundingBox box = arc.boundingBox();
  // A circle of radius 1e-10 through (1, 2), centre (1, 2 + 1e-10): exact up to rounding.
  EXPECT_NEAR(box.min.x(), 1.0 - 1e-10, 1e-15);
  EXPECT_NEAR(box.max.x(), 1.0 + 1e-10, 1e-15);
  EXPECT_NEAR(box.max.y(), 2.0 + 2e-10, 1e-15);
}

// Angles too large to mean anything still give a box at once (they hung: the quarter-turn
// loop never advanced past 2^53 quarter turns).
TEST(BoundedGeometry, BoxOfMeaninglessAnglesFinishes) {
  for (double theta0 : {1e17, 1e308, -1e308}) {
    const AngleBasisCurve straight(CurveModel::Clothoid, Vec2(0, 0), theta0, {1.0}, {0.0, 0.0});
    const BoundingBox box = straight.boundingBox();
    EXPECT_TRUE(contains(box, denseBox(straight, 10), kContainTol)) << theta0;
    // Bent: its positions round the phase to the angle's 16 rad or more (meaningless, hence
    // the angle limit), but the box still comes at once and holds the ends.
    const AngleBasisCurve bent(CurveModel::Clothoid, Vec2(0, 0), theta0, {1.0}, {1.0, 3.0});
    const BoundingBox bentBox = bent.boundingBox();
    EXPECT_TRUE(bentBox.min.allFinite() && bentBox.max.allFinite()) << theta0;
    EXPECT_TRUE(
        contains(bentBox, BoundingBox{bent.nodePosition(1), bent.nodePosition(1)}, kContainTol))
        << theta0;
  }
}

TEST(BoundedGeometry, TurningIsTheIntegralOfTheAbsoluteCurvature) {
  ClothoidElement el;
  el.length = 2.0;
  el.curvature = -1.0;
  el.curvatureSlope = 1.0;  // kappa = u - 1: |kappa| integrates to 1/2 + 1/2
  EXPECT_DOUBLE_EQ(elementTurning(el), 1.0);
  el.curvatureSlope = 0.0;
  EXPECT_DOUBLE_EQ(elementTurning(el), 2.0);
}

std::string violation(CurveModel model, Vec2 r0, double theta0, std::vector<double> lengths,
                      std::vector<double> coords, std::string* field = nullptr) {
  const auto v = checkCurveLimits(model, r0, theta0, lengths, coords);
  if (!v) return "none";
  if (field) {
    *field = v->field;
    if (v->index) field->append("[").append(std::to_string(*v->index)).append("]");
  }
  return v->message;
}

TEST(BoundedGeometry, LimitsNameTheValueAndTheLimitReadably) {
  std::string field;
  std::string m = violation(CurveModel::Clothoid, Vec2(0, 0), 1e308, {1.0}, {0.0, 0.0}, &field);
  EXPECT_EQ(field, "theta0");
  EXPECT_NE(m.find("1e308"), std::string::npos) << m;
  EXPECT_NE(m.find("1e6"), std::string::npos) << m;
  EXPECT_LT(m.size(), 200u) << m;  // no 309-digit numbers
  m = violation(CurveModel::Clothoid, Vec2(0, 0), 0.0, {1.0}, {1e10, 1e10}, &field);
  EXPECT_EQ(field, "kappa[0]");
  EXPECT_NE(m.find("turns by 1e10 rad"), std::string::npos) << m;
  EXPECT_NE(m.find("128"), std::string::npos) << m;
  m = violation(CurveModel::Arcs, Vec2(0, 0), 0.0, {1e308}, {1.0}, &field);
  EXPECT_EQ(field, "lengths[0]");
  EXPECT_NE(m.find("1e308"), std::string::npos) << m;
  m = violation(CurveModel::Arcs, Vec2(0, 0), 0.0, {1.0, 1e-13}, {0.0, 0.0}, &field);
  EXPECT_EQ(field, "lengths[1]");
  m = violation(CurveModel::Clothoid, Vec2(0, 2e12), 0.0, {1.0}, {0.0, 0.0}, &field);
  EXPECT_EQ(field, "r0[1]");
  EXPECT_NE(m.find("2e12"), std::string::npos) << m;
  // The angle at a node: 200 elements that each turn 100 rad (under the turning limit) end
  // at 2e4 rad, then a joint of the polyline past 1e6 rad.
  EXPECT_EQ(violation(CurveModel::Arcs, Vec2(0, 0), 0.0, std::vector<double>(200, 1.0),
                      std::vector<double>(200, 100.0)),
            "none");
  m = violation(CurveModel::Polyline, Vec2(0, 0), 0.0, {1.0, 1.0}, {2e6}, &field);
  EXPECT_EQ(field, "kappa[0]");
  // Overflow is a violation, not a NaN that slips through the comparisons.
  m = violation(CurveModel::Clothoid, Vec2(0, 0), 0.0, {1e12}, {-1.7e308, 1.7e308}, &field);
  EXPECT_EQ(field, "kappa[0]");
  EXPECT_EQ(readableNumber(1.7976931348623157e308), "1.798e308");
  EXPECT_EQ(readableNumber(0.25), "0.25");
  EXPECT_EQ(readableNumber(-INFINITY), "-inf");
}

}  // namespace
}  // namespace sc
