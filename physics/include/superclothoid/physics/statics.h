#pragma once
// Statics of a rod under gravity (docs/DESIGN.md, Rod dynamics and Inverse statics): gravity's
// generalized force, the Hessian pieces T = K / EI and S of the potential EI T + rhoS S, an
// equilibrium solve (Newton on the potential with a backtracking line search).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "superclothoid/physics/rod.h"

namespace sc::physics {
using namespace sc::geometry;

// -dE_g/dq for E_g = -rhoS int g . r ds, all n coordinates (N m per coordinate unit).
// Along c_j: +rhoS int_0^L (L - s) (g . n(s)) G_j(s) ds; along theta0 the same with G = 1.
Eigen::VectorXd gravityForce(const Rod& rod, const Vec2& gravity);

// S of docs/DESIGN.md, Inverse statics (the paper's S, section 5.2), over the curvatures (m x m):
//   S_ij = (1 / rhoS) d^2 E_g / dc_i dc_j = int_0^L (L - s) (g . t(s)) G_i G_j ds,
// which for g = (0, -g) is -g int (L - s) sin theta G_i G_j ds.
Eigen::MatrixXd gravityHessianS(const Rod& rod, const Vec2& gravity);
// The same over (c, theta0): (m+1) x (m+1), G_theta0 = 1.
Eigen::MatrixXd gravityHessianWithAngle(const Rod& rod, const Vec2& gravity);
// The Hessian over the same coordinates of the potential of a force F held at abscissa sF: a
// dead force, -F . r(sF), whose Hessian is the integral over [0, sF] of (F . t) G G^T; plus,
// when F is the weight of a rigid body hung at sF that turns with the tangent there (its
// centre of mass `arm` away from r(sF)), -F . R(theta(sF) - theta_d) arm, whose Hessian at
// the drawn shape is (F . arm) G(sF) G(sF)^T (`armWork` = F . arm, J; 0 for a dead torque).
Eigen::MatrixXd pointLoadHessianWithAngle(const Rod& rod, double sF, const Vec2& F, double armWork);

struct StaticsOptions {
  int maxIterations = 100;
  double gradientTolerance = 1e-12;  // relative to EI + rhoS |g| L^3
  // Constant loads (forces and couples) held during the solve. Couples enter the Newton
  // Hessian exactly (theta is linear in q); the curvature of force loads is neglected there,
  // which only slows convergence.
  std::vector<PointLoad> loads;
};

struct StaticsResult {
  bool converged = false;
  int iterations = 0;
  double gradientNorm = 0.0;  // N m, at the end
  double potential = 0.0;     // J, elastic + gravity at the end
  std::string message;
};

// Move the rod's free curvatures (and its free angle, when the position is prescribed) to
// the nearest static equilibrium under gravity at time t; velocities are set to 0. The base
// position must be prescribed (a free-falling rod has no equilibrium): otherwise returns
// converged = false with a message.
StaticsResult solveStatics(Rod& rod, const Vec2& gravity, double t = 0.0,
                           const StaticsOptions& options = {});

}  // namespace sc::physics
