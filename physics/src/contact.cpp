// The constraint and contact step hook (docs/DESIGN.md, Constraints and contact): KKT solve
// of the bilateral constraints, contact detection, Delassus operator, exact Coulomb friction
// (solver in contact_solver.cpp) and the position projection of the constraints.
#include "superclothoid/physics/contact.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace sc::physics {
using namespace sc::geometry;

std::string ContactOptions::validate() const {
  auto nonNegative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!nonNegative(radius)) return "radius must be >= 0 (m)";
  if (!positive(margin)) return "margin must be > 0 (m)";
  if (!positive(sagTolerance)) return "sagTolerance must be > 0 (m)";
  if (minSamplesPerElement < 1) return "minSamplesPerElement must be >= 1";
  if (!(penetrationCorrection >= 0.0 && penetrationCorrection <= 1.0))
    return "penetrationCorrection must be in [0, 1]";
  if (!nonNegative(compliance)) return "compliance must be >= 0";
  if (!nonNegative(constraintCorrection)) return "constraintCorrection must be >= 0";
  if (projectionIterations < 0) return "projectionIterations must be >= 0";
  if (!nonNegative(rodFriction)) return "friction between rods must be >= 0";
  if (solver.maxNewtonIterations < 0 || solver.maxGaussSeidelSweeps < 0)
    return "solver iteration caps must be >= 0";
  if (!positive(solver.tolerance) || !positive(solver.gaussSeidelTolerance))
    return "solver tolerances must be > 0 (m/s)";
  return "";
}

void ContactStatsSink::record(const ContactStepStats& s) {
  last = s;
  ++solves;
  if (s.contacts > 0) ++contactSolves;
  if (s.fellBack) ++fallbacks;
  if (!s.converged) ++unconverged;
  if (s.solver == ContactSolver::GaussSeidel) {
    gaussSeidelSweeps += s.iterations;
  } else {
    newtonIterations += s.iterations;
  }
  maxContacts = std::max(maxContacts, s.contacts);
  maxResidual = std::max(maxResidual, s.residual);
  maxConstraintError = std::max(maxConstraintError, s.constraintError);
  if (keepHistory) history.push_back(s);
}

namespace {

AngleBasisCurve curveAt(const Rod& rod, const Eigen::VectorXd& q) {
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  std::vector<double> c(q.data(), q.data() + m);
  return AngleBasisCurve(toCurveModel(rod.model()), Vec2(q[m + 1], q[m + 2]), q[m], rod.lengths(),
                         std::move(c));
}

// Full q of rod i after a step of h with free velocities v (global vector at `offset`).
Eigen::VectorXd predictedCoordinates(const Rod& rod, const RodStep& step, const Eigen::VectorXd& v,
                                     Eigen::Index offset, double h) {
  Eigen::VectorXd q = step.prescribedNext;
  const Eigen::VectorXd& q0 = rod.coordinates();
  for (std::size_t a = 0; a < step.free.size(); ++a) {
    const int k = step.free[a];
    q[k] = q0[k] + h * v[offset + static_cast<Eigen::Index>(a)];
  }
  return q;
}

struct Contact {
  std::size_t rod = 0;
  double s = 0.0;
  std::optional<std::size_t> otherRod;  // rod-rod contact: the normal points from other to rod
  double otherS = 0.0;
  Vec2 normal{0.0, 1.0};
  double gap = 0.0;  // m, minus the rod radius
  double friction = 0.0;
};

// Candidate abscissae of a rod: element ends and interior points such that the curve between
// two neighbours leaves their chord by at most `sag` (d^2 kappa / 8 <= sag).
std::vector<double> candidateAbscissae(const AngleBasisCurve& curve, const ContactOptions& opt) {
  std::vector<double> s{0.0};
  const std::vector<double>& nodes = curve.nodeAbscissae();
  for (std::size_t e = 0; e + 1 < nodes.size(); ++e) {
    const double l = nodes[e + 1] - nodes[e];
    const double kappa = std::max(std::abs(curve.curvature(nodes[e] + 1e-9 * l)),
                                  std::abs(curve.curvature(nodes[e + 1] - 1e-9 * l)));
    int k = std::max(1, opt.minSamplesPerElement);
    if (kappa > 0.0 && opt.sagTolerance > 0.0)
      k = std::max(k, static_cast<int>(std::ceil(l / std::sqrt(8.0 * opt.sagTolerance / kappa))));
    k = std::min(k, 4096);
    for (int j = 1; j <= k; ++j) s.push_back(nodes[e] + l * j / k);
  }
  s.back() = curve.length();
  return s;
}

// Golden-section search of the minimum gap on [lo, hi].
double nearestAbscissa(const AngleBasisCurve& curve, const Obstacle& o, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = obstacleGap(o, curve.position(x1), nullptr);
  double f2 = obstacleGap(o, curve.position(x2), nullptr);
  for (int it = 0; it < 40 && b - a > 1e-10 * (hi - lo + 1e-300); ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = obstacleGap(o, curve.position(x1), nullptr);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = obstacleGap(o, curve.position(x2), nullptr);
    }
  }
  return 0.5 * (a + b);
}

