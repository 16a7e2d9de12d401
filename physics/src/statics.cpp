// Gravity force, Hessian pieces T and S (docs/DESIGN.md, Inverse statics), equilibrium solve.
#include "superclothoid/physics/statics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "quadrature.h"

namespace sc::physics {
using namespace sc::geometry;
namespace {

// Walk Gauss points of every element (split where the angle turns a lot) and call
// visit(s, w, theta, G) with G_j(s) for all m coordinates.
template <class Visit>
void walk(const Rod& rod, Visit&& visit) {
  const AngleBasisCurve& curve = rod.curve();
  const detail::GaussRule& rule = detail::gaussRule(std::max(rod.quadratureRule().points, 10));
  const std::size_t m = rod.coordinateCount();
  Eigen::VectorXd G(static_cast<Eigen::Index>(m));
  const auto& nodes = rod.nodeAbscissae();
  for (std::size_t e = 0; e < rod.elementCount(); ++e) {
    const ClothoidElement& el = curve.element(e);
    const double l = el.length;
    const double turn = std::abs(el.curvature) * l + 0.5 * std::abs(el.curvatureSlope) * l * l;
    const int cells = std::clamp(static_cast<int>(std::ceil(turn / 0.5)), 1, 256);
    const double hc = l / cells;
    for (int c = 0; c < cells; ++c)
      for (int g = 0; g < rule.points; ++g) {
        const double u = (c + rule.nodes[g]) * hc;
        const double s = nodes[e] + u;
        for (std::size_t j = 0; j < m; ++j)
          G[static_cast<Eigen::Index>(j)] = curve.basisIntegral(j, s);
        // The polyline's step at node e belongs to this element (s > s_e inside it).
        visit(s, hc * rule.weights[g], el.angle(u), G);
      }
  }
}

double gravityPotential(const Rod& rod, const Vec2& g) {
  return rod.evaluate(g, 0.0).gravityEnergy;
}

}  // namespace

Eigen::VectorXd gravityForce(const Rod& rod, const Vec2& gravity) {
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  const double L = rod.length();
  const double rhoS = rod.material().massPerLength;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m + 3);
  walk(rod, [&](double s, double w, double theta, const Eigen::VectorXd& G) {
    const double gn = -gravity.x() * std::sin(theta) + gravity.y() * std::cos(theta);
    const double c = rhoS * w * (L - s) * gn;
    f.head(m) += c * G;
    f[m] += c;
  });
  f[m + 1] = rhoS * L * gravity.x();
  f[m + 2] = rhoS * L * gravity.y();
  return f;
}

Eigen::MatrixXd gravityHessianWithAngle(const Rod& rod, const Vec2& gravity) {
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  const double L = rod.length();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m + 1, m + 1);
  Eigen::VectorXd G1(m + 1);
  walk(rod, [&](double s, double w, double theta, const Eigen::VectorXd& G) {
    const double gt = gravity.x() * std::cos(theta) + gravity.y() * std::sin(theta);
    G1.head(m) = G;
    G1[m] = 1.0;
    S.noalias() += (w * (L - s) * gt) * (G1 * G1.transpose());
  });
  return S;
}

Eigen::MatrixXd pointLoadHessianWithAngle(const Rod& rod, double sF, const Vec2& F,
                                          double armWork) {
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  sF = std::clamp(sF, 0.0, rod.length());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m + 1);
  Eigen::VectorXd G1(m + 1);
  // The integrand stops at sF: a cell that straddles it is integrated as if cut there
  // (its Gauss points beyond sF are dropped), which is what the threshold needs, not more.
  walk(rod, [&](double s, double w, double theta, const Eigen::VectorXd& G) {
    if (s > sF) return;
    G1.head(m) = G;
    G1[m] = 1.0;
    const double ft = F.x() * std::cos(theta) + F.y() * std::sin(theta);
    H.noalias() += (w * ft) * (G1 * G1.transpose());
  });
  if (armWork != 0.0) {
    for (Eigen::Index j = 0; j < m; ++j)
      G1[j] = rod.curve().basisIntegral(static_cast<std::size_t>(j), sF);
    G1[m] = 1.0;
    H.noalias() += armWork * (G1 * G1.transpose());
  }
  return H;
}

Eigen::MatrixXd gravityHessianS(const Rod& rod, const Vec2& gravity) {
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  return gravityHessianWithAngle(rod, gravity).topLeftCorner(m, m);
}

