// The rod: mass matrix, generalized forces and energies of the angle-basis rod
// (docs/DESIGN.md, Rod dynamics; Bertails-Descoubes 2012, section 3.1, eqs. 12-17).
#include "superclothoid/physics/rod.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "quadrature.h"

namespace sc::physics {
using namespace sc::geometry;

CurveModel toCurveModel(RodModel model) {
  switch (model) {
    case RodModel::SuperClothoid: return CurveModel::Clothoid;
    case RodModel::SuperCircle: return CurveModel::Arcs;
    case RodModel::RigidChain: return CurveModel::Polyline;
  }
  return CurveModel::Clothoid;
}

RodModel toRodModel(CurveModel model) {
  switch (model) {
    case CurveModel::Clothoid: return RodModel::SuperClothoid;
    case CurveModel::Arcs: return RodModel::SuperCircle;
    case CurveModel::Polyline: return RodModel::RigidChain;
  }
  return RodModel::SuperClothoid;
}

std::string_view rodModelName(RodModel model) {
  switch (model) {
    case RodModel::SuperClothoid: return "super-clothoid";
    case RodModel::SuperCircle: return "super-circle";
    case RodModel::RigidChain: return "rigid-chain";
  }
  return "super-clothoid";
}

std::optional<RodModel> parseRodModel(std::string_view name) {
  const auto curveModel = parseCurveModel(name);
  if (!curveModel) return std::nullopt;
  return toRodModel(*curveModel);
}

Eigen::MatrixXd stiffnessT(RodModel model, const std::vector<double>& l) {
  const std::size_t n = l.size();
  const std::size_t m = sc::geometry::coordinateCount(toCurveModel(model), n);
  Eigen::MatrixXd T =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  switch (model) {
    case RodModel::SuperClothoid:
      // int F_i F_j of hat functions: tridiagonal (l_{j-1} + l_j)/3, l_j/6.
      for (std::size_t j = 0; j <= n; ++j) {
        const double left = j > 0 ? l[j - 1] : 0.0;
        const double right = j < n ? l[j] : 0.0;
        T(j, j) = (left + right) / 3.0;
        if (j < n) T(j, j + 1) = T(j + 1, j) = l[j] / 6.0;
      }
      break;
    case RodModel::SuperCircle:
      for (std::size_t e = 0; e < n; ++e) T(e, e) = l[e];
      break;
    case RodModel::RigidChain:
      // Joint j sits between segments j and j+1: a spring 1 / l_bar_j.
      for (std::size_t j = 0; j < m; ++j) T(j, j) = 1.0 / (0.5 * (l[j] + l[j + 1]));
      break;
  }
  return T;
}

std::string Material::validate() const {
  if (!(bendingStiffness > 0.0) || !std::isfinite(bendingStiffness)) return "EI must be > 0";
  if (!(massPerLength > 0.0) || !std::isfinite(massPerLength)) return "rhoS must be > 0";
  if (!(internalDamping >= 0.0) || !(airDrag >= 0.0) || !(angleDamping >= 0.0) ||
      !std::isfinite(internalDamping + airDrag + angleDamping))
    return "damping coefficients must be >= 0";
  return "";
}

Rod::Rod(std::string name, RodModel model, const AngleBasisCurve& shape, const Material& material,
         const LeftEnd& leftEnd, const QuadratureRule& rule)
    : name_(std::move(name)),
      model_(model),
      material_(material),
      leftEnd_(leftEnd),
      rule_(rule),
      lengths_(shape.lengths()),
      nodes_(shape.nodeAbscissae()) {
  if (shape.model() != toCurveModel(model))
    throw std::invalid_argument("rod '" + name_ +
                                "': the curve model does not match the rod model");
  if (const std::string why = material.validate(); !why.empty())
    throw std::invalid_argument("rod '" + name_ + "': " + why);
  setQuadratureRule(rule);
  m_ = shape.coordinateCount();
  q_ = shape.generalizedCoordinates();
  initialBase_ = q_.tail(3);
  v_ = Eigen::VectorXd::Zero(q_.size());
  rest_ = q_.head(static_cast<Eigen::Index>(m_));
  for (std::size_t i = m_; i < m_ + 3; ++i)
    if (endMode(i) == EndMode::Driven) q_[static_cast<Eigen::Index>(i)] = prescribedValue(i, 0.0);
  for (std::size_t i = m_; i < m_ + 3; ++i)
    if (endMode(i) == EndMode::Driven)
      v_[static_cast<Eigen::Index>(i)] = prescribedVelocity(i, 0.0);
  rebuildStiffness();
  for (std::size_t i = 0; i < size(); ++i)
    if (!isPrescribed(i)) free_.push_back(static_cast<int>(i));
}

void Rod::setQuadratureRule(const QuadratureRule& rule) {
  if (rule.points < 1 || rule.points > detail::kMaxGaussPoints || !(rule.maxTurnPerCell > 0.0))
    throw std::invalid_argument("quadrature rule needs 1..16 points and maxTurnPerCell > 0");
  rule_ = rule;
}

void Rod::rebuildStiffness() {
  const auto n = static_cast<Eigen::Index>(size());
  stiffness_ = Eigen::MatrixXd::Zero(n, n);
  const auto m = static_cast<Eigen::Index>(m_);
  stiffness_.topLeftCorner(m, m) = material_.bendingStiffness * stiffnessT(model_, lengths_);
  if (hasRootSpring()) stiffness_(m, m) = rootStiffness();
}

void Rod::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  if (q.size() != q_.size() || v.size() != v_.size())
    throw std::invalid_argument("rod '" + name_ + "': state vector of the wrong size");
  q_ = q;
  v_ = v;
  invalidate();
}

