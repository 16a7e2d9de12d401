#pragma once
// The angle-basis curve (docs/DESIGN.md, The angle-basis curve): every curve of the project is
//
//   theta(s) = theta0 + sum_j c_j G_j(s),   r(s) = r0 + int_0^s (cos theta, sin theta) ds',
//
// on nodes 0 = s_0 < ... < s_N = L. The basis decides the model:
//   Clothoid (G2): c = N+1 nodal curvatures, F_j = hat function at node j;
//   Arcs     (G1): c = N element curvatures, F_e = indicator of element e;
//   Polyline (G0): c = N-1 joint angles at the interior nodes, F_j = Dirac at s_j.
// G_j(s) = int_0^s F_j. The fitter outputs this representation and the simulator takes it as
// its state, so fitting and physics speak one language.

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/clothoid.h"
#include "superclothoid/geometry/types.h"

namespace sc::geometry {

enum class CurveModel { Clothoid, Arcs, Polyline };

// Curves-file names: "clothoid", "arcs", "polyline".
std::string_view curveModelName(CurveModel model);
// Accepts the curves-file names and the rod-model names ("super-clothoid", "super-circle",
// "rigid-chain"); std::nullopt for anything else.
std::optional<CurveModel> parseCurveModel(std::string_view name);
// Number of basis coordinates for N elements: N+1, N or N-1.
std::size_t coordinateCount(CurveModel model, std::size_t elementCount);

class AngleBasisCurve {
 public:
  using Jacobian = Eigen::Matrix<double, 2, Eigen::Dynamic>;

  // A single straight element of length 1.
  AngleBasisCurve();
  // Throws std::invalid_argument when lengths is empty, a length is not finite and > 0, the
  // coordinate count does not match the model, or any value is not finite.
  AngleBasisCurve(CurveModel model, Vec2 origin, double startAngle, std::vector<double> lengths,
                  std::vector<double> coordinates);

  CurveModel model() const { return model_; }
  const Vec2& origin() const { return origin_; }     // r0
  double startAngle() const { return startAngle_; }  // theta0
  const std::vector<double>& lengths() const { return lengths_; }
  // c: nodal curvatures, element curvatures or joint angles.
  const std::vector<double>& coordinates() const { return coordinates_; }
  std::size_t elementCount() const { return lengths_.size(); }
  std::size_t coordinateCount() const { return coordinates_.size(); }
  // Size of q = (c, theta0, x0, y0).
  std::size_t generalizedCount() const { return coordinates_.size() + 3; }
  double length() const { return nodes_.back(); }

  // Replace parts of the state; caches are rebuilt. Same validation as the constructor.
  void setCoordinates(std::vector<double> coordinates);
  void setOrigin(const Vec2& origin);
  void setStartAngle(double startAngle);
  // Replace the whole state of the same model (any element count), reusing the storage: the
  // constructor's validation (a throw leaves the curve unchanged); for callers that rebuild a
  // curve many times (a solver).
  void assign(Vec2 origin, double startAngle, std::span<const double> lengths,
              std::span<const double> coordinates);
  // q = (c, theta0, x0, y0) as one vector, and back.
  Eigen::VectorXd generalizedCoordinates() const;
  void setGeneralizedCoordinates(const Eigen::VectorXd& q);

  // Node abscissae s_0 = 0 .. s_N = L, positions and angles. For the polyline, nodeAngle(j)
  // is the angle of the segment that starts at node j (the last node: of the last segment).
  const std::vector<double>& nodeAbscissae() const { return nodes_; }
  const Vec2& nodePosition(std::size_t j) const { return nodePositions_[j]; }
  const std::vector<Vec2>& nodePositions() const { return nodePositions_; }
  double nodeAngle(std::size_t j) const;

  // Element e (0-based) as a clothoid primitive in curve coordinates: its start point and
  // angle, curvature, slope and length. For the polyline it is the straight segment that
  // follows the joint at its start.
  const ClothoidElement& element(std::size_t e) const { return elements_[e]; }
  // The element containing s (s clamped to [0, L]; a node belongs to the element after it,
  // except s = L, which belongs to the last).
  std::size_t elementAt(double s) const;

  // Evaluation at any s (clamped to [0, L] for lookup; beyond the ends the end elements are
  // extended). For the polyline the angle is right-continuous at joints and the curvature is 0
  // between joints (joint turns are Dirac masses).
  double angle(double s) const;
  double curvature(double s) const;
  Vec2 position(double s) const;
  Vec2 tangent(double s) const { return unitVector(angle(s)); }

  // count >= 2 points uniform in arc length, both ends included.
  std::vector<Vec2> sample(std::size_t count) const;
  // Contains the curve, in time independent of the turning (docs/DESIGN.md, 3; exact to 4 turns).
  BoundingBox boundingBox() const;

  // F_j(s) and G_j(s) = int_0^s F_j for coordinate j. F_j of the polyline is a Dirac mass, so
  // basisValue returns 0 there; G_j is the unit step at s_j (1 for s > s_j).
  double basisValue(std::size_t j, double s) const;
  double basisIntegral(std::size_t j, double s) const;

  // dr(s)/dq, q = (c_0 .. c_{m-1}, theta0, x0, y0): a 2 x (m+3) matrix (the paper's eqs. 7-8):
  // column j = int_0^s n(s') G_j(s') ds' = R int_0^s (r(s) - r(s')) F_j(s') ds',
  // column m = R (r(s) - r0), columns m+1, m+2 = e_x, e_y. Relative accuracy ~1e-14.
  Jacobian positionJacobian(double s) const;
  // d theta(s) / dq = [G_0(s) .. G_{m-1}(s), 1, 0, 0].
  Eigen::RowVectorXd angleJacobian(double s) const;

  // The image under p -> scale * (x, flipY ? -y : y) + offset (scale > 0). Lengths scale,
  // curvatures divide by scale; a y flip negates angles, curvatures and joint angles.
  AngleBasisCurve mapped(double scale, bool flipY, const Vec2& offset) const;
  // The same curve traversed from its end to its start (s -> L - s): origin and start angle
  // at the old end (turned by pi), lengths reversed, coordinates reversed and negated.
  AngleBasisCurve reversed() const;

 private:
  static void validate(CurveModel model, std::span<const double> lengths,
                       std::size_t coordinateCount);
  void rebuild();

  CurveModel model_ = CurveModel::Clothoid;
  Vec2 origin_{0.0, 0.0};
  double startAngle_ = 0.0;
  std::vector<double> lengths_;
  std::vector<double> coordinates_;
  // Caches rebuilt on every change.
  std::vector<double> nodes_;
  std::vector<Vec2> nodePositions_;
  std::vector<ClothoidElement> elements_;
};

}  // namespace sc::geometry