StaticsResult solveStatics(Rod& rod, const Vec2& gravity, double t, const StaticsOptions& options) {
  StaticsResult result;
  if (!rod.isPrescribed(rod.xIndex()) || !rod.isPrescribed(rod.yIndex())) {
    result.message = "rod '" + rod.name() + "': the base position is free, no equilibrium";
    return result;
  }
  const auto n = static_cast<Eigen::Index>(rod.size());
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  // Unknowns: the curvatures and, when not prescribed, theta0.
  std::vector<int> free;
  for (Eigen::Index i = 0; i < m; ++i) free.push_back(static_cast<int>(i));
  if (!rod.isPrescribed(rod.angleIndex())) free.push_back(static_cast<int>(m));
  const auto nf = static_cast<Eigen::Index>(free.size());
  Eigen::VectorXd q = rod.coordinates();
  for (Eigen::Index i = m; i < n; ++i)
    if (rod.isPrescribed(static_cast<std::size_t>(i)))
      q[i] = rod.prescribedValue(static_cast<std::size_t>(i), t);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  rod.setState(q, zero);

  auto potential = [&]() {
    double V = rod.elasticEnergy(t) + gravityPotential(rod, gravity);
    for (const PointLoad& load : options.loads) {
      V -= load.force.dot(rod.position(load.s));
      V -= load.torque * rod.angle(load.s);
    }
    return V;
  };
  auto gradient = [&]() {
    Eigen::VectorXd gfull = -rod.elasticForce(t) - gravityForce(rod, gravity);
    for (const PointLoad& load : options.loads) {
      gfull -= rod.positionJacobian(load.s).transpose() * load.force;
      gfull -= rod.angleJacobian(load.s).transpose() * load.torque;
    }
    Eigen::VectorXd g(nf);
    for (Eigen::Index a = 0; a < nf; ++a) g[a] = gfull[free[a]];
    return g;
  };
  const double L = rod.length();
  const double scale =
      rod.material().bendingStiffness + rod.material().massPerLength * gravity.norm() * L * L * L;
  const double tol = options.gradientTolerance * scale;

  double V = potential();
  Eigen::VectorXd g = gradient();
  for (int it = 0; it < options.maxIterations; ++it) {
    result.iterations = it;
    result.gradientNorm = g.norm();
    if (result.gradientNorm <= tol) {
      result.converged = true;
      break;
    }
    const Eigen::MatrixXd S = rod.material().massPerLength * gravityHessianWithAngle(rod, gravity);
    Eigen::MatrixXd H(nf, nf);
    for (Eigen::Index a = 0; a < nf; ++a)
      for (Eigen::Index b = 0; b < nf; ++b)
        H(a, b) = rod.stiffness()(free[a], free[b]) + S(free[a], free[b]);
    // Newton direction; shift the Hessian until it is positive definite (a descent direction).
    Eigen::VectorXd d;
    double shift = 0.0;
    const double hscale = H.diagonal().cwiseAbs().maxCoeff() + 1e-300;
    for (int k = 0; k < 60; ++k) {
      Eigen::LLT<Eigen::MatrixXd> llt(H + shift * Eigen::MatrixXd::Identity(nf, nf));
      if (llt.info() == Eigen::Success) {
        d = -llt.solve(g);
        break;
      }
      shift = shift == 0.0 ? 1e-8 * hscale : 4.0 * shift;
    }
    if (d.size() == 0 || !d.allFinite()) {
      result.message = "rod '" + rod.name() + "': no descent direction";
      break;
    }
    const Eigen::VectorXd qStart = rod.coordinates();
    double step = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 40; ++ls) {
      Eigen::VectorXd qTry = qStart;
      for (Eigen::Index a = 0; a < nf; ++a) qTry[free[a]] += step * d[a];
      rod.setState(qTry, zero);
      const double Vtry = potential();
      // Armijo; near convergence V stalls at rounding, so accept when the decrease is below
      // the rounding level of V as well.
      if (Vtry <= V + 1e-4 * step * g.dot(d) ||
          std::abs(Vtry - V) <= 1e-14 * (std::abs(V) + scale)) {
        V = Vtry;
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) {
      rod.setState(qStart, zero);
      result.message = "rod '" + rod.name() + "': line search failed";
      break;
    }
    g = gradient();
  }
  result.gradientNorm = g.norm();
  if (!result.converged && result.gradientNorm <= tol) result.converged = true;
  result.potential = V;
  if (result.converged) result.message = "converged";
  else if (result.message.empty()) result.message = "rod '" + rod.name() + "': not converged";
  return result;
}

}  // namespace sc::physics