void detectObstacleContacts(std::size_t rodIndex, const AngleBasisCurve& now,
                            const AngleBasisCurve& predicted,
                            const std::vector<Obstacle>& obstacles, const ContactOptions& opt,
                            std::vector<Contact>& out) {
  if (obstacles.empty()) return;
  const std::vector<double> s = candidateAbscissae(now, opt);
  std::vector<Vec2> pNow(s.size()), pNext(s.size());
  for (std::size_t j = 0; j < s.size(); ++j) {
    pNow[j] = now.position(s[j]);
    pNext[j] = predicted.position(s[j]);
  }
  const double reach = opt.radius + opt.margin;
  std::vector<double> g(s.size());
  for (const Obstacle& o : obstacles) {
    std::vector<char> taken(s.size(), 0);
    for (std::size_t j = 0; j < s.size(); ++j) {
      g[j] = obstacleGap(o, pNow[j], nullptr);
      const double gp = obstacleGap(o, pNext[j], nullptr);
      if (std::min(g[j], gp) < reach) taken[j] = 1;
    }
    // The nearest point between samples: refine each strict discrete local minimum of the gap
    // that is close enough, so a contact is never missed between two candidates.
    std::vector<double> extra;
    for (std::size_t j = 1; j + 1 < s.size(); ++j) {
      if (!(g[j] <= g[j - 1] && g[j] <= g[j + 1]) || (g[j] == g[j - 1] && g[j] == g[j + 1]))
        continue;
      const double spacing = std::max(s[j + 1] - s[j], s[j] - s[j - 1]);
      if (g[j] > reach + spacing) continue;
      const double best = nearestAbscissa(now, o, s[j - 1], s[j + 1]);
      const double gb = obstacleGap(o, now.position(best), nullptr);
      if (gb >= reach || gb >= g[j]) continue;
      // Replace a candidate that is very close, otherwise add one.
      const double tol = 0.25 * std::min(s[j + 1] - s[j], s[j] - s[j - 1]);
      std::size_t nearest = std::abs(s[j - 1] - best) < std::abs(s[j] - best) ? j - 1 : j;
      if (std::abs(s[j + 1] - best) < std::abs(s[nearest] - best)) nearest = j + 1;
      if (std::abs(s[nearest] - best) < tol) {
        taken[nearest] = 2;
        extra.push_back(best);
      } else {
        extra.push_back(best);
      }
    }
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (taken[j] != 1) continue;
      Contact c;
      c.rod = rodIndex;
      c.s = s[j];
      c.gap = obstacleGap(o, pNow[j], &c.normal) - opt.radius;
      c.friction = o.friction;
      out.push_back(c);
    }
    for (double sx : extra) {
      Contact c;
      c.rod = rodIndex;
      c.s = sx;
      c.gap = obstacleGap(o, now.position(sx), &c.normal) - opt.radius;
      c.friction = o.friction;
      out.push_back(c);
    }
  }
}