void Rod::setRestCoordinates(const Eigen::VectorXd& rest) {
  if (rest.size() != static_cast<Eigen::Index>(m_))
    throw std::invalid_argument("rod '" + name_ + "': rest coordinates of the wrong size");
  rest_ = rest;
}

EndMode Rod::endMode(std::size_t i) const {
  if (i == angleIndex()) return leftEnd_.angle.mode;
  if (i == xIndex()) return leftEnd_.x.mode;
  if (i == yIndex()) return leftEnd_.y.mode;
  return EndMode::Free;
}

bool Rod::hasRootSpring() const {
  return model_ == RodModel::RigidChain && leftEnd_.angle.mode != EndMode::Free;
}

double Rod::rootStiffness() const {
  return hasRootSpring() ? material_.bendingStiffness / (0.5 * lengths_.front()) : 0.0;
}

bool Rod::isPrescribed(std::size_t i) const {
  if (i < m_) return false;
  if (i == angleIndex() && hasRootSpring()) return false;
  return endMode(i) != EndMode::Free;
}

double Rod::prescribedValue(std::size_t i, double t) const {
  const EndCoordinate* end = i == angleIndex() ? &leftEnd_.angle
                             : i == xIndex()   ? &leftEnd_.x
                                               : &leftEnd_.y;
  if (end->mode == EndMode::Driven) return end->motion.value(t);
  return initialBase_[static_cast<Eigen::Index>(i - m_)];
}

double Rod::prescribedVelocity(std::size_t i, double t) const {
  const EndCoordinate* end = i == angleIndex() ? &leftEnd_.angle
                             : i == xIndex()   ? &leftEnd_.x
                                               : &leftEnd_.y;
  if (end->mode == EndMode::Driven) return end->motion.velocity(t);
  return 0.0;
}

Eigen::VectorXd Rod::elasticForce(double t) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(q_.size());
  const auto m = static_cast<Eigen::Index>(m_);
  d.head(m) = q_.head(m) - rest_;
  if (hasRootSpring()) d[m] = q_[m] - prescribedValue(angleIndex(), t);
  return -(stiffness_ * d);
}

