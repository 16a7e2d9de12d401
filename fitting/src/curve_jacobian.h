#pragma once
// The fit's parameters and the curve Jacobian. A curve is fitted over
// p = (x0, y0, theta0, c, log l): its origin, start angle, coordinates (nodal curvatures for
// clothoids, element curvatures for arcs, joint turns for polylines; a closed clothoid's last
// curvature is its first, one parameter) and the logarithms of its element lengths, so that
// lengths stay positive.
//
// dr/d(c, theta0, r0) is the column formula int_0^s n G_j ds' (docs/DESIGN.md, The
// angle-basis curve; the paper's eq. 8), evaluated from the three tangent moments int t u^k du (k = 0, 1, 2) of each element and of
// the point's own element up to the point (tangent_sweep.h): the same quantity as
// AngleBasisCurve::positionJacobian, specialized so that all points of a fit share one pass.
// dr/dl_e is taken at a fixed local abscissa of the point's element (any parametrization
// gives the same normal component): for a later element it is the end tangent of element e,
// the change of its shape, and the rotation of everything after it by d theta_end / d l_e;
// within element e it is the change of the curvature slope (k_e+1 - k_e) / l_e.

#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/curve.h"
#include "tangent_sweep.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

Eigen::VectorXd packParameters(const AngleBasisCurve& curve, bool closed);
AngleBasisCurve unpackParameters(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model,
                                 bool closed, std::size_t elements);
// The lengths and coordinates of p (unpackParameters without the curve), into reused vectors.
void unpackShape(const Eigen::Ref<const Eigen::VectorXd>& p, CurveModel model, bool closed,
                 std::size_t elements, std::vector<double>& lengths, std::vector<double>& coords);

// Per-curve data shared by all point Jacobians of one curve.
class CurveJacobian {
 public:
  // full[e]: the tangent moments of the whole element e (elementMoments; unused for
  // polylines). The curve and `full` must outlive this object.
  CurveJacobian(const AngleBasisCurve& curve, bool closed, const std::vector<Moments>& full);

  std::size_t coordinateParams() const;
  std::size_t parameterCount() const { return 3 + coordinateParams() + curve_.elementCount(); }

  // dr/dp at (element ep, local u) into jac (2 x P). r is the position there and `part` the
  // tangent moments of element ep up to u. atEnd: the point is the curve's end (it moves with
  // the last length).
  void position(std::size_t ep, double u, bool atEnd, const Vec2& r, const Moments& part,
                Eigen::Ref<Eigen::Matrix<double, 2, Eigen::Dynamic>> jac) const;

  // d theta(L) / dp.
  void endAngle(Eigen::Ref<Eigen::RowVectorXd> row) const;

 private:
  // R int over element e of t G_j for the coordinate at its end (the rising side).
  Vec2 riseFull(std::size_t e) const { return perp(full_[e].t2 / (2.0 * curve_.lengths()[e])); }
  // Half the length of the element before node j (the offset of G_j's falling side).
  double base(std::size_t j) const { return j > 0 ? 0.5 * curve_.lengths()[j - 1] : 0.0; }

  struct Affine {
    Vec2 a{0, 0};
    double b = 0.0;
    Vec2 at(const Vec2& perpR) const { return a + b * perpR; }
  };
  const AngleBasisCurve& curve_;
  bool closed_;
  const std::vector<Moments>& full_;
  std::vector<Vec2> tangents_;  // element e's end tangent (polyline: its direction)
  std::vector<Affine> coordAffine_, lengthAffine_;
};

// dr/dp at the point (element, local u) of `curve`, computed on its own (the tests compare it
// with the geometry library's positionJacobian and with finite differences).
Eigen::Matrix<double, 2, Eigen::Dynamic> footJacobian(const AngleBasisCurve& curve, bool closed,
                                                      std::size_t element, double u, bool atEnd);

}  // namespace sc::fitting::detail