// Contact between rods (A != B) or between distant parts of one rod (A == B): each candidate
// point of A against the chords between B's candidates (which stay within the sag tolerance
// of the curve), the nearest chord per point; a contact when the gap |r_A - r_B| - 2 radius,
// now or after the step, is below the margin. For one rod, places closer than `exclusion`
// along the rod are neighbours, not contacts, and only s_A < s_B is kept.
void detectRodContacts(std::size_t ia, std::size_t ib, const AngleBasisCurve& nowA,
                       const AngleBasisCurve& nextA, const AngleBasisCurve& nowB,
                       const AngleBasisCurve& nextB, const ContactOptions& opt,
                       std::vector<Contact>& out) {
  const std::vector<double> sa = candidateAbscissae(nowA, opt);
  const std::vector<double> sb = ia == ib ? sa : candidateAbscissae(nowB, opt);
  auto positions = [](const AngleBasisCurve& c, const std::vector<double>& s) {
    std::vector<Vec2> p(s.size());
    for (std::size_t j = 0; j < s.size(); ++j) p[j] = c.position(s[j]);
    return p;
  };
  const std::vector<Vec2> pa = positions(nowA, sa), qa = positions(nextA, sa);
  const std::vector<Vec2> pb = ia == ib ? pa : positions(nowB, sb);
  const std::vector<Vec2> qb = ia == ib ? qa : positions(nextB, sb);
  const double reach = 2.0 * opt.radius + opt.margin;
  double spacing = 0.0;
  for (std::size_t j = 1; j < sb.size(); ++j) spacing = std::max(spacing, sb[j] - sb[j - 1]);
  const double exclusion = std::max(3.0 * spacing, 10.0 * reach);
  // Bounding boxes of both shapes (now and next) to skip far pairs quickly.
  BoundingBox boxB{pb[0], pb[0]};
  for (std::size_t k = 0; k < pb.size(); ++k) boxB.extend(pb[k]), boxB.extend(qb[k]);
  for (std::size_t j = 0; j < sa.size(); ++j) {
    const Vec2& p = pa[j];
    const double far = reach + spacing;
    if (p.x() < boxB.min.x() - far || p.x() > boxB.max.x() + far || p.y() < boxB.min.y() - far ||
        p.y() > boxB.max.y() + far)
      continue;
    double best = 1e300, bestS = 0.0;
    for (std::size_t k = 0; k + 1 < sb.size(); ++k) {
      if (ia == ib && sb[k] < sa[j] + exclusion) continue;
      const Vec2 d = pb[k + 1] - pb[k];
      const double t = std::clamp((p - pb[k]).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
      const double gNow = (p - (pb[k] + t * d)).norm();
      const Vec2 dn = qb[k + 1] - qb[k];
      const double gNext = (qa[j] - (qb[k] + t * dn)).norm();
      const double g = std::min(gNow, gNext);
      if (g < best) best = g, bestS = sb[k] + t * (sb[k + 1] - sb[k]);
    }
    if (best - 2.0 * opt.radius >= opt.margin) continue;
    Contact c;
    c.rod = ia;
    c.s = sa[j];
    c.otherRod = ib;
    c.otherS = bestS;
    const Vec2 d = p - nowB.position(bestS);
    const double dist = d.norm();
    c.normal = dist > 1e-12 ? Vec2(d / dist) : Vec2(perp(nowB.tangent(bestS)));
    c.gap = dist - 2.0 * opt.radius;
    c.friction = opt.rodFriction;
    out.push_back(c);
  }
}

// X = A^-1 B with the block-diagonal A (one Cholesky factor per rod).
Eigen::MatrixXd solveBlocks(const std::vector<RodStep>& steps, const std::vector<Eigen::Index>& off,
                            const Eigen::MatrixXd& B) {
  Eigen::MatrixXd X(B.rows(), B.cols());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto nf = static_cast<Eigen::Index>(steps[i].free.size());
    if (nf == 0) continue;
    X.middleRows(off[i], nf) = steps[i].factor.solve(B.middleRows(off[i], nf));
  }
  return X;
}