double Rod::elasticEnergy(double t) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(q_.size());
  const auto m = static_cast<Eigen::Index>(m_);
  d.head(m) = q_.head(m) - rest_;
  if (hasRootSpring()) d[m] = q_[m] - prescribedValue(angleIndex(), t);
  return 0.5 * d.dot(stiffness_ * d);
}

const AngleBasisCurve& Rod::curve() const {
  if (!curveValid_) {
    const auto m = static_cast<Eigen::Index>(m_);
    std::vector<double> c(q_.data(), q_.data() + m);
    curve_ = AngleBasisCurve(toCurveModel(model_), Vec2(q_[m + 1], q_[m + 2]), q_[m], lengths_,
                             std::move(c));
    curveValid_ = true;
  }
  return curve_;
}

Vec2 Rod::centerOfMass() const {
  const AngleBasisCurve& c = curve();
  const detail::GaussRule& rule = detail::gaussRule(detail::kMaxGaussPoints);
  Vec2 sum(0, 0);
  for (std::size_t e = 0; e < lengths_.size(); ++e) {
    const ClothoidElement& el = c.element(e);
    for (int g = 0; g < rule.points; ++g)
      sum += rule.weights[g] * el.length * el.position(rule.nodes[g] * el.length);
  }
  return sum / length();
}

double Rod::kineticEnergy() const { return motionEnergy(Vec2(0.0, 0.0)).kinetic; }

double Rod::gravityEnergy(const Vec2& gravity) const { return motionEnergy(gravity).gravity; }

