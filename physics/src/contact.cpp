// The constraint and contact step hook (docs/DESIGN.md, Constraints and contact): KKT solve
// of the bilateral constraints, contact detection, Delassus operator, exact Coulomb friction
// (solver in contact_solver.cpp) and the position projection of the constraints.
#include "superclothoid/physics/contact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "quadrature.h"
#include "superclothoid/physics/broad_phase.h"

namespace sc::physics {
using namespace sc::geometry;

// The exact solution of one contact's 2D problem u = W r + q (contact_solver.cpp).
Eigen::Vector2d localContactSolve(const Eigen::Matrix2d& W, const Eigen::Vector2d& q, double mu);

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
  if (!(restitution >= 0.0 && restitution <= 1.0)) return "restitution must be in [0, 1]";
  if (!nonNegative(maxAcceptedResidual)) return "maxAcceptedResidual must be >= 0 (m/s)";
  if (!positive(solver.maxGaussSeidelWork)) return "the solver's work bound must be > 0";
  if (solver.maxNewtonIterations < 0 || solver.maxGaussSeidelSweeps < 0 ||
      solver.matrixFreeAbove < 0)
    return "solver iteration caps must be >= 0";
  if (!(solver.overRelaxation > 0.0 && solver.overRelaxation < 2.0))
    return "the solver's over-relaxation must be in (0, 2)";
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
  int obstacle = -1;  // obstacle contact: its index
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

// A rod's candidates now and after the step, their largest spacing, and the box of both
// (the chords between candidates lie in it; the curve within the sag tolerance of them).
struct RodSamples {
  std::vector<double> s;
  std::vector<Vec2> now, next;
  double spacing = 0.0;
  BoundingBox box;
};

RodSamples samplesOf(const AngleBasisCurve& now, const AngleBasisCurve& next,
                     const ContactOptions& opt) {
  RodSamples r;
  r.s = candidateAbscissae(now, opt);
  r.now.resize(r.s.size());
  r.next.resize(r.s.size());
  for (std::size_t j = 0; j < r.s.size(); ++j) {
    r.now[j] = now.position(r.s[j]);
    r.next[j] = next.position(r.s[j]);
  }
  for (std::size_t j = 1; j < r.s.size(); ++j) r.spacing = std::max(r.spacing, r.s[j] - r.s[j - 1]);
  r.box = BoundingBox{r.now[0], r.now[0]};
  for (std::size_t j = 0; j < r.s.size(); ++j) r.box.extend(r.now[j]), r.box.extend(r.next[j]);
  const Vec2 pad = Vec2::Constant(opt.sagTolerance);
  r.box.min -= pad;
  r.box.max += pad;
  return r;
}

// A lower bound of the gap between any point of `box` and the obstacle.
double boxGapLowerBound(const BoundingBox& box, const Obstacle& o) {
  switch (o.kind) {
    case Obstacle::Kind::HalfPlane: {
      double g = 1e300;
      for (const Vec2& c :
           {box.min, box.max, Vec2(box.min.x(), box.max.y()), Vec2(box.max.x(), box.min.y())})
        g = std::min(g, obstacleGap(o, c, nullptr));
      return g;
    }
    case Obstacle::Kind::Circle: {
      const Vec2 nearest = o.a.cwiseMax(box.min).cwiseMin(box.max);
      return (nearest - o.a).norm() - o.radius;
    }
    case Obstacle::Kind::Segment: {
      const Vec2 lo = o.a.cwiseMin(o.b), hi = o.a.cwiseMax(o.b);
      const Vec2 d = (lo - box.max).cwiseMax(box.min - hi).cwiseMax(Vec2::Zero());
      return d.norm();
    }
    case Obstacle::Kind::Polygon: {
      // Outside the polygon's box the gap is at least the distance between the boxes; a box
      // that meets it may hold points inside (no bound).
      BoundingBox pb{o.points.front(), o.points.front()};
      for (const Vec2& q : o.points) pb.extend(q);
      const Vec2 d = (pb.min - box.max).cwiseMax(box.min - pb.max);
      if (d.x() <= 0.0 && d.y() <= 0.0) return -std::numeric_limits<double>::infinity();
      return d.cwiseMax(Vec2::Zero()).norm();
    }
  }
  return 0.0;
}

bool insideAny(const std::vector<std::pair<double, double>>& intervals, double s) {
  for (const auto& [a, b] : intervals)
    if (s >= a && s <= b) return true;
  return false;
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

// `inside` (per obstacle): the abscissa intervals of this rod that ignore the obstacle.
void detectObstacleContacts(std::size_t rodIndex, const AngleBasisCurve& now,
                            const RodSamples& samples, const std::vector<Obstacle>& obstacles,
                            const std::vector<std::pair<double, double>>* inside,
                            const ContactOptions& opt, std::vector<Contact>& out) {
  if (obstacles.empty()) return;
  const std::vector<double>& s = samples.s;
  const std::vector<Vec2>& pNow = samples.now;
  const std::vector<Vec2>& pNext = samples.next;
  const double reach = opt.radius + opt.margin;
  std::vector<double> g(s.size());
  for (std::size_t oi = 0; oi < obstacles.size(); ++oi) {
    const Obstacle& o = obstacles[oi];
    if (boxGapLowerBound(samples.box, o) > reach + samples.spacing) continue;  // broad phase
    const std::vector<std::pair<double, double>>* skip =
        inside && !inside[oi].empty() ? &inside[oi] : nullptr;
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
      if (std::abs(s[nearest] - best) < tol) taken[nearest] = 2;
      extra.push_back(best);
    }
    auto add = [&](double sx, const Vec2& p) {
      if (skip && insideAny(*skip, sx)) return;
      Contact c;
      c.rod = rodIndex;
      c.s = sx;
      c.obstacle = static_cast<int>(oi);
      c.gap = obstacleGap(o, p, &c.normal) - opt.radius;
      c.friction = o.friction;
      out.push_back(c);
    };
    for (std::size_t j = 0; j < s.size(); ++j)
      if (taken[j] == 1) add(s[j], pNow[j]);
    for (double sx : extra) add(sx, now.position(sx));
  }
}

// Contact between rods (A != B) or between distant parts of one rod (A == B): each candidate
// point of A against the chords between B's candidates (which stay within the sag tolerance
// of the curve), the nearest chord per point; a contact when the gap |r_A - r_B| - 2 radius,
// now or after the step, is below the margin. For one rod, places closer than `exclusion`
// along the rod are neighbours, not contacts, and only s_A < s_B is kept.
void detectRodContacts(std::size_t ia, std::size_t ib, const RodSamples& A, const RodSamples& B,
                       const AngleBasisCurve& nowB, const ContactOptions& opt,
                       std::vector<Contact>& out) {
  const std::vector<double>& sa = A.s;
  const std::vector<double>& sb = B.s;
  const std::vector<Vec2>&pa = A.now, &qa = A.next, &pb = B.now, &qb = B.next;
  const double reach = 2.0 * opt.radius + opt.margin;
  const double spacing = B.spacing;
  const double exclusion = std::max(3.0 * spacing, 10.0 * reach);
  const BoundingBox& boxB = B.box;
  // Squared distances, and only chords that can be nearer than the reach (a point farther
  // than that from every chord, now and after the step, is no contact).
  const double reach2 = (reach + 1e-12) * (reach + 1e-12);
  for (std::size_t j = 0; j < sa.size(); ++j) {
    const Vec2& p = pa[j];
    const double far = reach + spacing;
    if (p.x() < boxB.min.x() - far || p.x() > boxB.max.x() + far || p.y() < boxB.min.y() - far ||
        p.y() > boxB.max.y() + far)
      continue;
    const Vec2& pn = qa[j];
    double best2 = reach2, bestS = 0.0;
    bool found = false;
    for (std::size_t k = 0; k + 1 < sb.size(); ++k) {
      if (ia == ib && sb[k] < sa[j] + exclusion) continue;
      const Vec2 d = pb[k + 1] - pb[k];
      const Vec2 e = p - pb[k];
      const double t = std::clamp(e.dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
      const double gNow = (e - t * d).squaredNorm();
      const double gNext = (pn - (qb[k] + t * (qb[k + 1] - qb[k]))).squaredNorm();
      const double g = std::min(gNow, gNext);
      if (g < best2) best2 = g, bestS = sb[k] + t * (sb[k + 1] - sb[k]), found = true;
    }
    if (!found) continue;
    const double best = std::sqrt(best2);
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

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance between segments p0-p1 and q0-q1 (0 when they cross).
double segmentDistance(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  const Vec2 d1 = p1 - p0, d2 = q1 - q0;
  const double denom = cross2(d1, d2);
  if (denom != 0.0) {
    const double t = cross2(q0 - p0, d2) / denom, u = cross2(q0 - p0, d1) / denom;
    if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) return 0.0;
  }
  auto pointSegment = [](const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
    return (p - (a + t * d)).norm();
  };
  return std::min({pointSegment(p0, q0, q1), pointSegment(p1, q0, q1), pointSegment(q0, p0, p1),
                   pointSegment(q1, p0, p1)});
}

// Closest distance between the chord polylines of two rods' candidates (now).
double polylineDistance(const RodSamples& a, const RodSamples& b) {
  double best = 1e300;
  for (std::size_t j = 0; j + 1 < a.now.size(); ++j)
    for (std::size_t k = 0; k + 1 < b.now.size(); ++k)
      best = std::min(best, segmentDistance(a.now[j], a.now[j + 1], b.now[k], b.now[k + 1]));
  return best;
}

// Which islands the matrix-free Gauss-Seidel solves (no bilateral constraints): an island
// of several rods with more than ContactSolverOptions::matrixFreeAbove (24) contacts, or of one rod with more than
// kDenseContacts. On several rods each contact couples only to the contacts on its two rods
// and the rows far outnumber the free coordinates (strands of 5 coordinates draped on each
// other: 36-92 contacts, 72-184 rows on 20-35 coordinates, rank W <= 33), where the dense
// Newton stalled in 35% of the solves (its Jacobian singular, the line search failing) and
// costs O(contacts^3); the sweeps cost O(contacts x coordinates per rod) (docs/DESIGN.md, 6).
// On one rod every contact couples to every other and Gauss-Seidel converges slowly (a rod
// lying flat on the ground with 73 contacts needs thousands of sweeps where Newton needs a
// few steps).
constexpr Eigen::Index kDenseContacts = 160;
// m/s: the fastest a penetration is pushed out (docs/DESIGN.md, 6).
constexpr double kMaxPushOut = 0.1;

// Union-find over rods (islands of coupled contacts).
struct Islands {
  std::vector<std::size_t> parent;
  explicit Islands(std::size_t n) : parent(n) {
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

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

// Projected Gauss-Seidel without the Delassus matrix, for large islands without bilateral
// constraints (docs/DESIGN.md, 6): per contact the rows h = [n^T; t^T] J over its one or two
// rods and the columns A^-1 h^T; a local exact solve per contact updates the rods' velocities
// v += A^-1 h^T dr, so a sweep costs O(contacts x coordinates per rod) instead of
// O(contacts^2), and Newton's O(contacts^3) never runs. Returns the residual (m/s, the
// Alart-Curnier measure of solveFrictionalContact) and the sweeps done.
struct SparseContact {
  struct Side {
    Eigen::Index offset = 0;  // into the island's local velocity
    Eigen::Index rows = 0;    // the rod's free coordinates
    // rows x 4, column-major, in one block shared by the island's contacts (contiguous, in
    // sweep order): (n^T J)^T, (t^T J)^T, then A^-1 of each (the columns of A^-1 h^T), so the
    // sweeps are plain dot products.
    const double* m = nullptr;
    Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 4>> matrix() const {
      return {m, rows, 4};
    }
  };
  std::array<Side, 2> sides;
  int sideCount = 0;
  Eigen::Matrix2d W = Eigen::Matrix2d::Zero();
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  double mu = 0.0;
};

Eigen::Vector2d sparseVelocity(const SparseContact& c, const Eigen::VectorXd& v) {
  double u0 = c.shift[0], u1 = c.shift[1];
  for (int k = 0; k < c.sideCount; ++k) {
    const SparseContact::Side& side = c.sides[static_cast<std::size_t>(k)];
    const double* vs = v.data() + side.offset;
    const double *h0 = side.m, *h1 = side.m + side.rows;
    for (Eigen::Index j = 0; j < side.rows; ++j) u0 += h0[j] * vs[j], u1 += h1[j] * vs[j];
  }
  return {u0, u1};
}

// v += A^-1 h^T d over the contact's rods.
void sparseApply(const SparseContact& c, const Eigen::Vector2d& d, Eigen::VectorXd& v) {
  for (int k = 0; k < c.sideCount; ++k) {
    const SparseContact::Side& side = c.sides[static_cast<std::size_t>(k)];
    double* vs = v.data() + side.offset;
    const double *x0 = side.m + 2 * side.rows, *x1 = side.m + 3 * side.rows;
    for (Eigen::Index j = 0; j < side.rows; ++j) vs[j] += x0[j] * d[0] + x1[j] * d[1];
  }
}

double sparseResidual(const std::vector<SparseContact>& cs, const Eigen::VectorXd& v,
                      const Eigen::VectorXd& r) {
  double worst = 0.0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Eigen::Vector2d u = sparseVelocity(cs[i], v);
    const double d = std::max(cs[i].W(0, 0), cs[i].W(1, 1));
    const double rho = d > 0.0 ? 1.0 / d : 1.0;
    const double rn = r[2 * static_cast<Eigen::Index>(i)],
                 rt = r[2 * static_cast<Eigen::Index>(i) + 1];
    const double zn = rn - rho * u[0], zt = rt - rho * u[1];
    const double bound = cs[i].mu * std::max(0.0, zn);
    worst = std::max({worst, std::abs(rn - std::max(0.0, zn)) / rho,
                      std::abs(rt - std::clamp(zt, -bound, bound)) / rho});
  }
  return worst;
}

// One generalized Newton step of the Alart-Curnier function (solveFrictionalContact's) with
// the active set read off the current iterate, solved on the island's sparse structure
// (docs/DESIGN.md, 6, step 4'): per contact z_n = r_n - rho u_n, z_t = r_t - rho u_t; a
// contact with z_n <= 0 is released (r = 0); a pressing one gets u_n = 0 and either u_t = 0
// (sticking, |z_t| < mu z_n) or r_t = sign(z_t) mu r_n (sliding). The unknowns are the
// active impulses; the rows are M dr = -u with M_kl = c_k^T A^-1 d_l (c_k the constraint
// row, d_l the direction of impulse l: n, t, or n + sign mu t when sliding), non-zero only
// for rows on a common rod, plus `eps` on the diagonal (the compliance that the local solves
// see in W). Gauss-Seidel finds the active set long before it converges on the impulses
// (islands of redundant contacts, 4-5 rows per coordinate, converge linearly and slowly); this
// step lands on the solution once the active set is right. Returns false (v, r unchanged)
// when the sparse LU fails; `work` estimates its multiply-adds: forming M (entries x 2
// coordinates per rod) and the LU (2 (nnz L + nnz U)^2 / rows, n^3 for a dense one).
bool sparseNewtonStep(const std::vector<SparseContact>& cs, double eps, Eigen::VectorXd& v,
                      Eigen::VectorXd& r, double& work) {
  struct Row {
    std::size_t contact;
    int kind;            // 0: normal (u_n = 0), 1: tangent (u_t = 0)
    double slide = 0.0;  // normal rows of a sliding contact: r_t = slide r_n
  };
  std::vector<Row> rows;
  Eigen::VectorXd rNew = r, vNew = v;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const SparseContact& c = cs[i];
    const auto k = 2 * static_cast<Eigen::Index>(i);
    const Eigen::Vector2d u = sparseVelocity(c, vNew);
    const double d = std::max(c.W(0, 0), c.W(1, 1));
    const double rho = d > 0.0 ? 1.0 / d : 1.0;
    const double zn = r[k] - rho * u[0], zt = r[k + 1] - rho * u[1];
    Eigen::Vector2d target = r.segment<2>(k);
    if (!(zn > 0.0)) {
      target.setZero();
    } else {
      rows.push_back({i, 0});
      if (std::abs(zt) < c.mu * zn) {
        rows.push_back({i, 1});
      } else {
        rows.back().slide = (zt > 0.0 ? 1.0 : -1.0) * c.mu;
        target[1] = rows.back().slide * target[0];
      }
    }
    const Eigen::Vector2d delta = target - rNew.segment<2>(k);
    if (delta[0] != 0.0 || delta[1] != 0.0) {
      sparseApply(c, delta, vNew);
      rNew.segment<2>(k) = target;
    }
  }
  const auto activeRows = static_cast<Eigen::Index>(rows.size());
  work = 0.0;
  if (rows.empty()) {
    v = vNew;
    r = rNew;
    return true;
  }
  // Rows by rod (a side's offset names its rod in the island).
  std::vector<std::tuple<Eigen::Index, std::size_t, std::size_t>> byRod;  // offset, row, side
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t sd = 0; sd < static_cast<std::size_t>(cs[rows[k].contact].sideCount); ++sd)
      byRod.emplace_back(cs[rows[k].contact].sides[sd].offset, k, sd);
  std::sort(byRod.begin(), byRod.end());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs(activeRows);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    rhs[static_cast<Eigen::Index>(k)] = -sparseVelocity(cs[rows[k].contact], vNew)[rows[k].kind];
    entries.emplace_back(k, k, eps);
  }
  for (std::size_t a = 0; a < byRod.size();) {
    std::size_t b = a;
    while (b < byRod.size() && std::get<0>(byRod[b]) == std::get<0>(byRod[a])) ++b;
    for (std::size_t x = a; x < b; ++x) {
      const auto& [o1, k, sk] = byRod[x];
      const auto ck = cs[rows[k].contact].sides[sk].matrix().col(rows[k].kind);
      for (std::size_t y = a; y < b; ++y) {
        const auto& [o2, l, sl] = byRod[y];
        const auto ml = cs[rows[l].contact].sides[sl].matrix();
        const double value = rows[l].kind == 1
                                 ? ck.dot(ml.col(3))
                                 : ck.dot(ml.col(2)) + rows[l].slide * ck.dot(ml.col(3));
        entries.emplace_back(k, l, value);
      }
    }
    a = b;
  }
  Eigen::SparseMatrix<double> M(activeRows, activeRows);
  M.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(M);
  work = 2.0 * static_cast<double>(entries.size()) *
         static_cast<double>(cs.front().sides.front().rows);
  if (lu.info() != Eigen::Success) return false;
  const auto factor = static_cast<double>(lu.nnzL() + lu.nnzU());
  work += 2.0 * factor * factor / static_cast<double>(activeRows);
  const Eigen::VectorXd dr = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !dr.allFinite()) return false;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SparseContact& c = cs[rows[k].contact];
    const double x = dr[static_cast<Eigen::Index>(k)];
    const Eigen::Vector2d delta =
        rows[k].kind == 1 ? Eigen::Vector2d(0.0, x) : Eigen::Vector2d(x, rows[k].slide * x);
    sparseApply(c, delta, vNew);
    rNew.segment<2>(2 * static_cast<Eigen::Index>(rows[k].contact)) += delta;
  }
  v = vNew;
  r = rNew;
  return true;
}

