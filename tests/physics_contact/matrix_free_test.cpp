// The matrix-free solve of large islands (docs/DESIGN.md, 6, step 4'): a pile of strands
// thrown onto the ground, one step, solved three ways — the dense Alart-Curnier Newton (the
// reference), the matrix-free Gauss-Seidel as it was (plain sweeps), and with its defaults
// (over-relaxed sweeps and the active-set Newton step). All three solve the same problem
// (the same W, compliance included, whose solution is unique), so the velocities after the
// step agree to the solvers' acceptance.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "fixtures.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
namespace {

constexpr double kRadius = 5e-4;  // m, the hair benchmark's strand half-thickness

struct Outcome {
  std::vector<Vec2> velocities;  // m/s, of 21 points along each rod
  ContactStepStats last;
};

// Six strands of 0.2 m (N = 4) lying stacked on the ground, 0.2 mm apart (within the 1 mm
// margin, so each touches the next along its length), staggered by 1 cm, falling at 0.3 m/s
// and sliding sideways at 0.05 k m/s: one island of ~100 contacts (6 rods), some pressing and
// sliding, some sticking, some open.
Outcome pileStep(const ContactSolverOptions& solver) {
  World world(Vec2(0.0, -9.81));
  world.options().adaptive = false;
  world.options().maxStep = 1e-3;
  world.options().integrator = Integrator::SemiImplicit;
  Material m;
  m.bendingStiffness = 2e-5;
  m.massPerLength = 0.003;
  m.internalDamping = 0.02;
  for (int k = 0; k < 6; ++k) {
    const Vec2 start(0.01 * k, kRadius + k * (2.0 * kRadius + 2e-4));
    Rod rod("strand" + std::to_string(k), RodModel::SuperClothoid,
            test::straightShape(RodModel::SuperClothoid, 4, 0.2, 0.0, start), m, test::freeEnd());
    test::setRigidVelocity(rod, Vec2(0.05 * k, -0.3), 0.0, start);
    world.addRod(std::move(rod));
  }
  auto hook = std::make_shared<ConstraintContactHook>();
  hook->addObstacle(Obstacle::ground(0.0, 0.3));
  hook->options().radius = kRadius;
  hook->options().rodContact = true;
  hook->options().rodFriction = 0.2;
  hook->options().solver = solver;
  hook->validate(world);
  world.addHook(hook);
  std::string why;
  EXPECT_TRUE(world.tryStep(1e-3, &why)) << why;
  Outcome out;
  for (const Rod& r : world.rods())
    for (int j = 0; j <= 20; ++j)
      out.velocities.push_back(test::pointVelocity(r, r.length() * j / 20));
  out.last = hook->stats().last;
  return out;
}

TEST(MatrixFree, PileAgreesWithTheDenseNewton) {
  ContactSolverOptions dense;
  dense.matrixFreeAbove = 1 << 30;  // every island by the dense Newton
  ContactSolverOptions plain;
  plain.overRelaxation = 1.0;
  plain.activeSetNewton = false;
  const ContactSolverOptions defaults;
  const Outcome reference = pileStep(dense);
  const Outcome sweeps = pileStep(plain);
  const Outcome fast = pileStep(defaults);
  // The case is what it claims: one large island, matrix-free where asked, all converged.
  EXPECT_GT(reference.last.contacts, defaults.matrixFreeAbove);
  EXPECT_EQ(reference.last.islands, 1);
  EXPECT_EQ(reference.last.solver, ContactSolver::Newton);
  EXPECT_TRUE(reference.last.converged);
  EXPECT_EQ(sweeps.last.solver, ContactSolver::GaussSeidel);
  EXPECT_EQ(fast.last.solver, ContactSolver::GaussSeidel);
  EXPECT_TRUE(sweeps.last.converged);
  EXPECT_TRUE(fast.last.converged);
  EXPECT_LE(fast.last.residual, defaults.gaussSeidelTolerance);
  // The point velocities: the Gauss-Seidel solves stop at an Alart-Curnier residual of
  // 1e-10 m/s, the contact velocities that far from the solution; through the redundant rows
  // (W singular but for its 1e-9 compliance: 228 rows on 30 coordinates) a point between the
  // contacts may be off by more (8e-10 m/s measured). kVelocityTol = 1e-8 m/s, 100 times the
  // acceptance (3e-8 of the 0.3 m/s fall, 1e-11 m of motion in the step), bounds it.
  constexpr double kVelocityTol = 1e-8;
  auto worst = [&](const Outcome& o) {
    double w = 0.0;
    for (std::size_t j = 0; j < o.velocities.size(); ++j)
      w = std::max(w, (o.velocities[j] - reference.velocities[j]).norm());
    return w;
  };
  double scale = 0.0;
  for (const Vec2& v : reference.velocities) scale = std::max(scale, v.norm());
  const double errSweeps = worst(sweeps), errFast = worst(fast);
  EXPECT_LT(errSweeps, kVelocityTol);
  EXPECT_LT(errFast, kVelocityTol);
  // The over-relaxed sweeps with the Newton step reach the acceptance in fewer sweeps.
  EXPECT_LT(fast.last.iterations, sweeps.last.iterations);
  std::printf(
      "pile: %d contacts, max |v| %.3g; dense Newton %d iterations; plain sweeps %d "
      "(|dv| %.2g); over-relaxed + Newton step %d sweeps (|dv| %.2g, residual %.2g m/s)\n",
      reference.last.contacts, scale, reference.last.iterations, sweeps.last.iterations, errSweeps,
      fast.last.iterations, errFast, fast.last.residual);
}

TEST(MatrixFree, OverRelaxationIsValidated) {
  ContactOptions o;
  o.solver.overRelaxation = 2.0;
  EXPECT_NE(o.validate().find("over-relaxation"), std::string::npos);
  o.solver.overRelaxation = 0.0;
  EXPECT_NE(o.validate().find("over-relaxation"), std::string::npos);
  o.solver.overRelaxation = 1.0;
  EXPECT_EQ(o.validate(), "");
}

}  // namespace
}  // namespace sc