// Scatter a full-q gradient row of rod i into the free columns of a global row; return the
// contribution of the prescribed coordinates (grad . v_prescribed at t+h).
double scatterRow(const Eigen::RowVectorXd& grad, const RodStep& step, Eigen::Index offset,
                  Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> row) {
  double prescribed = 0.0;
  std::size_t a = 0;
  for (Eigen::Index k = 0; k < grad.size(); ++k) {
    if (a < step.free.size() && step.free[a] == k) {
      row[offset + static_cast<Eigen::Index>(a)] += grad[k];
      ++a;
    } else {
      prescribed += grad[k] * step.prescribedVelocityNext[k];
    }
  }
  return prescribed;
}

}  // namespace

void ConstraintContactHook::validate(const World& world) const {
  if (const std::string why = options_.validate(); !why.empty())
    throw std::invalid_argument("contact options: " + why);
  for (const BilateralConstraint& c : constraints_) validateConstraint(c, world.rods());
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const Obstacle& o = obstacles_[i];
    const std::string who = "obstacle " + std::to_string(i);
    if (!(o.friction >= 0.0) || !std::isfinite(o.friction))
      throw std::invalid_argument(who + ": friction must be finite and >= 0");
    if (o.kind == Obstacle::Kind::HalfPlane && !(std::abs(o.normal.norm() - 1.0) < 1e-9))
      throw std::invalid_argument(who + ": the half-plane normal must be a non-zero vector");
    if (o.kind == Obstacle::Kind::Segment && !((o.b - o.a).norm() > 0.0))
      throw std::invalid_argument(who + ": the segment has zero length");
    if (o.kind == Obstacle::Kind::Circle && !(o.radius > 0.0))
      throw std::invalid_argument(who + ": the circle radius must be > 0");
  }
  if (!(options_.radius >= 0.0) || !(options_.margin > 0.0))
    throw std::invalid_argument("contact: radius must be >= 0 and margin > 0");
}

