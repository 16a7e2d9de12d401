// Bilateral constraints: values and gradients (super-clothoid paper, section 4.2, eq. 21;
// docs/DESIGN.md, Constraints and contact).
#include "superclothoid/physics/constraints.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "superclothoid/physics/rod.h"

namespace sc::physics {
using namespace sc::geometry;

namespace {

double quantityValue(ConstraintQuantity q, const AngleBasisCurve& curve, double s) {
  return q == ConstraintQuantity::Angle ? curve.angle(s) : curve.curvature(s);
}

// d theta / dq = [G_j(s), 1, 0, 0]; d kappa / dq = [F_j(s), 0, 0, 0].
Eigen::RowVectorXd scalarGradient(ConstraintQuantity q, const AngleBasisCurve& curve, double s) {
  if (q == ConstraintQuantity::Angle) return curve.angleJacobian(s);
  const std::size_t m = curve.coordinateCount();
  Eigen::RowVectorXd g = Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(m + 3));
  for (std::size_t j = 0; j < m; ++j) g[static_cast<Eigen::Index>(j)] = curve.basisValue(j, s);
  return g;
}

}  // namespace

BilateralConstraint positionConstraint(std::size_t rod, double s, const Vec2& target) {
  BilateralConstraint c;
  c.quantity = ConstraintQuantity::Position;
  c.a = {rod, s};
  c.targetPosition = target;
  return c;
}

BilateralConstraint angleConstraint(std::size_t rod, double s, double target) {
  BilateralConstraint c;
  c.quantity = ConstraintQuantity::Angle;
  c.a = {rod, s};
  c.target = target;
  return c;
}

BilateralConstraint curvatureConstraint(std::size_t rod, double s, double target) {
  BilateralConstraint c;
  c.quantity = ConstraintQuantity::Curvature;
  c.a = {rod, s};
  c.target = target;
  return c;
}

BilateralConstraint jointConstraint(ConstraintQuantity quantity, ConstraintPlace a,
                                    ConstraintPlace b, double offset) {
  BilateralConstraint c;
  c.quantity = quantity;
  c.a = a;
  c.b = b;
  c.target = offset;
  return c;
}

std::vector<BilateralConstraint> loopConstraints(std::size_t rod, const AngleBasisCurve& curve,
                                                 int continuity) {
  const double L = curve.length();
  std::vector<BilateralConstraint> out;
  out.push_back(jointConstraint(ConstraintQuantity::Position, {rod, L}, {rod, 0.0}));
  if (continuity >= 1) {
    // theta(L) - theta(0) = 2 pi k: keep the winding of the drawn loop.
    const double turn = curve.angle(L) - curve.angle(0.0);
    const double k = std::round(turn / (2.0 * std::numbers::pi));
    out.push_back(jointConstraint(ConstraintQuantity::Angle, {rod, L}, {rod, 0.0},
                                  2.0 * std::numbers::pi * k));
  }
  if (continuity >= 2)
    out.push_back(jointConstraint(ConstraintQuantity::Curvature, {rod, L}, {rod, 0.0}));
  return out;
}

void validateConstraint(const BilateralConstraint& c, const std::vector<Rod>& rods) {
  const std::string who = c.label.empty() ? std::string("constraint") : c.label;
  auto check = [&](const ConstraintPlace& p, const char* which) {
    if (p.rod >= rods.size()) {
      std::ostringstream os;
      os << who << ": " << which << " rod index " << p.rod << " out of range (" << rods.size()
         << " rods)";
      throw std::invalid_argument(os.str());
    }
    const Rod& r = rods[p.rod];
    if (!std::isfinite(p.s) || p.s < 0.0 || p.s > r.length()) {
      std::ostringstream os;
      os << who << ": s = " << p.s << " outside [0, " << r.length() << "] of rod '" << r.name()
         << "'";
      throw std::invalid_argument(os.str());
    }
    if (c.quantity == ConstraintQuantity::Curvature && r.model() == RodModel::RigidChain)
      throw std::invalid_argument(who +
                                  ": a curvature constraint needs a super-clothoid or "
                                  "super-circle rod, '" +
                                  r.name() + "' is a rigid chain");
  };
  check(c.a, "");
  if (c.b) {
    check(*c.b, "other");
    if (c.b->rod == c.a.rod && c.b->s == c.a.s)
      throw std::invalid_argument(who + ": both places are the same point of rod '" +
                                  rods[c.a.rod].name() + "'");
  }
  if (!c.targetPosition.allFinite() || !std::isfinite(c.target))
    throw std::invalid_argument(who + ": target is not finite");
}

void evaluateConstraint(const BilateralConstraint& c,
                        const std::vector<const AngleBasisCurve*>& curves, bool withGradient,
                        std::vector<ConstraintRow>& out) {
  const AngleBasisCurve& ca = *curves[c.a.rod];
  if (c.quantity == ConstraintQuantity::Position) {
    Vec2 value = ca.position(c.a.s);
    AngleBasisCurve::Jacobian ja, jb;
    if (withGradient) ja = ca.positionJacobian(c.a.s);
    if (c.b) {
      const AngleBasisCurve& cb = *curves[c.b->rod];
      value -= cb.position(c.b->s);
      if (withGradient) jb = cb.positionJacobian(c.b->s);
    } else {
      value -= c.targetPosition;
    }
    for (int k = 0; k < 2; ++k) {
      ConstraintRow row;
      row.value = value[k];
      row.rodA = c.a.rod;
      if (withGradient) row.gradA = ja.row(k);
      if (c.b) {
        row.rodB = c.b->rod;
        if (withGradient) row.gradB = -jb.row(k);
      }
      out.push_back(std::move(row));
    }
    return;
  }
  ConstraintRow row;
  row.rodA = c.a.rod;
  row.value = quantityValue(c.quantity, ca, c.a.s) - c.target;
  if (withGradient) row.gradA = scalarGradient(c.quantity, ca, c.a.s);
  if (c.b) {
    const AngleBasisCurve& cb = *curves[c.b->rod];
    row.value -= quantityValue(c.quantity, cb, c.b->s);
    row.rodB = c.b->rod;
    if (withGradient) row.gradB = -scalarGradient(c.quantity, cb, c.b->s);
  }
  out.push_back(std::move(row));
}

}  // namespace sc::physics