// The positions and point velocities r'(s) = r0' + int_0^s thetadot n at the Gauss points of
// evaluate's cells, by the same spectral partial integrals, without the Jacobian columns.
MotionEnergy Rod::motionEnergy(const Vec2& gravity, const Eigen::VectorXd* otherVelocity) const {
  const detail::GaussRule& rule = detail::gaussRule(rule_.points);
  const int P = rule.points;
  const std::size_t N = lengths_.size();
  const auto m = static_cast<Eigen::Index>(m_);
  const double rhoS = material_.massPerLength;
  const bool other = otherVelocity != nullptr && otherVelocity->size() == q_.size();
  const Eigen::VectorXd& u = other ? *otherVelocity : v_;
  // Element polynomials theta(u) = th + k u + a u^2 / 2 (evaluate), the same for thetadot.
  auto slopeOf = [&](const Eigen::VectorXd& x, std::size_t e, double& k, double& a) {
    const auto ei = static_cast<Eigen::Index>(e);
    switch (model_) {
      case RodModel::SuperClothoid:
        k = x[ei];
        a = (x[ei + 1] - k) / lengths_[e];
        break;
      case RodModel::SuperCircle:
        k = x[ei];
        a = 0.0;
        break;
      case RodModel::RigidChain: k = a = 0.0; break;
    }
  };
  thread_local std::vector<double> thetaDot, otherThetaDot;
  thread_local std::vector<Vec2> tangent, normal;
  thetaDot.resize(static_cast<std::size_t>(P));
  otherThetaDot.resize(static_cast<std::size_t>(P));
  tangent.resize(static_cast<std::size_t>(P));
  normal.resize(static_cast<std::size_t>(P));
  const Vec2 r0(q_[m + 1], q_[m + 2]);
  double theta0 = q_[m], thetaDot0 = v_[m], otherThetaDot0 = u[m];
  Vec2 rho(0, 0), rdot(v_[m + 1], v_[m + 2]), udot(u[m + 1], u[m + 2]);  // at the cell start
  Vec2 rhoSum(0, 0);                                                     // int rho ds
  MotionEnergy out;
  out.gravity = -rhoS * length() * gravity.dot(r0);
  double kinetic = 0.0, otherKinetic = 0.0;
  for (std::size_t e = 0; e < N; ++e) {
    const double l = lengths_[e];
    if (model_ == RodModel::RigidChain && e > 0) {
      theta0 += q_[static_cast<Eigen::Index>(e - 1)];
      thetaDot0 += v_[static_cast<Eigen::Index>(e - 1)];
      otherThetaDot0 += u[static_cast<Eigen::Index>(e - 1)];
    }
    double k = 0, a = 0, kd = 0, ad = 0, ku = 0, au = 0;
    slopeOf(q_, e, k, a);
    slopeOf(v_, e, kd, ad);
    if (other) slopeOf(u, e, ku, au);
    const double turn = std::abs(k) * l + 0.5 * std::abs(a) * l * l;
    const int cells = std::clamp(static_cast<int>(std::ceil(turn / rule_.maxTurnPerCell)), 1, 256);
    const double hc = l / cells;
    for (int c = 0; c < cells; ++c) {
      for (int g = 0; g < P; ++g) {
        const double s = (c + rule.nodes[g]) * hc;
        const double th = theta0 + s * (k + 0.5 * a * s);
        thetaDot[g] = thetaDot0 + s * (kd + 0.5 * ad * s);
        if (other) otherThetaDot[g] = otherThetaDot0 + s * (ku + 0.5 * au * s);
        tangent[g] = Vec2(std::cos(th), std::sin(th));
        normal[g] = Vec2(-tangent[g].y(), tangent[g].x());
      }
      Vec2 rhoEnd = rho, rdotEnd = rdot, udotEnd = udot;
      for (int g = 0; g < P; ++g) {
        Vec2 pr(0, 0), pv(0, 0), pu(0, 0);
        for (int kk = 0; kk < P; ++kk) {
          const double p = rule.partial(g, kk);
          pr += p * tangent[kk];
          pv += (p * thetaDot[kk]) * normal[kk];
          if (other) pu += (p * otherThetaDot[kk]) * normal[kk];
        }
        const double wg = hc * rule.weights[g];
        const Vec2 rhoG = rho + hc * pr, rdotG = rdot + hc * pv;
        kinetic += wg * rdotG.squaredNorm();
        out.gravity -= rhoS * wg * gravity.dot(rhoG);
        rhoSum += wg * rhoG;
        rhoEnd += wg * tangent[g];
        rdotEnd += (wg * thetaDot[g]) * normal[g];
        if (other) {
          otherKinetic += wg * (udot + hc * pu).squaredNorm();
          udotEnd += (wg * otherThetaDot[g]) * normal[g];
        }
      }
      rho = rhoEnd;
      rdot = rdotEnd;
      udot = udotEnd;
    }
    theta0 += l * (k + 0.5 * a * l);
    thetaDot0 += l * (kd + 0.5 * ad * l);
    otherThetaDot0 += l * (ku + 0.5 * au * l);
  }
  out.kinetic = 0.5 * rhoS * kinetic;
  out.otherKinetic = other ? 0.5 * rhoS * otherKinetic : 0.0;
  out.centroid = r0 + rhoSum / length();
  return out;
}

RodDynamics Rod::evaluate(const Vec2& gravity, double t) const {
  RodDynamics out;
  evaluate(gravity, Vec2(0.0, 0.0), {}, t, out);
  return out;
}

namespace {

// Per-step scratch, reused between calls on one thread.
struct Scratch {
  Eigen::MatrixXd rows;   // 2 Q x n: sqrt(rhoS w) J at every quadrature point
  Eigen::VectorXd rhs;    // 2 Q: sqrt(rhoS w) (g - a_v) + w_dist sqrt(w / rhoS)
  std::vector<double> G;  // G_j at the current element start (final values when finished)
  std::vector<Vec2> B;    // int_0^s rho F_j at the current cell start
  std::vector<double> theta, thetaDot;
  std::vector<Vec2> tangent, rho, av;
  std::vector<Vec2> rhoPhiA, rhoPhiB;
  std::vector<Eigen::Index> colStart;  // first row where column j may be nonzero
};

}  // namespace

