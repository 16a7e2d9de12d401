// The angle segmentation (see angle_segmentation.h).
#include "angle_segmentation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "fit_internal.h"
#include "superclothoid/geometry/angles.h"

namespace sc::fitting::detail {
using namespace sc::geometry;

AngleSegmentation::AngleSegmentation(const std::vector<Vec2>& points, CurveModel model)
    : model_(model), origin_(points.front()) {
  knots_ = cumulativeLength(points);
  const std::size_t segs = points.size() - 1;
  s_.resize(segs);
  theta_.resize(segs);
  double previous = 0.0;
  for (std::size_t i = 0; i < segs; ++i) {
    const Vec2 d = points[i + 1] - points[i];
    double a = std::atan2(d.y(), d.x());
    // Unwrap, but never by more than a quarter turn per step: corners were split off, so a
    // larger step is noise (a backward zigzag) and must not add a spurious full turn.
    if (i > 0)
      a = previous +
          std::clamp(angleDifference(a, previous), -0.5 * std::numbers::pi, 0.5 * std::numbers::pi);
    theta_[i] = a;
    previous = a;
    s_[i] = 0.5 * (knots_[i] + knots_[i + 1]);
  }
  degree_ = model == CurveModel::Clothoid ? 2 : (model == CurveModel::Arcs ? 1 : 0);
  minPiece_ = degree_ + 1;
  prefix_.assign(segs + 1, {});
  for (std::size_t i = 0; i < segs; ++i) {
    const double s = s_[i], t = theta_[i];
    const std::array<double, 9> v = {1.0, s,     s * s,     s * s * s, s * s * s * s,
                                     t,   t * s, t * s * s, t * t};
    for (int q = 0; q < 9; ++q) prefix_[i + 1][q] = prefix_[i][q] + v[q];
  }
  const std::size_t w = segs + 1;
  pieceCosts_.assign(w * w, 1e300);
  for (std::size_t i = 0; i < segs; ++i)
    for (std::size_t j = i + static_cast<std::size_t>(minPiece_); j <= segs; ++j) {
      double c = 0.0;
      pieceFit(static_cast<int>(i), static_cast<int>(j), &c);
      pieceCosts_[i * w + j] = c;
    }
}

int AngleSegmentation::maxSegments() const {
  return std::max(1, static_cast<int>(s_.size()) / minPiece_);
}

Eigen::Vector3d AngleSegmentation::pieceFit(int i, int j, double* cost) const {
  std::array<double, 9> v;
  for (int q = 0; q < 9; ++q)
    v[q] = prefix_[static_cast<std::size_t>(j)][q] - prefix_[static_cast<std::size_t>(i)][q];
  Eigen::Vector3d coef = Eigen::Vector3d::Zero();
  const int d = std::min(degree_, j - i - 1);
  if (d <= 0) {
    coef[0] = v[5] / v[0];
  } else if (d == 1) {
    Eigen::Matrix2d a;
    a << v[0], v[1], v[1], v[2];
    const Eigen::Vector2d b(v[5], v[6]);
    const double det = a.determinant();
    if (std::abs(det) > 1e-14 * (1.0 + std::abs(v[0] * v[2]))) coef.head<2>() = a.inverse() * b;
    else coef[0] = v[5] / v[0];
  } else {
    Eigen::Matrix3d a;
    a << v[0], v[1], v[2], v[1], v[2], v[3], v[2], v[3], v[4];
    const Eigen::Vector3d b(v[5], v[6], v[7]);
    const double det = a.determinant();
    if (std::abs(det) > 1e-14 * std::abs(v[0] * v[2] * v[4]) + 1e-300) coef = a.inverse() * b;
    else coef[0] = v[5] / v[0];
  }
  if (cost) {
    // sum (theta - poly)^2 = sum theta^2 - 2 coef.b + coef^T A coef = sum theta^2 - coef.b
    // at the least-squares solution.
    const double c = v[8] - (coef[0] * v[5] + coef[1] * v[6] + coef[2] * v[7]);
    *cost = std::max(c, 0.0);
  }
  return coef;
}

void AngleSegmentation::extendTo(int segments) {
  const std::size_t m = s_.size();
  const std::size_t w = m + 1;
  while (static_cast<int>(cost_.size()) < segments) {
    const std::size_t k = cost_.size();  // building layer k (k + 1 pieces)
    std::vector<double> cost(w, 1e300);
    std::vector<int> back(w, -1);
    for (std::size_t j = 1; j <= m; ++j) {
      if (k == 0) {
        cost[j] = pieceCosts_[j];
        back[j] = 0;
        continue;
      }
      for (std::size_t i = 1; i < j; ++i) {
        const double prev = cost_[k - 1][i];
        if (prev >= 1e299) continue;
        const double c = prev + pieceCosts_[i * w + j];
        if (c < cost[j]) {
          cost[j] = c;
          back[j] = static_cast<int>(i);
        }
      }
    }
    cost_.push_back(std::move(cost));
    back_.push_back(std::move(back));
  }
}

AngleBasisCurve AngleSegmentation::initialCurve(int segments) {
  segments = std::clamp(segments, 1, maxSegments());
  extendTo(segments);
  const int m = static_cast<int>(s_.size());
  // Break sample indices b_0 = 0 < ... < b_N = m.
  std::vector<int> breaks(static_cast<std::size_t>(segments) + 1);
  breaks.back() = m;
  for (int k = segments - 1, j = m; k >= 0; --k) {
    int i = back_[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
    if (i < 0) i = 0;  // unreachable layer: fall back to even splits below
    breaks[static_cast<std::size_t>(k)] = i;
    j = i;
  }
  bool valid = breaks.front() == 0;
  for (int k = 0; k < segments; ++k) valid = valid && breaks[k + 1] > breaks[k];
  if (!valid)
    for (int k = 0; k <= segments; ++k)
      breaks[k] = static_cast<int>(std::lround(double(k) * m / segments));
  std::vector<double> lengths;
  for (int k = 0; k < segments; ++k)
    lengths.push_back(knots_[static_cast<std::size_t>(breaks[k + 1])] -
                      knots_[static_cast<std::size_t>(breaks[k])]);
  for (double& l : lengths) l = std::max(l, 1e-9 * knots_.back());
  // With the breaks chosen, theta(s) = theta0 + sum_j c_j G_j(s) is linear in (theta0, c): fit
  // it to the angle samples by least squares, with a small ridge on c (relative to the data
  // scale) so that short noisy pieces cannot produce wild curvatures.
  const std::size_t mc = coordinateCount(model_, lengths.size());
  const AngleBasisCurve shape(model_, origin_, 0.0, lengths, std::vector<double>(mc, 0.0));
  const Eigen::Index cols = static_cast<Eigen::Index>(mc + 1);
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(cols, cols);
  Eigen::VectorXd atb = Eigen::VectorXd::Zero(cols);
  Eigen::VectorXd row(cols);
  for (std::size_t i = 0; i < s_.size(); ++i) {
    row[0] = 1.0;
    for (std::size_t j = 0; j < mc; ++j)
      row[static_cast<Eigen::Index>(j + 1)] = shape.basisIntegral(j, s_[i]);
    ata.selfadjointView<Eigen::Lower>().rankUpdate(row);
    atb += row * theta_[i];
  }
  ata = ata.selfadjointView<Eigen::Lower>();
  const double ridge = 1e-6 * (ata.trace() / static_cast<double>(cols) + 1e-300);
  for (Eigen::Index j = 1; j < cols; ++j) ata(j, j) += ridge;
  const Eigen::VectorXd x = ata.ldlt().solve(atb);
  const double theta0 = x.allFinite() ? x[0] : theta_.front();
  std::vector<double> coords(mc, 0.0);
  if (x.allFinite())
    for (std::size_t j = 0; j < mc; ++j) coords[j] = x[static_cast<Eigen::Index>(j + 1)];
  return AngleBasisCurve(model_, origin_, theta0, std::move(lengths), std::move(coords));
}

}  // namespace sc::fitting::detail