// Projected successive over-relaxation with exact local solves, and the active-set Newton
// step (sparseNewtonStep) between sweeps: tried after 10 sweeps and then whenever the sweeps
// since the last try cost at least as much as it did (its work: the entries of M and their
// LU, estimated as entries x 8 + rows^2 / 4 at worst; a sweep: contacts x 8 x coordinates per
// rod), so it at most doubles the work bound; kept only when it lowers the residual. Sweeps
// count toward the cap; steps do not. Returns the sweeps done.
int sparseGaussSeidel(const std::vector<SparseContact>& cs, int sweeps, double tolerance,
                      double omega, bool newton, double eps, double coordinatesPerRod,
                      Eigen::VectorXd& v, Eigen::VectorXd& r, double& residual) {
  int done = 0;
  residual = sparseResidual(cs, v, r);
  double previous = residual;
  const double sweepWork = 8.0 * static_cast<double>(cs.size()) * coordinatesPerRod;
  int nextNewton = 10;
  // The residual costs about one sweep: checked every 10 sweeps.
  for (; done < sweeps && residual > tolerance; ++done) {
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const auto k = 2 * static_cast<Eigen::Index>(i);
      const SparseContact& c = cs[i];
      const Eigen::Vector2d ri = r.segment<2>(k);
      const Eigen::Vector2d q = sparseVelocity(c, v) - c.W * ri;
      // q_n >= 0: the contact opens (localContactSolve's first case), the common one.
      Eigen::Vector2d rn = q[0] >= 0.0 ? Eigen::Vector2d::Zero() : localContactSolve(c.W, q, c.mu);
      if (omega != 1.0) {  // over-relaxed, back into the cone
        rn = ri + omega * (rn - ri);
        rn[0] = std::max(0.0, rn[0]);
        rn[1] = std::clamp(rn[1], -c.mu * rn[0], c.mu * rn[0]);
      }
      const Eigen::Vector2d d = rn - ri;
      if (d[0] == 0.0 && d[1] == 0.0) continue;
      sparseApply(c, d, v);
      r.segment<2>(k) = rn;
    }
    if (done % 10 != 9 && done + 1 != sweeps) continue;
    residual = sparseResidual(cs, v, r);
    if (residual > 2.0 * previous) omega = 1.0 + 0.5 * (omega - 1.0);  // diverging: relax less
    previous = residual;
    if (newton && residual > tolerance && done + 1 >= nextNewton) {
      Eigen::VectorXd vTry = v, rTry = r;
      double work = 0.0;
      if (sparseNewtonStep(cs, eps, vTry, rTry, work)) {
        const double after = sparseResidual(cs, vTry, rTry);
        if (after < residual) v = vTry, r = rTry, residual = previous = after;
      }
      nextNewton =
          done + 1 +
          std::max({10, (done + 1) / 4, static_cast<int>(std::ceil(10.0 * work / sweepWork))});
    }
  }
  return done;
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
    if (o.kind == Obstacle::Kind::Polygon)
      if (const std::string why = polygonProblem(o.points); !why.empty())
        throw std::invalid_argument(who + ": " + why);
  }
  if (!(options_.radius >= 0.0) || !(options_.margin > 0.0))
    throw std::invalid_argument("contact: radius must be >= 0 and margin > 0");
}