// M = rhoS int J^T J, f = int J^T (rhoS g - rhoS a_v + w) + sum J(s_k)^T P_k.
// J_j(s) = R (rho(s) G_j(s) - B_j(s)) with rho = r - r0 and B_j(s) = int_0^s rho F_j: the
// integration by parts of int_0^s n G_j (docs/DESIGN.md, The angle-basis curve) written with
// running integrals, so one walk over the quadrature points gives every column.
void Rod::evaluate(const Vec2& gravity, const Vec2& distributedLoad,
                   const std::vector<PointLoad>& pointLoads, double t, RodDynamics& out) const {
  thread_local Scratch sc;
  const detail::GaussRule& rule = detail::gaussRule(rule_.points);
  const int P = rule.points;
  const std::size_t N = lengths_.size();
  const auto m = static_cast<Eigen::Index>(m_);
  const auto n = m + 3;
  const double rhoS = material_.massPerLength;

  // Element polynomials theta(u) = th + k u + a u^2 / 2, and the same for thetadot.
  auto slopeOf = [&](const Eigen::VectorXd& x, std::size_t e, double& k, double& a) {
    switch (model_) {
      case RodModel::SuperClothoid:
        k = x[static_cast<Eigen::Index>(e)];
        a = (x[static_cast<Eigen::Index>(e + 1)] - k) / lengths_[e];
        break;
      case RodModel::SuperCircle:
        k = x[static_cast<Eigen::Index>(e)];
        a = 0.0;
        break;
      case RodModel::RigidChain: k = a = 0.0; break;
    }
  };

  // Cells: split an element where the tangent turns by more than maxTurnPerCell.
  std::size_t cellCount = 0;
  thread_local std::vector<int> pieces;
  pieces.resize(N);
  for (std::size_t e = 0; e < N; ++e) {
    double k = 0, a = 0;
    slopeOf(q_, e, k, a);
    const double l = lengths_[e];
    const double turn = std::abs(k) * l + 0.5 * std::abs(a) * l * l;
    pieces[e] = std::clamp(static_cast<int>(std::ceil(turn / rule_.maxTurnPerCell)), 1, 256);
    cellCount += static_cast<std::size_t>(pieces[e]);
  }
  const auto rowCount = static_cast<Eigen::Index>(2 * P * cellCount);
  if (sc.rows.rows() != rowCount || sc.rows.cols() != n) sc.rows.resize(rowCount, n);
  // Column j is zero above the first row of the element where coordinate j starts; those
  // rows are never written nor read (the products below start at colStart).
  sc.colStart.assign(static_cast<std::size_t>(n), 0);
  sc.rhs.resize(rowCount);
  sc.G.assign(m_, 0.0);
  sc.B.assign(m_, Vec2(0, 0));
  sc.theta.resize(P);
  sc.thetaDot.resize(P);
  sc.tangent.resize(P);
  sc.rho.resize(P);
  sc.av.resize(P);
  sc.rhoPhiA.resize(P);
  sc.rhoPhiB.resize(P);

  const Vec2 r0(q_[m + 1], q_[m + 2]);
  double thetaStart = q_[m];
  double thetaDotStart = v_[m];
  Vec2 rhoCell(0, 0);  // rho at the current cell start
  Vec2 avCell(0, 0);   // a_v at the current cell start
  double gravityEnergy = -rhoS * length() * gravity.dot(r0);
  Eigen::Index row = 0;

  for (std::size_t e = 0; e < N; ++e) {
    const double l = lengths_[e];
    if (model_ == RodModel::RigidChain && e > 0) {
      // Joint e-1 at node e: G jumps to 1, B_j = rho(s_e) (a Dirac F_j).
      thetaStart += q_[static_cast<Eigen::Index>(e - 1)];
      thetaDotStart += v_[static_cast<Eigen::Index>(e - 1)];
      sc.G[e - 1] = 1.0;
      sc.B[e - 1] = rhoCell;
    }
    double k = 0, a = 0, kd = 0, ad = 0;
    slopeOf(q_, e, k, a);
    slopeOf(v_, e, kd, ad);
    // Coordinates carried by this element (F_j = alpha + beta u): A falls, B rises.
    int ja = -1, jb = -1;
    if (model_ == RodModel::SuperClothoid) {
      ja = static_cast<int>(e);
      jb = static_cast<int>(e + 1);
    } else if (model_ == RodModel::SuperCircle) {
      ja = static_cast<int>(e);
    }
    // Started coordinates: columns 0 .. started-1 may be nonzero on this element.
    const std::size_t started = model_ == RodModel::SuperClothoid ? e + 2
                                : model_ == RodModel::SuperCircle ? e + 1
                                                                  : e;
    // The coordinate that starts on this element: its rows begin here.
    const std::size_t newest = model_ == RodModel::SuperClothoid ? e + 1
                               : model_ == RodModel::SuperCircle ? e
                                                                 : e - 1;
    if (started > 0 && newest < m_ && (model_ != RodModel::SuperClothoid || e > 0))
      sc.colStart[newest] = row;
    const double gaStart = ja >= 0 ? sc.G[ja] : 0.0;
    const double gbStart = jb >= 0 ? sc.G[jb] : 0.0;
    const int cells = pieces[e];
    const double hc = l / cells;
    for (int c = 0; c < cells; ++c) {
      const double ua = c * hc;
      for (int g = 0; g < P; ++g) {
        const double u = ua + hc * rule.nodes[g];
        sc.theta[g] = thetaStart + u * (k + 0.5 * a * u);
        sc.thetaDot[g] = thetaDotStart + u * (kd + 0.5 * ad * u);
        sc.tangent[g] = Vec2(std::cos(sc.theta[g]), std::sin(sc.theta[g]));
      }
      // Positions and a_v = -int t thetadot^2 at the nodes (spectral partial integrals).
      Vec2 rhoEnd = rhoCell, avEnd = avCell;
      for (int g = 0; g < P; ++g) {
        Vec2 pr(0, 0), pa(0, 0);
        for (int kk = 0; kk < P; ++kk) {
          const double q = rule.partial(g, kk);
          pr += q * sc.tangent[kk];
          pa += (q * sc.thetaDot[kk] * sc.thetaDot[kk]) * sc.tangent[kk];
        }
        sc.rho[g] = rhoCell + hc * pr;
        sc.av[g] = avCell - hc * pa;
        rhoEnd += (hc * rule.weights[g]) * sc.tangent[g];
        avEnd -= (hc * rule.weights[g] * sc.thetaDot[g] * sc.thetaDot[g]) * sc.tangent[g];
      }
      // rho F_j at the nodes for the carried coordinates.
      for (int g = 0; g < P; ++g) {
        const double u = ua + hc * rule.nodes[g];
        const double x = u / l;
        if (model_ == RodModel::SuperClothoid) {
          sc.rhoPhiA[g] = (1.0 - x) * sc.rho[g];
          sc.rhoPhiB[g] = x * sc.rho[g];
        } else {
          sc.rhoPhiA[g] = sc.rho[g];
        }
      }
      const Vec2 BaCell = ja >= 0 ? sc.B[ja] : Vec2(0, 0);
      const Vec2 BbCell = jb >= 0 ? sc.B[jb] : Vec2(0, 0);
      for (int g = 0; g < P; ++g) {
        const double u = ua + hc * rule.nodes[g];
        const double w = hc * rule.weights[g];
        const double sw = std::sqrt(rhoS * w);
        const Vec2& rho = sc.rho[g];
        auto put = [&](Eigen::Index col, const Vec2& v) {
          sc.rows(row, col) = -sw * v.y();
          sc.rows(row + 1, col) = sw * v.x();
        };
        // Finished coordinates (and the polyline's started joints): constant G and B.
        for (std::size_t j = 0; j < started; ++j) {
          if (static_cast<int>(j) == ja || static_cast<int>(j) == jb) continue;
          put(static_cast<Eigen::Index>(j), sc.G[j] * rho - sc.B[j]);
        }
        if (ja >= 0) {
          Vec2 pb(0, 0);
          for (int kk = 0; kk < P; ++kk) pb += rule.partial(g, kk) * sc.rhoPhiA[kk];
          const double Ga =
              model_ == RodModel::SuperClothoid ? gaStart + u - 0.5 * u * u / l : gaStart + u;
          put(ja, Ga * rho - (BaCell + hc * pb));
        }
        if (jb >= 0) {
          Vec2 pb(0, 0);
          for (int kk = 0; kk < P; ++kk) pb += rule.partial(g, kk) * sc.rhoPhiB[kk];
          const double Gb = gbStart + 0.5 * u * u / l;
          put(jb, Gb * rho - (BbCell + hc * pb));
        }
        put(m, rho);
        sc.rows(row, m + 1) = sw;
        sc.rows(row + 1, m + 1) = 0.0;
        sc.rows(row, m + 2) = 0.0;
        sc.rows(row + 1, m + 2) = sw;
        const Vec2 load = sw * (gravity - sc.av[g]) + distributedLoad * (w / sw);
        sc.rhs[row] = load.x();
        sc.rhs[row + 1] = load.y();
        gravityEnergy -= rhoS * w * gravity.dot(rho);
        row += 2;
      }
      // Advance the running integrals to the cell end.
      for (int g = 0; g < P; ++g) {
        const double w = hc * rule.weights[g];
        if (ja >= 0) sc.B[ja] += w * sc.rhoPhiA[g];
        if (jb >= 0) sc.B[jb] += w * sc.rhoPhiB[g];
      }
      rhoCell = rhoEnd;
      avCell = avEnd;
    }
    // Element end: G of the carried coordinates, start angle of the next element.
    if (model_ == RodModel::SuperClothoid) {
      sc.G[ja] = gaStart + 0.5 * l;
      sc.G[jb] = gbStart + 0.5 * l;
    } else if (model_ == RodModel::SuperCircle) {
      sc.G[ja] = gaStart + l;
    }
    thetaStart += l * (k + 0.5 * a * l);
    thetaDotStart += l * (kd + 0.5 * ad * l);
  }

  // M = B^T B and f = B^T rhs by column dot products over the nonzero rows: predictable
  // and faster than a blocked GEMM at these sizes (measured in bench_physics).
  out.mass.resize(n, n);
  out.force.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index si = sc.colStart[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j <= i; ++j) {
      const Eigen::Index start = std::max(si, sc.colStart[static_cast<std::size_t>(j)]);
      const Eigen::Index len = rowCount - start;
      const double v = sc.rows.col(i).segment(start, len).dot(sc.rows.col(j).segment(start, len));
      out.mass(i, j) = v;
      out.mass(j, i) = v;
    }
    out.force[i] = sc.rows.col(i).segment(si, rowCount - si).dot(sc.rhs.segment(si, rowCount - si));
  }
  for (const PointLoad& load : pointLoads) {
    const double s = std::clamp(load.s, 0.0, length());
    if (load.force.x() != 0.0 || load.force.y() != 0.0)
      out.force.noalias() += positionJacobian(s).transpose() * load.force;
    if (load.torque != 0.0) out.force.noalias() += angleJacobian(s).transpose() * load.torque;
  }
  out.kineticEnergy = 0.5 * v_.dot(out.mass * v_);
  out.elasticEnergy = elasticEnergy(t);
  out.gravityEnergy = gravityEnergy;
}

}  // namespace sc::physics