bool ConstraintContactHook::adjustVelocities(const World& world, std::vector<RodStep>& steps,
                                             double t, double h, std::string* why) {
  const std::vector<Rod>& rods = world.rods();
  ContactStepStats st;
  st.time = t;
  st.step = h;
  std::vector<Eigen::Index> off(steps.size() + 1, 0);
  for (std::size_t i = 0; i < steps.size(); ++i)
    off[i + 1] = off[i] + static_cast<Eigen::Index>(steps[i].free.size());
  const Eigen::Index nv = off.back();
  Eigen::VectorXd vf(nv);
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (off[i + 1] > off[i]) vf.segment(off[i], off[i + 1] - off[i]) = steps[i].freeVelocity;

  std::vector<const AngleBasisCurve*> curves(rods.size());
  for (std::size_t i = 0; i < rods.size(); ++i) curves[i] = &rods[i].curve();

  // 1. Bilateral constraints: G v = e, e = -beta C / h - G_prescribed v_prescribed.
  std::vector<ConstraintRow> rows;
  for (const BilateralConstraint& c : constraints_) evaluateConstraint(c, curves, true, rows);
  std::vector<std::size_t> kept;  // rows with a free gradient
  Eigen::MatrixXd G(static_cast<Eigen::Index>(rows.size()), nv);
  Eigen::VectorXd e(static_cast<Eigen::Index>(rows.size()));
  G.setZero();
  Eigen::Index nb = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ConstraintRow& row = rows[k];
    auto g = G.row(nb);
    double presc = scatterRow(row.gradA, steps[row.rodA], off[row.rodA], g);
    if (row.rodB) presc += scatterRow(row.gradB, steps[*row.rodB], off[*row.rodB], g);
    if (g.norm() <= 1e-14 * (1.0 + row.gradA.norm())) {
      g.setZero();
      continue;  // depends on prescribed coordinates only: nothing to solve for
    }
    e[nb] = -options_.constraintCorrection * row.value / h - presc;
    kept.push_back(k);
    ++nb;
  }
  G.conservativeResize(nb, nv);
  e.conservativeResize(nb);
  st.constraintRows = static_cast<int>(nb);

  Eigen::VectorXd v0 = vf;
  Eigen::MatrixXd Y;
  Eigen::LLT<Eigen::MatrixXd> Sfactor;
  if (nb > 0) {
    Y = solveBlocks(steps, off, G.transpose());
    Eigen::MatrixXd S = G * Y;
    Sfactor.compute(S);
    if (Sfactor.info() != Eigen::Success) {
      // Redundant constraints: a tiny Tikhonov term keeps the KKT solve defined.
      const double reg = 1e-12 * (S.trace() / static_cast<double>(nb) + 1e-300);
      S.diagonal().array() += reg;
      Sfactor.compute(S);
      if (Sfactor.info() != Eigen::Success) {
        if (why) *why = "the constraint system (H A^-1 H^T) is singular";
        return false;
      }
    }
    v0 = vf + Y * Sfactor.solve(e - G * vf);
  }

  // 2. Contact detection on the current shape and the shape after the constrained step.
  std::vector<Contact> contacts;
  const bool rodPairs = options_.rodContact || options_.selfContact;
  if (!obstacles_.empty() || rodPairs) {
    std::vector<AngleBasisCurve> predicted;
    predicted.reserve(rods.size());
    for (std::size_t i = 0; i < rods.size(); ++i) {
      const Eigen::VectorXd qp = predictedCoordinates(rods[i], steps[i], v0, off[i], h);
      predicted.push_back(curveAt(rods[i], qp));
      detectObstacleContacts(i, *curves[i], predicted.back(), obstacles_, options_, contacts);
    }
    for (std::size_t a = 0; a < rods.size() && rodPairs; ++a)
      for (std::size_t b = a; b < rods.size(); ++b) {
        if ((a == b && !options_.selfContact) || (a != b && !options_.rodContact)) continue;
        detectRodContacts(a, b, *curves[a], predicted[a], *curves[b], predicted[b], options_,
                          contacts);
      }
  }
  st.contacts = static_cast<int>(contacts.size());
  for (const Contact& c : contacts) {
    steps[c.rod].touching = true;
    if (c.otherRod) steps[*c.otherRod].touching = true;
  }

  Eigen::VectorXd v = v0;
  if (!contacts.empty()) {
    // 3. Contact rows (n^T J, t^T J), Delassus operator and free relative velocity.
    const auto nc = static_cast<Eigen::Index>(contacts.size());
    Eigen::MatrixXd Hc = Eigen::MatrixXd::Zero(2 * nc, nv);
    Eigen::VectorXd uShift(2 * nc);
    Eigen::VectorXd mu(nc);
    for (Eigen::Index i = 0; i < nc; ++i) {
      const Contact& c = contacts[static_cast<std::size_t>(i)];
      const AngleBasisCurve::Jacobian J = curves[c.rod]->positionJacobian(c.s);
      const Vec2 tangent = -perp(c.normal);
      const Eigen::RowVectorXd jn = c.normal.transpose() * J;
      const Eigen::RowVectorXd jt = tangent.transpose() * J;
      uShift[2 * i] = scatterRow(jn, steps[c.rod], off[c.rod], Hc.row(2 * i));
      uShift[2 * i + 1] = scatterRow(jt, steps[c.rod], off[c.rod], Hc.row(2 * i + 1));
      if (c.otherRod) {  // relative velocity: minus the other rod's point velocity
        const AngleBasisCurve::Jacobian JB = curves[*c.otherRod]->positionJacobian(c.otherS);
        const Eigen::RowVectorXd bn = -(c.normal.transpose() * JB);
        const Eigen::RowVectorXd bt = -(tangent.transpose() * JB);
        const std::size_t ob = *c.otherRod;
        uShift[2 * i] += scatterRow(bn, steps[ob], off[ob], Hc.row(2 * i));
        uShift[2 * i + 1] += scatterRow(bt, steps[ob], off[ob], Hc.row(2 * i + 1));
      }
      // u_n + g/h >= 0: an open gap may close within the step; a penetration is pushed out
      // by a fraction of it per step.
      const double g = c.gap >= 0.0 ? c.gap : options_.penetrationCorrection * c.gap;
      uShift[2 * i] += g / h;
      mu[i] = c.friction;
    }
    Eigen::MatrixXd PHt = solveBlocks(steps, off, Hc.transpose());
    if (nb > 0) PHt -= Y * Sfactor.solve(G * PHt);
    Eigen::MatrixXd W = Hc * PHt;
    W = 0.5 * (W + W.transpose()).eval();
    // Redundant contacts (a rod lying flat, several candidates at a ball's bottom) make W
    // singular and the impulses non-unique; a tiny compliance makes them unique and keeps the
    // Newton Jacobian invertible. It changes u by compliance * r: ~1e-9 of the velocities.
    if (options_.compliance > 0.0 && nc > 0)
      W.diagonal().array() += options_.compliance * W.diagonal().maxCoeff();
    const Eigen::VectorXd uFree = Hc * v0 + uShift;
    // 4. Exact Coulomb friction.
    const ContactSolution sol = solveFrictionalContact(W, uFree, mu, options_.solver);
    st.solver = sol.solver;
    st.iterations = sol.newtonIterations + sol.gaussSeidelSweeps;
    st.residual = sol.residual;
    st.fellBack = sol.fellBack;
    st.converged = sol.converged;
    if (!sol.impulses.allFinite()) {
      if (why) *why = "the contact solver produced non-finite impulses";
      return false;
    }
    v = v0 + PHt * sol.impulses;
  }

  // 5. Project the predicted positions onto C = 0 (chord Newton with the step's S).
  if (nb > 0) {
    std::vector<AngleBasisCurve> trial;
    trial.reserve(rods.size());
    for (int it = 0; it <= options_.projectionIterations; ++it) {
      trial.clear();
      std::vector<const AngleBasisCurve*> tc(rods.size());
      for (std::size_t i = 0; i < rods.size(); ++i)
        trial.push_back(curveAt(rods[i], predictedCoordinates(rods[i], steps[i], v, off[i], h)));
      for (std::size_t i = 0; i < rods.size(); ++i) tc[i] = &trial[i];
      std::vector<ConstraintRow> after;
      for (const BilateralConstraint& c : constraints_) evaluateConstraint(c, tc, false, after);
      Eigen::VectorXd C(nb);
      double worst = 0.0, scale = 1.0;
      for (Eigen::Index k = 0; k < nb; ++k) {
        C[k] = after[kept[static_cast<std::size_t>(k)]].value;
        worst = std::max(worst, std::abs(C[k]));
      }
      for (const Rod& r : rods) scale = std::max(scale, r.length());
      st.constraintError = worst;
      if (worst <= options_.projectionTolerance * scale || it == options_.projectionIterations)
        break;
      v -= Y * Sfactor.solve(C / h);
    }
  }

  for (std::size_t i = 0; i < steps.size(); ++i)
    if (off[i + 1] > off[i]) steps[i].velocity = v.segment(off[i], off[i + 1] - off[i]);

  // 6. Implicit midpoint: v holds the steps' mean velocities w (positions q+ = q + h w, as
  // SHAKE does); the end velocities v+ = 2 w - v are then projected onto the constraints at
  // q+, H(q+) v+ = -H_P v+_P (as RATTLE does), else a velocity that violates them flips sign
  // every step instead of being removed, and the next step starts off the manifold.
  if (nb > 0 && !steps.empty() && steps.front().midpoint) {
    Eigen::VectorXd vEnd(nv);
    for (std::size_t i = 0; i < steps.size(); ++i)
      for (std::size_t a = 0; a < steps[i].free.size(); ++a) {
        const Eigen::Index k = off[i] + static_cast<Eigen::Index>(a);
        vEnd[k] = 2.0 * v[k] - rods[i].velocities()[steps[i].free[a]];
      }
    std::vector<AngleBasisCurve> ends;
    ends.reserve(rods.size());
    for (std::size_t i = 0; i < rods.size(); ++i)
      ends.push_back(curveAt(rods[i], predictedCoordinates(rods[i], steps[i], v, off[i], h)));
    std::vector<const AngleBasisCurve*> ec(rods.size());
    for (std::size_t i = 0; i < rods.size(); ++i) ec[i] = &ends[i];
    std::vector<ConstraintRow> endRows;
    for (const BilateralConstraint& c : constraints_) evaluateConstraint(c, ec, true, endRows);
    auto prescribedPart = [&](const Eigen::RowVectorXd& grad, std::size_t rod) {
      double sum = 0.0;
      const Rod& r = rods[rod];
      for (std::size_t k = r.coordinateCount(); k < r.size(); ++k)
        if (r.isPrescribed(k))
          sum += grad[static_cast<Eigen::Index>(k)] * r.prescribedVelocity(k, t + h);
      return sum;
    };
    Eigen::MatrixXd Gend = Eigen::MatrixXd::Zero(nb, nv);
    Eigen::VectorXd target(nb);
    for (Eigen::Index k = 0; k < nb; ++k) {
      const ConstraintRow& row = endRows[kept[static_cast<std::size_t>(k)]];
      scatterRow(row.gradA, steps[row.rodA], off[row.rodA], Gend.row(k));
      double presc = prescribedPart(row.gradA, row.rodA);
      if (row.rodB) {
        scatterRow(row.gradB, steps[*row.rodB], off[*row.rodB], Gend.row(k));
        presc += prescribedPart(row.gradB, *row.rodB);
      }
      target[k] = -presc;
    }
    const Eigen::MatrixXd Yend = solveBlocks(steps, off, Gend.transpose());
    Eigen::MatrixXd Send = Gend * Yend;
    Send.diagonal().array() += 1e-12 * (Send.trace() / static_cast<double>(nb) + 1e-300);
    const Eigen::LLT<Eigen::MatrixXd> endFactor(Send);
    if (endFactor.info() != Eigen::Success) {
      if (why) *why = "the constraint system at the end of the step is singular";
      return false;
    }
    vEnd += Yend * endFactor.solve(target - Gend * vEnd);
    for (std::size_t i = 0; i < steps.size(); ++i)
      steps[i].endVelocity = vEnd.segment(off[i], off[i + 1] - off[i]);
  }
  stats_.record(st);
  if (external_) external_->record(st);
  return true;
}

double constraintViolation(const World& world, const std::vector<BilateralConstraint>& cs) {
  std::vector<const AngleBasisCurve*> curves;
  for (const Rod& r : world.rods()) curves.push_back(&r.curve());
  std::vector<ConstraintRow> rows;
  for (const BilateralConstraint& c : cs) evaluateConstraint(c, curves, false, rows);
  double worst = 0.0;
  for (const ConstraintRow& r : rows) worst = std::max(worst, std::abs(r.value));
  return worst;
}

}  // namespace sc::physics
