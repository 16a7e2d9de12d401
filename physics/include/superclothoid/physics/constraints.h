#pragma once
// Bilateral constraints on rods (docs/DESIGN.md, Constraints and contact; the paper's section 4.2).
//
// A constraint C(q) = 0 ties one quantity x in {r (2 rows), theta, kappa} at an abscissa of a
// rod either to a fixed target (external constraint) or to the same quantity at another place
// of the same rod (a loop) or of another rod (glue, a corner joint):
//
//   external:  C = x_A(s_A) - x_f                 H = dx_A/dq_A
//   two places: C = x_A(s_A) - x_B(s_B) - offset   H = [dx_A/dq_A, -dx_B/dq_B]  (paper: H_A - H_B)
//
// with the gradients of docs/DESIGN.md, Constraints and contact: dr/dq = J(s) (positionJacobian),
// dtheta/dq = [G_j(s), 1, 0, 0], dkappa/dq = [F_j(s), 0, 0, 0]. Angle constraints between two
// places keep the winding they have when they are created (theta(L) = theta(0) + 2 pi k for
// a closed loop): the 2 pi k is folded into `offset`. Curvature constraints need a model with
// a curvature (super-clothoid, super-circle), not the rigid chain whose curvature is a Dirac.
//
// The solver (ConstraintContactHook in contact.h) enforces them at the velocity level,
// H v+ = -beta C(q)/h (the paper's D term is zero for fixed targets and is carried by the
// prescribed velocities otherwise), then projects the predicted position q + h v+ back onto
// C = 0 with a few chord-Newton iterations, so loops stay closed to ~1e-12 L.
//
// In a scene file ("constraints": [...], docs/FORMATS.md; read into ConstraintDef by io/, scene.h):
//   {"type": "position",  "rod": "a", "s": 0.5, "target": [x, y]}   target default: r(s) at t=0
//   {"type": "angle",     "rod": "a", "s": 0.5, "target": 0.3}      rad, default: theta(s) at t=0
//   {"type": "curvature", "rod": "a", "s": 0.5, "target": 2.0}      1/m, default: kappa(s) at t=0
//   {"type": "loop", "rod": "a", "continuity": "G2"}     r(L) = r(0) (G0), + theta seam (G1),
//                                                       + kappa seam (G2); default "G1"
//   {"type": "glue", "rod": "a", "s": 1.0, "other": "b", "other_s": 0.0,
//    "continuity": "G0"|"G1"|"G2", "offset": 1.57}
//        r_a(s) = r_b(other_s); G1 adds theta_a - theta_b = offset (rad; default: the angle
//        between them at t=0, i.e. a rigid corner as drawn); G2 adds kappa_a = kappa_b.
//        "other" defaults to "rod" (a self-constraint; then s != other_s). "s" may be the
//        string "start" (0) or "end" (L). Default "continuity": "G0".
// Errors (unknown rod, s outside [0, L], curvature on a rigid chain, a loop on itself at one
// place) are sc::InputError naming the file and the JSON path.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/geometry/types.h"

namespace sc::physics {
using namespace sc::geometry;

class Rod;

enum class ConstraintQuantity {
  Position,   // r(s): 2 rows, m
  Angle,      // theta(s): 1 row, rad
  Curvature,  // kappa(s): 1 row, 1/m
};

struct ConstraintPlace {
  std::size_t rod = 0;  // index in World::rods()
  double s = 0.0;       // m, in [0, L]
};

struct BilateralConstraint {
  ConstraintQuantity quantity = ConstraintQuantity::Position;
  ConstraintPlace a;
  std::optional<ConstraintPlace> b;  // none: against the fixed target
  Vec2 targetPosition{0.0, 0.0};     // m, external position constraints
  double target = 0.0;  // external: theta_f (rad) or kappa_f (1/m); two places: the offset
                        // x_A - x_B (rad for angles, including the winding 2 pi k; 1/m)
  std::string label;    // for messages, e.g. "$.constraints[2]"

  std::size_t rows() const { return quantity == ConstraintQuantity::Position ? 2 : 1; }
};

// Convenience constructors. The two-place angle constraint computes its winding from the
// given curves (pass the rods' current curves) so that C = 0 holds at creation up to the
// actual mismatch.
BilateralConstraint positionConstraint(std::size_t rod, double s, const Vec2& target);
BilateralConstraint angleConstraint(std::size_t rod, double s, double target);
BilateralConstraint curvatureConstraint(std::size_t rod, double s, double target);
BilateralConstraint jointConstraint(ConstraintQuantity quantity, ConstraintPlace a,
                                    ConstraintPlace b, double offset = 0.0);
// Loop closure of one rod of length L: r(L) = r(0) (continuity 0), plus theta(L) = theta(0) +
// 2 pi k (continuity >= 1, k from `curve`), plus kappa(L) = kappa(0) (continuity 2).
std::vector<BilateralConstraint> loopConstraints(std::size_t rod, const AngleBasisCurve& curve,
                                                 int continuity);

// Throws std::invalid_argument (naming the constraint's label) when a rod index is out of
// range, an abscissa is outside [0, L], both places coincide, or a curvature constraint is
// put on a rigid chain.
void validateConstraint(const BilateralConstraint& c, const std::vector<Rod>& rods);

// One row of H: the value C and its gradient over the full q of one or two rods.
struct ConstraintRow {
  double value = 0.0;
  std::size_t rodA = 0;
  Eigen::RowVectorXd gradA;  // dC/dq_A over all n_A coordinates
  std::optional<std::size_t> rodB;
  Eigen::RowVectorXd gradB;  // dC/dq_B (already with its minus sign)
};

// C(q) and H for `c` on the given curves (one per rod, e.g. Rod::curve() or a predicted
// shape). Appends rows() rows to `out`; `withGradient` = false skips the gradients.
void evaluateConstraint(const BilateralConstraint& c,
                        const std::vector<const AngleBasisCurve*>& curves, bool withGradient,
                        std::vector<ConstraintRow>& out);

}  // namespace sc::physics