bool ConstraintContactHook::mayTouch(std::size_t a, std::size_t b) const {
  if (a < groups_.size() && b < groups_.size() && groups_[a] != groups_[b]) return false;
  const auto key = std::make_pair(std::min(a, b), std::max(a, b));
  return !std::binary_search(drawnOverlaps_.begin(), drawnOverlaps_.end(), key);
}

// The drawn exclusions (docs/DESIGN.md, 6), from the rods as they are at the first step.
void ConstraintContactHook::prepareExclusions(const World& world) {
  exclusionsReady_ = true;
  if (!options_.drawnExclusions) return;
  const std::vector<Rod>& rods = world.rods();
  std::vector<RodSamples> samples;
  samples.reserve(rods.size());
  for (const Rod& r : rods) samples.push_back(samplesOf(r.curve(), r.curve(), options_));
  // Rods overlapping as drawn: their chords come closer than two radii (or cross).
  if (options_.rodContact) {
    std::vector<BoundingBox> boxes;
    for (const RodSamples& rs : samples) {
      BoundingBox b = rs.box;
      b.min -= Vec2::Constant(options_.radius);
      b.max += Vec2::Constant(options_.radius);
      boxes.push_back(b);
    }
    for (const auto& [a, b] : overlappingPairs(boxes)) {
      if (a < groups_.size() && b < groups_.size() && groups_[a] != groups_[b]) continue;
      if (polylineDistance(samples[a], samples[b]) <= 2.0 * options_.radius)
        drawnOverlaps_.emplace_back(a, b);
    }
    std::sort(drawnOverlaps_.begin(), drawnOverlaps_.end());
  }
  // Parts inside an obstacle: each run of candidates deeper than 0 (minus the radius) that
  // reaches deeper than the margin, widened to the neighbouring candidates still within the
  // margin (where the rod leaves the obstacle's surface) and one more.
  const std::size_t no = obstacles_.size();
  inside_.assign(rods.size() * no, {});
  for (std::size_t i = 0; i < rods.size(); ++i) {
    const RodSamples& rs = samples[i];
    const std::size_t n = rs.s.size();
    for (std::size_t o = 0; o < no; ++o) {
      std::vector<double> g(n);
      for (std::size_t j = 0; j < n; ++j)
        g[j] = obstacleGap(obstacles_[o], rs.now[j], nullptr) - options_.radius;
      for (std::size_t j = 0; j < n;) {
        if (!(g[j] < 0.0)) {
          ++j;
          continue;
        }
        std::size_t k = j;
        double deepest = 0.0;
        while (k < n && g[k] < 0.0) deepest = std::min(deepest, g[k]), ++k;
        if (deepest < -options_.margin) {
          std::size_t lo = j, hi = k - 1;
          while (lo > 0 && g[lo - 1] < options_.margin) --lo;
          while (hi + 1 < n && g[hi + 1] < options_.margin) ++hi;
          lo = lo > 0 ? lo - 1 : 0;
          hi = std::min(hi + 1, n - 1);
          inside_[i * no + o].emplace_back(rs.s[lo], rs.s[hi]);
        }
        j = k;
      }
    }
  }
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

  // 2. Contact detection on the current shape and the shape after the constrained step:
  // per rod its candidates (now and next) and their box; obstacles skip far boxes; rod pairs
  // come from the broad phase over the boxes, filtered by group and the drawn exclusions.
  if (!exclusionsReady_) prepareExclusions(world);
  std::vector<Contact> contacts;
  const bool rodPairs = options_.rodContact || options_.selfContact;
  // An implicit midpoint step that meets a contact is redone with the semi-implicit scheme
  // (world.cpp, World::step): its detection stops at the first contact and it solves nothing.
  const bool detectOnly = !steps.empty() && steps.front().midpoint;
  if (!obstacles_.empty() || rodPairs) {
    std::vector<AngleBasisCurve> predicted;
    std::vector<RodSamples> samples;
    predicted.reserve(rods.size());
    samples.reserve(rods.size());
    const std::size_t no = obstacles_.size();
    for (std::size_t i = 0; i < rods.size(); ++i) {
      const Eigen::VectorXd qp = predictedCoordinates(rods[i], steps[i], v0, off[i], h);
      predicted.push_back(curveAt(rods[i], qp));
      samples.push_back(samplesOf(*curves[i], predicted.back(), options_));
      const std::vector<std::pair<double, double>>* inside =
          inside_.size() == rods.size() * no && no > 0 ? &inside_[i * no] : nullptr;
      detectObstacleContacts(i, *curves[i], samples.back(), obstacles_, inside, options_, contacts);
      if (detectOnly && !contacts.empty()) break;
    }
    if (options_.selfContact && !(detectOnly && !contacts.empty()))
      for (std::size_t a = 0; a < rods.size(); ++a) {
        detectRodContacts(a, a, samples[a], samples[a], *curves[a], options_, contacts);
        if (detectOnly && !contacts.empty()) break;
      }
    if (options_.rodContact && rods.size() > 1 && !(detectOnly && !contacts.empty())) {
      std::vector<BoundingBox> boxes;
      boxes.reserve(rods.size());
      const Vec2 pad = Vec2::Constant(options_.radius + options_.margin);
      for (const RodSamples& rs : samples) boxes.push_back({rs.box.min - pad, rs.box.max + pad});
      for (const auto& [a, b] : overlappingPairs(boxes)) {
        if (mayTouch(a, b))
          detectRodContacts(a, b, samples[a], samples[b], *curves[b], options_, contacts);
        if (detectOnly && !contacts.empty()) break;
      }
    }
  }
  st.contacts = static_cast<int>(contacts.size());
  for (const Contact& c : contacts) {
    steps[c.rod].touching = true;
    if (c.otherRod) steps[*c.otherRod].touching = true;
  }
  if (detectOnly && !contacts.empty()) return true;

  Eigen::VectorXd v = v0;
  std::vector<Remembered> remember;
  if (!contacts.empty()) {
    // 3. Islands: rods linked by contacts between them or by constraint rows; each island's
    // contacts are one problem (W is block-diagonal over islands).
    Islands isl(rods.size());
    for (const Contact& c : contacts)
      if (c.otherRod) isl.join(c.rod, *c.otherRod);
    for (const std::size_t k : kept)
      if (rows[k].rodB) isl.join(rows[k].rodA, *rows[k].rodB);
    std::vector<std::vector<std::size_t>> byIsland(rods.size());
    for (std::size_t k = 0; k < contacts.size(); ++k)
      byIsland[isl.find(contacts[k].rod)].push_back(k);
    std::vector<std::vector<std::size_t>> rodsOf(rods.size());  // per island, its moving rods
    for (std::size_t i = 0; i < rods.size(); ++i)
      if (off[i + 1] > off[i]) rodsOf[isl.find(i)].push_back(i);
    // The warm start: the force (impulse / h) of the previous solve at the same place.
    auto warm = [&](const Contact& c, double& rn, double& rt) {
      if (!options_.warmStart) return false;
      const long long other = c.otherRod ? static_cast<long long>(*c.otherRod) : -1 - c.obstacle;
      const auto lo =
          std::lower_bound(remembered_.begin(), remembered_.end(), c.rod,
                           [](const Remembered& m, std::size_t rod) { return m.rod < rod; });
      const double tol = 0.5 * std::max(1e-9, rods[c.rod].length() * 1e-3);
      double best = 1e300;
      for (auto it = lo; it != remembered_.end() && it->rod == c.rod; ++it)
        if (it->other == other && std::abs(it->s - c.s) < std::min(best, tol)) {
          best = std::abs(it->s - c.s);
          rn = it->rn * h;
          rt = it->rt * h;
        }
      return best < 1e300;
    };
    // dr/dq at every contact's abscissa (2 per rod-rod contact), one pass along each rod.
    std::vector<AngleBasisCurve::Jacobian> jacobians(2 * contacts.size());
    {
      std::vector<std::vector<std::pair<double, std::size_t>>> wanted(rods.size());
      for (std::size_t k = 0; k < contacts.size(); ++k) {
        wanted[contacts[k].rod].emplace_back(contacts[k].s, 2 * k);
        if (contacts[k].otherRod)
          wanted[*contacts[k].otherRod].emplace_back(contacts[k].otherS, 2 * k + 1);
      }
      std::vector<double> at;
      for (std::size_t i = 0; i < rods.size(); ++i) {
        if (wanted[i].empty()) continue;
        std::sort(wanted[i].begin(), wanted[i].end());
        at.clear();
        for (const auto& w : wanted[i]) at.push_back(w.first);
        std::vector<AngleBasisCurve::Jacobian> js = positionJacobians(*curves[i], at);
        for (std::size_t k = 0; k < js.size(); ++k)
          jacobians[wanted[i][k].second] = std::move(js[k]);
      }
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nv);  // sum over islands of A^-1 H_c^T r
    const Vec2 g = world.gravity();
    for (std::size_t root = 0; root < rods.size(); ++root) {
      const std::vector<std::size_t>& members = byIsland[root];
      if (members.empty()) continue;
      ++st.islands;
      // The island's rods and their free coordinates, in local columns.
      const std::vector<std::size_t>& islandRods = rodsOf[root];
      std::vector<Eigen::Index> loff(rods.size(), -1);
      Eigen::Index nl = 0;
      for (const std::size_t i : islandRods) loff[i] = nl, nl += off[i + 1] - off[i];
      const auto nc = static_cast<Eigen::Index>(members.size());
      // Large islands go to the matrix-free Gauss-Seidel (4'), which needs each contact's rows
      // over its one or two rods only: they are kept per contact and side (c.rod, then the
      // other rod) instead of in the dense H_c (2 contacts x coordinates: 280 MB at 300
      // strands, zeroed and filled every step).
      const bool matrixFree =
          nb == 0 &&
          nc > (islandRods.size() > 1 ? options_.solver.matrixFreeAbove : kDenseContacts);
      Eigen::MatrixXd Hc = matrixFree ? Eigen::MatrixXd() : Eigen::MatrixXd::Zero(2 * nc, nl);
      std::vector<std::array<Eigen::MatrixXd, 2>> compact(matrixFree ? static_cast<std::size_t>(nc)
                                                                     : 0);
      Eigen::VectorXd uShift(2 * nc), mu(nc), r0(2 * nc);
      bool anyWarm = false;
      for (Eigen::Index ci = 0; ci < nc; ++ci) {
        const std::size_t ck = members[static_cast<std::size_t>(ci)];
        const Contact& c = contacts[ck];
        const AngleBasisCurve::Jacobian& J = jacobians[2 * ck];
        const Vec2 tangent = -perp(c.normal);
        const Eigen::RowVectorXd jn = c.normal.transpose() * J;
        const Eigen::RowVectorXd jt = tangent.transpose() * J;
        // A rod without free coordinates (fully driven) has no columns: its rows only shift.
        auto scatter = [&](const Eigen::RowVectorXd& grad, std::size_t rod, Eigen::Index row) {
          if (loff[rod] < 0) return grad.dot(steps[rod].prescribedVelocityNext);
          if (!matrixFree) return scatterRow(grad, steps[rod], loff[rod], Hc.row(row));
          Eigen::MatrixXd& m = compact[static_cast<std::size_t>(ci)][rod == c.rod ? 0 : 1];
          if (m.size() == 0) m = Eigen::MatrixXd::Zero(2, off[rod + 1] - off[rod]);
          return scatterRow(grad, steps[rod], 0, m.row(row - 2 * ci));
        };
        uShift[2 * ci] = scatter(jn, c.rod, 2 * ci);
        uShift[2 * ci + 1] = scatter(jt, c.rod, 2 * ci + 1);
        double approach = jn.dot(rods[c.rod].velocities());  // u_n at the start of the step
        if (c.otherRod) {  // relative velocity: minus the other rod's point velocity
          const AngleBasisCurve::Jacobian& JB = jacobians[2 * ck + 1];
          const Eigen::RowVectorXd bn = -(c.normal.transpose() * JB);
          const Eigen::RowVectorXd bt = -(tangent.transpose() * JB);
          uShift[2 * ci] += scatter(bn, *c.otherRod, 2 * ci);
          uShift[2 * ci + 1] += scatter(bt, *c.otherRod, 2 * ci + 1);
          approach += bn.dot(rods[*c.otherRod].velocities());
        }
        // u_n + g/h >= 0: an open gap may close within the step; a penetration is pushed out
        // by a fraction of it per step. Newton's impact law for a contact that closes within
        // the step at more than twice gravity's velocity gain per step (a resting contact
        // does not chatter): u_n >= -e u_n(start).
        // The push-out of a penetration is at most kMaxPushOut: as g/h it would grow without
        // bound as the driver halves h (a rod held in an obstacle by a clamp), and every
        // retry would fail the velocity-change test again.
        double shift = c.gap >= 0.0
                           ? c.gap / h
                           : std::max(options_.penetrationCorrection * c.gap / h, -kMaxPushOut);
        if (options_.restitution > 0.0 && approach < -2.0 * g.norm() * h &&
            c.gap + h * approach < 0.0)
          shift = options_.restitution * approach;
        uShift[2 * ci] += shift;
        mu[ci] = c.friction;
        double rn = 0.0, rt = 0.0;
        if (warm(c, rn, rt)) anyWarm = true, ++st.warmStarted;
        r0[2 * ci] = rn;
        r0[2 * ci + 1] = rt;
      }
      Eigen::VectorXd v0l(nl);
      for (const std::size_t i : islandRods)
        v0l.segment(loff[i], off[i + 1] - off[i]) = v0.segment(off[i], off[i + 1] - off[i]);
      ContactSolution sol;
      Eigen::VectorXd xl;  // A^-1 H_c^T r over the island's coordinates
      if (matrixFree) {
        // 4'. A large island: the matrix-free projected Gauss-Seidel (sparseGaussSeidel).
        std::vector<SparseContact> sparse(static_cast<std::size_t>(nc));
        auto sidesOf = [&](const Contact& c) {
          std::vector<std::size_t> out;
          for (const std::optional<std::size_t> rod :
               {std::optional<std::size_t>(c.rod), c.otherRod})
            if (rod && loff[*rod] >= 0 && !(rod == c.otherRod && *rod == c.rod))
              out.push_back(*rod);
          return out;
        };
        Eigen::Index arenaSize = 0;
        for (Eigen::Index ci = 0; ci < nc; ++ci)
          for (const std::size_t rod : sidesOf(contacts[members[static_cast<std::size_t>(ci)]]))
            arenaSize += 4 * (off[rod + 1] - off[rod]);
        std::vector<double> arena(static_cast<std::size_t>(arenaSize));
        double wMax = 0.0;
        Eigen::Index used = 0;
        for (Eigen::Index ci = 0; ci < nc; ++ci) {
          const Contact& c = contacts[members[static_cast<std::size_t>(ci)]];
          SparseContact& sc = sparse[static_cast<std::size_t>(ci)];
          for (const std::size_t rod : sidesOf(c)) {
            const Eigen::Index nf = off[rod + 1] - off[rod];
            SparseContact::Side& side = sc.sides[static_cast<std::size_t>(sc.sideCount++)];
            side.offset = loff[rod];
            side.rows = nf;
            side.m = arena.data() + used;
            Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 4>> m(arena.data() + used, nf, 4);
            used += 4 * nf;
            m.leftCols<2>() =
                compact[static_cast<std::size_t>(ci)][rod == c.rod ? 0 : 1].transpose();
            m.rightCols<2>() = steps[rod].factor.solve(m.leftCols<2>());
            sc.W += m.leftCols<2>().transpose() * m.rightCols<2>();
          }
          sc.W = 0.5 * (sc.W + sc.W.transpose()).eval();
          sc.shift = uShift.segment<2>(2 * ci);
          sc.mu = mu[ci];
          wMax = std::max({wMax, sc.W(0, 0), sc.W(1, 1)});
        }
        Eigen::VectorXd r = Eigen::VectorXd::Zero(2 * nc);
        Eigen::VectorXd vl = v0l;
        for (Eigen::Index ci = 0; ci < nc; ++ci) {
          SparseContact& sc = sparse[static_cast<std::size_t>(ci)];
          if (options_.compliance > 0.0)
            sc.W.diagonal().array() += options_.compliance * (wMax > 0.0 ? wMax : 1.0);
          if (!anyWarm) continue;
          const double rn = std::max(0.0, r0[2 * ci]);
          const Eigen::Vector2d w(rn, std::clamp(r0[2 * ci + 1], -sc.mu * rn, sc.mu * rn));
          if (!w.allFinite()) continue;
          r.segment<2>(2 * ci) = w;
          sparseApply(sc, w, vl);
        }
        // Work bound as for the dense fallback: sweeps x contacts x (2 x coordinates per rod).
        const double perSweep = static_cast<double>(nc) * 4.0 * static_cast<double>(nl) /
                                static_cast<double>(std::max<std::size_t>(1, islandRods.size()));
        const int sweeps = static_cast<int>(
            std::min<double>(options_.solver.maxGaussSeidelSweeps,
                             std::max(20.0, options_.solver.maxGaussSeidelWork / perSweep)));
        double residual = 0.0;
        sol.gaussSeidelSweeps = sparseGaussSeidel(
            sparse, sweeps, options_.solver.gaussSeidelTolerance, options_.solver.overRelaxation,
            options_.solver.activeSetNewton, options_.compliance * (wMax > 0.0 ? wMax : 1.0),
            static_cast<double>(nl) /
                static_cast<double>(std::max<std::size_t>(1, islandRods.size())),
            vl, r, residual);
        sol.solver = ContactSolver::GaussSeidel;
        sol.impulses = r;
        sol.residual = residual;
        sol.converged = residual <= options_.solver.gaussSeidelTolerance;
        xl = vl - v0l;
      } else {
        Eigen::MatrixXd AinvHt(nl, 2 * nc);
        for (const std::size_t i : islandRods) {
          const Eigen::Index nf = off[i + 1] - off[i];
          AinvHt.middleRows(loff[i], nf) =
              steps[i].factor.solve(Hc.middleCols(loff[i], nf).transpose());
        }
        Eigen::MatrixXd PHt = AinvHt;
        if (nb > 0) {
          Eigen::MatrixXd Gl(nb, nl), Yl(nl, nb);
          for (const std::size_t i : islandRods) {
            const Eigen::Index nf = off[i + 1] - off[i];
            Gl.middleCols(loff[i], nf) = G.middleCols(off[i], nf);
            Yl.middleRows(loff[i], nf) = Y.middleRows(off[i], nf);
          }
          PHt -= Yl * Sfactor.solve(Gl * AinvHt);
        }
        Eigen::MatrixXd W = Hc * PHt;
        W = 0.5 * (W + W.transpose()).eval();
        // Redundant contacts (a rod lying flat, several candidates at a ball's bottom) make W
        // singular and the impulses non-unique; a tiny compliance makes them unique and keeps
        // the Newton Jacobian invertible. It changes u by compliance * r: ~1e-9 of the
        // velocities.
        const double wMax = W.size() ? W.diagonal().maxCoeff() : 0.0;
        if (options_.compliance > 0.0)
          W.diagonal().array() += options_.compliance * (wMax > 0.0 ? wMax : 1.0);
        const Eigen::VectorXd uFree = Hc * v0l + uShift;
        // 4. Exact Coulomb friction.
        sol = solveFrictionalContact(W, uFree, mu, options_.solver, anyWarm ? &r0 : nullptr);
        if (sol.impulses.allFinite()) xl = AinvHt * sol.impulses;
      }
      st.iterations += sol.newtonIterations + sol.gaussSeidelSweeps;
      st.residual = std::max(st.residual, std::isfinite(sol.residual) ? sol.residual : 1e300);
      st.fellBack = st.fellBack || sol.fellBack;
      if (st.solver != ContactSolver::GaussSeidel) st.solver = sol.solver;
      st.converged = st.converged && sol.converged;
      const bool finite = sol.impulses.allFinite() && std::isfinite(sol.residual) && xl.allFinite();
      if (!finite || (!sol.converged && options_.maxAcceptedResidual > 0.0 &&
                      sol.residual > options_.maxAcceptedResidual)) {
        if (why) {
          std::ostringstream os;
          os << "the contact solve of " << nc << " contact" << (nc == 1 ? "" : "s") << " on rod";
          os << (islandRods.size() == 1 ? " " : "s ");
          for (std::size_t k = 0; k < islandRods.size() && k < 6; ++k)
            os << (k ? ", '" : "'") << rods[islandRods[k]].name() << "'";
          if (islandRods.size() > 6) os << " and " << islandRods.size() - 6 << " more";
          if (!finite) {
            os << " produced non-finite impulses";
          } else {
            os << " did not converge: residual " << sol.residual << " m/s after "
               << sol.newtonIterations << " Newton iterations and " << sol.gaussSeidelSweeps
               << " Gauss-Seidel sweeps";
          }
          *why = os.str();
        }
        ++stats_.rejected;
        if (external_) ++external_->rejected;
        return false;
      }
      for (const std::size_t i : islandRods)
        x.segment(off[i], off[i + 1] - off[i]) += xl.segment(loff[i], off[i + 1] - off[i]);
      for (Eigen::Index ci = 0; ci < nc; ++ci) {
        const Contact& c = contacts[members[static_cast<std::size_t>(ci)]];
        const long long other = c.otherRod ? static_cast<long long>(*c.otherRod) : -1 - c.obstacle;
        remember.push_back(
            {c.rod, other, c.s, sol.impulses[2 * ci] / h, sol.impulses[2 * ci + 1] / h});
      }
    }
    v = v0 + x;
    if (nb > 0) v -= Y * Sfactor.solve(G * x);
  }
  if (!v.allFinite()) {
    if (why) *why = "the constrained velocities are not finite";
    ++stats_.rejected;
    if (external_) ++external_->rejected;
    return false;
  }
  std::sort(remember.begin(), remember.end(),
            [](const Remembered& a, const Remembered& b) { return a.rod < b.rod; });
  remembered_ = std::move(remember);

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

std::vector<AngleBasisCurve::Jacobian> positionJacobians(const AngleBasisCurve& curve,
                                                         const std::vector<double>& s) {
  for (std::size_t k = 1; k < s.size(); ++k)
    if (!(s[k] >= s[k - 1])) throw std::invalid_argument("positionJacobians: s must ascend");
  std::vector<AngleBasisCurve::Jacobian> out;
  out.reserve(s.size());
  if (curve.model() == CurveModel::Polyline) {  // F_j are Dirac masses: nothing to carry
    for (const double x : s) out.push_back(curve.positionJacobian(x));
    return out;
  }
  const std::size_t m = curve.coordinateCount();
  const auto mi = static_cast<Eigen::Index>(m);
  const bool arcs = curve.model() == CurveModel::Arcs;
  const Vec2 r0 = curve.origin();
  const std::vector<double>& nodes = curve.nodeAbscissae();
  // P_j = int_0^x F_j and Q_j = int_0^x (r(s') - r0) F_j, carried along x. Per element, F_e
  // = 1 (arcs) or the hats F_e = 1 - u/l, F_{e+1} = u/l (curvature linear in u).
  std::vector<double> P(m, 0.0);
  std::vector<Vec2> Q(m, Vec2(0.0, 0.0));
  // 6 Gauss-Legendre points per piece turning at most 0.5 rad: the error of the n-point rule
  // on an integrand turning by tau is ~ (n!)^4 / ((2n+1) ((2n)!)^3) tau^(2n), 1e-17 here.
  constexpr double kMaxTurn = 0.5;
  const detail::GaussRule& rule = detail::gaussRule(6);
  std::size_t e = 0;
  double x = 0.0;                                             // the abscissa the integrals are at
  auto integrate = [&](std::size_t el, double a, double b) {  // [a, b] inside element el
    const ClothoidElement& ce = curve.element(el);
    const double ua = a - nodes[el], ub = b - nodes[el];
    const double turn = std::abs(ce.curvature) * (ub - ua) +
                        0.5 * std::abs(ce.curvatureSlope) * (ub * ub - ua * ua);
    const int pieces = std::clamp(static_cast<int>(std::ceil(turn / kMaxTurn)), 1, 4096);
    const double h = (ub - ua) / pieces;
    for (int p = 0; p < pieces; ++p)
      for (int g = 0; g < rule.points; ++g) {
        const double u = ua + (p + rule.nodes[static_cast<std::size_t>(g)]) * h;
        const double w = rule.weights[static_cast<std::size_t>(g)] * h;
        const Vec2 d = (ce.position(u) - r0) * w;
        if (arcs) {
          P[el] += w;
          Q[el] += d;
        } else {
          const double f = ce.length > 0.0 ? u / ce.length : 0.0;
          P[el] += (1.0 - f) * w;
          Q[el] += (1.0 - f) * d;
          P[el + 1] += f * w;
          Q[el + 1] += f * d;
        }
      }
  };
  const double L = curve.length();
  for (const double target : s) {
    const double sc = std::clamp(target, 0.0, L);
    while (x < sc) {
      // The element of x (nodes[e] <= x < nodes[e + 1]; the last one ends at L >= sc > x).
      while (e + 1 < curve.elementCount() && nodes[e + 1] <= x) ++e;
      const double b = std::min(sc, nodes[e + 1]);
      integrate(e, x, b);
      x = b;
    }
    const Vec2 r = curve.position(target);
    AngleBasisCurve::Jacobian jac = AngleBasisCurve::Jacobian::Zero(2, mi + 3);
    for (std::size_t j = 0; j < m; ++j)
      jac.col(static_cast<Eigen::Index>(j)) = perp(Vec2((r - r0) * P[j] - Q[j]));
    jac.col(mi) = perp(Vec2(r - r0));
    jac(0, mi + 1) = 1.0;
    jac(1, mi + 2) = 1.0;
    out.push_back(std::move(jac));
  }
  return out;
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
