#include "superclothoid/geometry/bezier.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sc::geometry {
namespace {

// A first split so that no piece turns more than this (radians); the tolerance test then
// refines. Hermite cubics with the arc handle length are accurate to ~1e-4 of the radius
// at this turn.
constexpr double kMaxTurnPerPiece = std::numbers::pi / 4.0;
constexpr int kCheckPoints = 32;
constexpr int kMaxDepth = 40;

// Cubic Hermite piece of the element between local abscissae u0 and u1; the handle length
// (4/3) tan(turn/4) / turn * h is exact for circular arcs.
CubicBezier hermite(const ClothoidElement& el, double u0, double u1) {
  const double h = u1 - u0;
  const double turn = el.angle(u1) - el.angle(u0);
  const double handle =
      std::abs(turn) < 1e-8 ? h / 3.0 : (4.0 / 3.0) * std::tan(turn / 4.0) / turn * h;
  const Vec2 p0 = el.position(u0);
  const Vec2 p3 = el.position(u1);
  return {p0, p0 + handle * el.tangent(u0), p3 - handle * el.tangent(u1), p3};
}

// Largest distance from the cubic to the element piece [u0, u1]: each checked cubic point is
// projected onto the curve by Newton steps on the arc length.
double deviation(const CubicBezier& bez, const ClothoidElement& el, double u0, double u1) {
  double worst = 0.0;
  for (int i = 1; i < kCheckPoints; ++i) {
    const double t = static_cast<double>(i) / kCheckPoints;
    const Vec2 p = bez.at(t);
    double u = u0 + t * (u1 - u0);
    for (int it = 0; it < 4; ++it) {
      const Vec2 d = p - el.position(u);
      const Vec2 tangent = el.tangent(u);
      const double normalCurv = el.curvatureAt(u) * d.dot(perp(tangent));
      const double denom = std::max(1.0 - normalCurv, 0.25);
      u = std::clamp(u + d.dot(tangent) / denom, u0, u1);
    }
    worst = std::max(worst, (p - el.position(u)).norm());
  }
  return worst;
}

void convert(const ClothoidElement& el, double u0, double u1, double tolerance, int depth,
             std::vector<CubicBezier>& out) {
  const CubicBezier bez = hermite(el, u0, u1);
  if (depth >= kMaxDepth || deviation(bez, el, u0, u1) <= tolerance) {
    out.push_back(bez);
    return;
  }
  const double mid = 0.5 * (u0 + u1);
  convert(el, u0, mid, tolerance, depth + 1, out);
  convert(el, mid, u1, tolerance, depth + 1, out);
}

}  // namespace

std::vector<CubicBezier> toCubicBeziers(const AngleBasisCurve& curve, double tolerance) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("Bezier tolerance must be > 0");
  std::vector<CubicBezier> out;
  for (std::size_t e = 0; e < curve.elementCount(); ++e) {
    const ClothoidElement& el = curve.element(e);
    const double turn = std::abs(el.endAngle() - el.startAngle) +
                        std::abs(el.curvatureSlope) * el.length * el.length;  // bound
    const int pieces = std::clamp(static_cast<int>(std::ceil(turn / kMaxTurnPerPiece)), 1, 4096);
    for (int p = 0; p < pieces; ++p)
      convert(el, el.length * p / pieces, el.length * (p + 1) / pieces, tolerance, 0, out);
  }
  return out;
}

}  // namespace sc::geometry
