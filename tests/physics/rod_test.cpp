// Rod properties: quadrature accuracy of M and f against a high-precision reference, M
// symmetric positive definite, forces and Jacobians against finite differences.
#include "superclothoid/physics/rod.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "superclothoid/physics/statics.h"
#include "test_rods.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr RodModel kModels[] = {RodModel::SuperClothoid, RodModel::SuperCircle,
                                RodModel::RigidChain};

// Reference: M and the forces from the geometry's exact Jacobian (1e-14) with a fine
// composite 10-point Gauss rule, independent of the rod's running-integral quadrature.
struct Reference {
  Eigen::MatrixXd mass;
  Eigen::VectorXd gravity;   // int J^T rhoS g
  Eigen::VectorXd velocity;  // -rhoS int J^T a_v, a_v = J' q' by central differences of J
};

Reference reference(const Rod& rod, const Vec2& g, int subdivisions = 24) {
  static const double x[10] = {0.013046735741414128, 0.067468316655507732, 0.16029521585048778,
                               0.28330230293537639,  0.42556283050918442,  0.57443716949081558,
                               0.71669769706462361,  0.83970478414951222,  0.93253168334449232,
                               0.98695326425858587};
  static const double w[10] = {0.033335672154344069, 0.074725674575290297, 0.10954318125799102,
                               0.13463335965499818,  0.14776211235737644,  0.14776211235737644,
                               0.13463335965499818,  0.10954318125799102,  0.074725674575290297,
                               0.033335672154344069};
  const auto n = static_cast<Eigen::Index>(rod.size());
  Reference ref{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  const double rhoS = rod.material().massPerLength;
  const Eigen::VectorXd q = rod.coordinates(), v = rod.velocities();
  const double eps = 1e-5;
  Rod plus = rod, minus = rod;
  plus.setState(q + eps * v, v);
  minus.setState(q - eps * v, v);
  const auto& nodes = rod.nodeAbscissae();
  for (std::size_t e = 0; e + 1 < nodes.size(); ++e) {
    const double h = (nodes[e + 1] - nodes[e]) / subdivisions;
    for (int p = 0; p < subdivisions; ++p)
      for (int k = 0; k < 10; ++k) {
        const double s = nodes[e] + (p + x[k]) * h;
        const Eigen::MatrixXd J = rod.positionJacobian(s);
        const double W = w[k] * h;
        ref.mass += rhoS * W * J.transpose() * J;
        ref.gravity += rhoS * W * J.transpose() * g;
        const Eigen::MatrixXd dJ =
            (plus.positionJacobian(s) - minus.positionJacobian(s)) / (2 * eps);
        ref.velocity -= rhoS * W * J.transpose() * (dJ * v);
      }
  }
  return ref;
}

Rod movingRod(RodModel model, std::size_t N, const QuadratureRule& rule = {}) {
  Rod rod("r", model, test::curvedShape(model, N), Material{0.02, 0.3, 0, 0, 0}, test::freeEnd(),
          rule);
  Eigen::VectorXd v(rod.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = 0.7 * std::cos(1.3 * i + 0.2);
  rod.setState(rod.coordinates(), v);
  return rod;
}

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(RodQuadrature, DefaultRuleMeetsTenDigitsOnMassAndGravity) {
  // M, f match a high-precision reference to 1e-10 relative (docs/DESIGN.md, Rod dynamics).
  constexpr double kQuadTol = 1e-10;
  const Vec2 g(0.3, -9.81);
  for (RodModel model : kModels)
    for (std::size_t N : {1u, 3u, 8u}) {
      if (model == RodModel::RigidChain && N == 1) continue;
      const Rod rod = movingRod(model, N);
      const Reference ref = reference(rod, g);
      RodDynamics dyn = rod.evaluate(g, 0.0);
      Rod still = rod;
      still.setState(rod.coordinates(), Eigen::VectorXd::Zero(rod.size()));
      const RodDynamics dynStill = still.evaluate(g, 0.0);
      EXPECT_LT(relErr(dyn.mass, ref.mass), kQuadTol) << rodModelName(model) << " N=" << N;
      EXPECT_LT(relErr(dynStill.force, ref.gravity), kQuadTol) << rodModelName(model) << " N=" << N;
    }
}

TEST(RodQuadrature, VelocityProductTermMatchesDifferentiatedJacobian) {
  // The reference differentiates J by central differences (eps 1e-5): ~1e-9 relative.
  constexpr double kFdTol = 1e-7;
  for (RodModel model : kModels)
    for (std::size_t N : {2u, 5u}) {
      const Rod rod = movingRod(model, N);
      const Reference ref = reference(rod, Vec2(0, 0), 6);
      const RodDynamics dyn = rod.evaluate(Vec2(0, 0), 0.0);
      EXPECT_LT(relErr(dyn.force, ref.velocity), kFdTol) << rodModelName(model) << " N=" << N;
    }
}

TEST(RodQuadrature, ErrorTableForRuleChoice) {
  // Prints the error of M and f for each rule on strongly bent rods (2 elements turning up to
  // ~3 rad each, so cells split) to justify the default (docs/performance/physics.md), and
  // checks that the default meets 1e-10 there too.
  const Vec2 g(0.3, -9.81);
  for (double turn : {0.5, 1.0, 2.0})
    for (int points : {4, 5, 6, 8}) {
      double worstM = 0.0, worstF = 0.0;
      for (RodModel model : kModels) {
        Rod rod("r", model,
                test::curvedShape(model, 2, 1.0, model == RodModel::RigidChain ? 3.0 : 4.0),
                Material{0.02, 0.3, 0, 0, 0}, test::freeEnd(), QuadratureRule{points, turn});
        Eigen::VectorXd v(rod.size());
        for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = 0.7 * std::cos(1.3 * i + 0.2);
        rod.setState(rod.coordinates(), v);
        const Reference ref = reference(rod, g, 24);
        const RodDynamics dyn = rod.evaluate(g, 0.0);
        Rod still = rod;
        still.setState(rod.coordinates(), v * 0);
        worstM = std::max(worstM, relErr(dyn.mass, ref.mass));
        worstF = std::max(worstF, relErr(still.evaluate(g, 0.0).force, ref.gravity));
      }
      std::printf("max turn/cell %.1f rad, %d points: relative error M %.2e, gravity force %.2e\n",
                  turn, points, worstM, worstF);
      const QuadratureRule def;
      if (points == def.points && turn == def.maxTurnPerCell) {
        EXPECT_LT(worstM, 1e-10);
        EXPECT_LT(worstF, 1e-10);
      }
    }
}

TEST(RodProperties, MassMatrixSymmetricPositiveDefinite) {
  for (RodModel model : kModels)
    for (std::size_t N : {2u, 6u, 16u}) {
      const Rod rod = movingRod(model, N);
      const Eigen::MatrixXd M = rod.evaluate(Vec2(0, 0), 0.0).mass;
      // Symmetric by construction (B^T B): exact to rounding.
      EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << rodModelName(model) << " N=" << N;
    }
}

TEST(RodProperties, GravityForceIsMinusGradientOfGravityEnergy) {
  // Central differences with step 1e-6 on energies of size ~1: ~1e-9 absolute.
  constexpr double kFdTol = 1e-7;
  const Vec2 g(0.5, -9.81);
  for (RodModel model : kModels) {
    Rod rod = movingRod(model, 4);
    rod.setState(rod.coordinates(), Eigen::VectorXd::Zero(rod.size()));
    const Eigen::VectorXd f = rod.evaluate(g, 0.0).force;
    const Eigen::VectorXd fs = gravityForce(rod, g);
    const Eigen::VectorXd q = rod.coordinates();
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double h = 1e-6;
      Rod a = rod, b = rod;
      Eigen::VectorXd qa = q, qb = q;
      qa[i] += h;
      qb[i] -= h;
      a.setState(qa, Eigen::VectorXd::Zero(q.size()));
      b.setState(qb, Eigen::VectorXd::Zero(q.size()));
      const double fd = -(a.gravityEnergy(g) - b.gravityEnergy(g)) / (2 * h);
      EXPECT_NEAR(f[i], fd, kFdTol * (1 + std::abs(fd))) << rodModelName(model) << " i=" << i;
      EXPECT_NEAR(fs[i], fd, kFdTol * (1 + std::abs(fd))) << rodModelName(model) << " i=" << i;
    }
  }
}

TEST(RodProperties, GravityHessianMatchesDifferencesOfTheForce) {
  constexpr double kFdTol = 1e-6;  // differences of a quadrature force, step 1e-6
  const Vec2 g(0.2, -9.81);
  for (RodModel model : kModels) {
    Rod rod = movingRod(model, 4);
    const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
    const double rhoS = rod.material().massPerLength;
    const Eigen::MatrixXd S = gravityHessianWithAngle(rod, g);
    const Eigen::VectorXd q = rod.coordinates();
    for (Eigen::Index j = 0; j <= m; ++j) {
      const double h = 1e-6;
      Rod a = rod, b = rod;
      Eigen::VectorXd qa = q, qb = q;
      qa[j] += h;
      qb[j] -= h;
      a.setState(qa, q * 0);
      b.setState(qb, q * 0);
      const Eigen::VectorXd col = -(gravityForce(a, g) - gravityForce(b, g)) / (2 * h * rhoS);
      for (Eigen::Index i = 0; i <= m; ++i)
        EXPECT_NEAR(S(i, j), col[i], kFdTol * (1 + std::abs(col[i]))) << rodModelName(model);
    }
  }
}

TEST(RodProperties, StiffnessMatchesElasticEnergyDifferences) {
  constexpr double kFdTol = 1e-6;
  for (RodModel model : kModels) {
    Rod rod = movingRod(model, 5);
    const Eigen::VectorXd q = rod.coordinates();
    const Eigen::VectorXd f = rod.elasticForce(0.0);
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double h = 1e-6;
      Rod a = rod, b = rod;
      Eigen::VectorXd qa = q, qb = q;
      qa[i] += h;
      qb[i] -= h;
      a.setState(qa, q * 0);
      b.setState(qb, q * 0);
      const double fd = -(a.elasticEnergy(0) - b.elasticEnergy(0)) / (2 * h);
      EXPECT_NEAR(f[i], fd, kFdTol * (1 + std::abs(fd)));
    }
  }
  // The super-clothoid K = EI int F F^T: tridiagonal (l_j + l_{j+1})/3, l/6.
  const Eigen::MatrixXd T = stiffnessT(RodModel::SuperClothoid, {0.3, 0.6});
  EXPECT_DOUBLE_EQ(T(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(T(1, 1), 0.3);
  EXPECT_DOUBLE_EQ(T(0, 1), 0.05);
  EXPECT_DOUBLE_EQ(T(2, 2), 0.2);
}

TEST(RodProperties, JacobianMatchesPositionDifferences) {
  constexpr double kFdTol = 1e-8;  // central differences, step 1e-6, on positions ~1
  for (RodModel model : kModels) {
    Rod rod = movingRod(model, 4);
    const Eigen::VectorXd q = rod.coordinates();
    for (double s : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const Eigen::MatrixXd J = rod.positionJacobian(s);
      for (Eigen::Index i = 0; i < q.size(); ++i) {
        const double h = 1e-6;
        Rod a = rod, b = rod;
        Eigen::VectorXd qa = q, qb = q;
        qa[i] += h;
        qb[i] -= h;
        a.setState(qa, q * 0);
        b.setState(qb, q * 0);
        const Vec2 fd = (a.position(s) - b.position(s)) / (2 * h);
        EXPECT_NEAR(J(0, i), fd.x(), kFdTol);
        EXPECT_NEAR(J(1, i), fd.y(), kFdTol);
      }
    }
  }
}

}  // namespace
}  // namespace sc
