#pragma once
// Inverse statics: "what you draw is what is simulated" (docs/DESIGN.md, Inverse statics;
// Bertails-Descoubes 2012, section 5.2, eqs. 22-23, after Derouet-Jourdan et al. 2010).
//
// A rod clamped at its left end and drawn as q_d = (c_d, theta0, x0, y0) is an equilibrium
// under gravity when its rest curvatures satisfy K (c_d - c_rest) = f_g(q_d), so
//   c_rest = c_d - K^-1 f_g(q_d)           (eq. 22 of the paper; tridiagonal for clothoids).
// A clamped rigid chain bends at its root through a spring toward the clamp angle; its rest
// angle moves by the same rule (the clamp is shifted so the drawn root angle is balanced).
//
// The equilibrium is stable when the Hessian of the potential, EI T + rhoS S (T = K / EI,
// S = (1/rhoS) d^2 E_g / dq^2 over the free coordinates, independent of EI, rhoS and c_rest),
// is positive definite. With T positive definite that holds exactly when
//   EI / rhoS > -mu_min,   mu_min = the smallest eigenvalue of S x = mu T x,
// and the paper's sufficient condition is EI / rhoS > -lambda_min(S) / gamma_min(T).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/physics/rod.h"

namespace sc::physics {
using namespace sc::geometry;

struct StabilityReport {
  double muMin = 0.0;      // smallest eigenvalue of S x = mu T x (m^3 s^-2 ... : EI/rhoS units)
  double threshold = 0.0;  // exact: stable iff EI / rhoS > threshold = max(0, -muMin)
  double sufficientThreshold =
      0.0;             // the paper's bound max(0, -lambda_min(S) / gamma_min(T)) >= threshold
  double ratio = 0.0;  // EI / rhoS of the rod (m^3 s^-2)
  // ratio / threshold (infinity when the threshold is 0: any stiffness is stable).
  double margin = 0.0;
  bool stable = false;
};

// Stability of the rod's current shape as an equilibrium under gravity, over its free
// coordinates. Throws std::invalid_argument when the base position or angle is free without
// a spring (the equilibrium problem, the paper's eq. 22, is posed for clamped rods).
StabilityReport analyzeStability(const Rod& rod, const Vec2& gravity);
// The same with constant loads held by the rod (InverseStaticsOptions::loadArmWork).
StabilityReport analyzeStability(const Rod& rod, const Vec2& gravity,
                                 const std::vector<PointLoad>& loads,
                                 const std::vector<double>& loadArmWork);

struct InverseStaticsOptions {
  // When the rod is not stable, raise EI to safety x threshold x rhoS (> 1).
  double safety = 1.5;
  // Instead of raising EI, report failure (the caller stops with an error).
  bool strict = false;
  // Constant loads the drawn shape must also carry (e.g. the reaction of a piece glued at
  // the tip: its weight and the moment of its weight). They enter the equilibrium, not the
  // stability analysis (which is for gravity alone).
  std::vector<PointLoad> loads;
  // The loads in the stability analysis too, so that a rod holding others is judged with
  // what it holds (the assembly's threshold; statics.h, pointLoadHessianWithAngle): one
  // entry per `loads` entry, F . arm (J) of the rigid body hung there (0 for a dead force and
  // torque). Empty: the analysis is for gravity alone.
  std::vector<double> loadArmWork;
  std::string validate() const;  // empty when valid
};

struct InverseStaticsResult {
  bool ok = false;                 // false: unstable with strict, or a degenerate rod
  std::string message;             // what was done ("EI raised from ... to ...") or why not
  StabilityReport stability;       // of the material given
  double originalStiffness = 0.0;  // EI given, N m^2
  double stiffness = 0.0;          // EI used, N m^2 (> original when raised)
  bool stiffnessRaised = false;
  double rootAngleShift = 0.0;  // rad: clamp-angle shift of a rigid chain's root spring
  // |f_elastic + f_gravity| over the free coordinates at the drawn shape after the solve,
  // relative to |f_gravity| (a check of the solve: ~1e-15).
  double relativeResidual = 0.0;
};

// Make the rod's current (drawn) shape an equilibrium under gravity: sets its rest
// coordinates (and, for a clamped rigid chain, the clamp angle of its root spring), raises
// its stiffness when needed and allowed, and zeroes its velocities. `rod` is replaced by a
// rod with the new material when EI is raised.
InverseStaticsResult applyInverseStatics(Rod& rod, const Vec2& gravity,
                                         const InverseStaticsOptions& options = {});

}  // namespace sc::physics
