// Building rods and worlds from a typed scene, and recording a simulation (scene.h).
#include "superclothoid/physics/scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "superclothoid/geometry/angles.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/physics/inverse_statics.h"

namespace sc::physics {
using namespace sc::geometry;
namespace {

// A motion given relative to the drawn value of its coordinate, made absolute.
EndCoordinate resolve(const EndSpec& spec, double drawn) {
  EndCoordinate end = spec.end;
  if (!spec.relativeToDrawn || end.mode != EndMode::Driven) return end;
  end.motion.offset += drawn;
  for (auto& key : end.motion.keyframes) key.second += drawn;
  return end;
}

}  // namespace

std::optional<std::size_t> SceneDef::rodIndex(const std::string& name) const {
  for (std::size_t i = 0; i < rods.size(); ++i)
    if (rods[i].name == name) return i;
  return std::nullopt;
}

AngleBasisCurve approximatePolyline(const std::vector<Vec2>& input, RodModel model,
                                    std::size_t elements) {
  std::vector<Vec2> pts;
  for (const Vec2& p : input) {
    if (!p.allFinite()) throw std::invalid_argument("polyline point is not finite");
    if (pts.empty() || (p - pts.back()).norm() > 1e-12) pts.push_back(p);
  }
  if (pts.size() < 2) throw std::invalid_argument("polyline has zero length");
  if (elements < 1) throw std::invalid_argument("need at least one element");
  // Arc length and unwrapped segment angles.
  std::vector<double> s(pts.size(), 0.0), mid, ang;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec2 d = pts[i] - pts[i - 1];
    s[i] = s[i - 1] + d.norm();
    double a = std::atan2(d.y(), d.x());
    if (!ang.empty()) {
      a = unwrapNear(a, ang.back());
    }
    ang.push_back(a);
    mid.push_back(0.5 * (s[i] + s[i - 1]));
  }
  const double L = s.back();
  // Tangent angle at arc length x: linear between segment midpoints.
  auto angleAt = [&](double x) {
    if (x <= mid.front()) return ang.front();
    if (x >= mid.back()) return ang.back();
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(mid.begin(), mid.end(), x) - mid.begin());
    const double w = (x - mid[k - 1]) / (mid[k] - mid[k - 1]);
    return ang[k - 1] + w * (ang[k] - ang[k - 1]);
  };
  auto pointAt = [&](double x) {
    const std::size_t k = std::min<std::size_t>(
        pts.size() - 1,
        static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), x) - s.begin()));
    if (k == 0) return pts.front();
    const double w = (x - s[k - 1]) / std::max(1e-300, s[k] - s[k - 1]);
    return Vec2(pts[k - 1] + w * (pts[k] - pts[k - 1]));
  };
  const std::size_t N = elements;
  const double l = L / static_cast<double>(N);
  std::vector<double> theta(N + 1);
  for (std::size_t j = 0; j <= N; ++j) theta[j] = angleAt(l * static_cast<double>(j));
  switch (model) {
    case RodModel::SuperClothoid: {
      // Nodal curvatures from the angle differences (central inside, one-sided at the ends).
      std::vector<double> k(N + 1);
      for (std::size_t j = 0; j <= N; ++j) {
        const std::size_t a = j == 0 ? 0 : j - 1, b = j == N ? N : j + 1;
        k[j] = (theta[b] - theta[a]) / (l * static_cast<double>(b - a));
      }
      return AngleBasisCurve(CurveModel::Clothoid, pts.front(), theta[0], std::vector<double>(N, l),
                             k);
    }
    case RodModel::SuperCircle: {
      std::vector<double> k(N);
      for (std::size_t e = 0; e < N; ++e) k[e] = (theta[e + 1] - theta[e]) / l;
      return AngleBasisCurve(CurveModel::Arcs, pts.front(), theta[0], std::vector<double>(N, l), k);
    }
    case RodModel::RigidChain: {
      // Chords between points of the polyline at uniform arc length.
      std::vector<Vec2> nodes(N + 1);
      for (std::size_t j = 0; j <= N; ++j) nodes[j] = pointAt(l * static_cast<double>(j));
      std::vector<double> lengths(N), angles(N);
      for (std::size_t e = 0; e < N; ++e) {
        const Vec2 d = nodes[e + 1] - nodes[e];
        lengths[e] = std::max(d.norm(), 1e-9 * L);
        double a = std::atan2(d.y(), d.x());
        if (e > 0) {
          a = unwrapNear(a, angles[e - 1]);
        }
        angles[e] = a;
      }
      std::vector<double> joints(N - 1);
      for (std::size_t j = 0; j + 1 < N; ++j) joints[j] = angles[j + 1] - angles[j];
      return AngleBasisCurve(CurveModel::Polyline, pts.front(), angles[0], lengths, joints);
    }
  }
  throw std::invalid_argument("unknown rod model");
}

Rod buildRod(const RodDef& def) {
  const AngleBasisCurve shape =
      def.curve
          ? *def.curve
          : approximatePolyline(def.points, def.model, std::max<std::size_t>(1, def.elements));
  // Drawn base values (sine centres, relative keyframes): of the curve as given, or of the
  // polyline's first segment.
  const Vec2 r0 = def.curve ? def.curve->origin() : def.points.front();
  const double theta0 = def.curve ? def.curve->startAngle()
                                  : std::atan2(def.points[1].y() - def.points[0].y(),
                                               def.points[1].x() - def.points[0].x());
  const LeftEnd leftEnd{resolve(def.leftEnd.x, r0.x()), resolve(def.leftEnd.y, r0.y()),
                        resolve(def.leftEnd.angle, theta0)};
  Rod rod(def.name.empty() ? std::string("rod") : def.name, def.model, shape, def.material,
          leftEnd);
  const auto m = static_cast<Eigen::Index>(rod.coordinateCount());
  switch (def.rest) {
    case RestShape::AsDrawn: break;
    case RestShape::Straight: rod.setRestCoordinates(Eigen::VectorXd::Zero(m)); break;
    case RestShape::InverseStatics: break;  // needs gravity: applied by buildWorld
    case RestShape::Explicit:
      if (def.restCoordinates.size() != static_cast<std::size_t>(m))
        throw std::invalid_argument(
            "rod '" + rod.name() + "': \"rest\" has " + std::to_string(def.restCoordinates.size()) +
            " values, the rod has " + std::to_string(m) + " curvature coordinates");
      rod.setRestCoordinates(Eigen::Map<const Eigen::VectorXd>(def.restCoordinates.data(), m));
      break;
  }
  Eigen::VectorXd v = rod.velocities();
  if (!rod.isPrescribed(rod.xIndex())) v[m + 1] = def.initialVelocity.x();
  if (!rod.isPrescribed(rod.yIndex())) v[m + 2] = def.initialVelocity.y();
  if (!rod.isPrescribed(rod.angleIndex())) v[m] = def.initialAngularVelocity;
  rod.setState(rod.coordinates(), v);
  return rod;
}

World buildWorld(const SceneDef& scene, std::vector<std::string>* notes) {
  World world(scene.gravity);
  for (std::size_t i = 0; i < scene.rods.size(); ++i) {
    const RodDef& def = scene.rods[i];
    // A "rest" list of the wrong length is the user's input (found by fuzz_simulate: buildRod's
    // invalid_argument escaped), refused by name: one value per curvature coordinate.
    const std::size_t m = coordinateCount(
        toCurveModel(def.model),
        def.curve ? def.curve->elementCount() : std::max<std::size_t>(1, def.elements));
    if (def.rest == RestShape::Explicit && def.restCoordinates.size() != m)
      throw InputError(scene.source, def.where + ".rest",
                       "expected " + std::to_string(m) +
                           " rest curvatures (one per curvature "
                           "coordinate), got " +
                           std::to_string(def.restCoordinates.size()));
    Rod rod = buildRod(def);
    if (def.rest == RestShape::InverseStatics) {
      // The solve holds the drawing up from its base (inverse_statics.h): a free base is the
      // user's input, refused by name (found by fuzz_simulate; it escaped as invalid_argument).
      if (!rod.isPrescribed(rod.xIndex()) || !rod.isPrescribed(rod.yIndex()))
        throw InputError(scene.source, def.where + ".rest",
                         "\"inverse-statics\" needs a clamped or driven base position "
                         "(left_end.position, x and y)");
      if (!rod.hasRootSpring() && !rod.isPrescribed(rod.angleIndex()))
        throw InputError(scene.source, def.where + ".rest",
                         "\"inverse-statics\" needs a clamped or driven base angle "
                         "(left_end.angle)");
      // Velocities are zeroed by the solve; the initial rigid motion is applied again.
      const Eigen::VectorXd v = rod.velocities();
      const InverseStaticsResult res =
          applyInverseStatics(rod, scene.gravity, scene.inverseStatics);
      if (!res.ok)  // strict, and the material cannot hold the drawing: the user's input
        throw InputError(scene.source, def.where + ".material", "inverse statics: " + res.message);
      rod.setState(rod.coordinates(), v);
      if (notes && !res.message.empty()) notes->push_back(res.message);  // names the rod
    }
    world.addRod(std::move(rod));
  }
  world.options().maxStep = scene.dt;
  world.options().adaptive = scene.adaptive;
  world.options().integrator = scene.integrator;
  world.options().tolerance = scene.tolerance;
  world.options().threads = scene.threads;
  for (PointForce f : scene.pointForces) {
    f.s = std::min(f.s, world.rod(f.rod).length());
    world.addPointForce(f);
  }
  for (const DistributedForce& f : scene.distributedForces) world.addDistributedForce(f);
  return world;
}

FrameRecord recordFrame(const World& world, std::size_t samples) {
  FrameRecord frame;
  frame.t = world.time();
  for (std::size_t i = 0; i < world.rods().size(); ++i) {
    const Rod& rod = world.rods()[i];
    const RodDynamics d = world.evaluate(i);
    const Eigen::VectorXd& q = rod.coordinates();
    frame.rods.push_back({rod.sample(samples), std::vector<double>(q.data(), q.data() + q.size()),
                          d.kineticEnergy, d.elasticEnergy, d.gravityEnergy});
  }
  return frame;
}

SimulationRecord simulateScene(const SceneDef& def, const TrajectoryOptions& options) {
  if (const std::string why = checkRunLimits(def, options.samples, options.limits); !why.empty())
    throw InputError(def.source, "", why.substr(why.find(": ") + 2));
  SimulationRecord out;
  World world = buildWorld(def, &out.notes);
  const std::shared_ptr<ConstraintContactHook> contact = installConstraintsAndContact(world, def);
  for (const Rod& rod : world.rods())
    out.rods.push_back({rod.name(), rod.model(), rod.elementCount(), rod.length()});
  // The step budget: far more attempts than the nominal steps, so only a run whose adaptive
  // step keeps collapsing reaches it (docs/DESIGN.md, Errors and failures).
  const double nominal = def.duration / def.dt;
  world.options().maxAttempts =
      options.limits.attempts > 0
          ? options.limits.attempts
          : static_cast<long long>(
                std::min(10.0 * double(options.limits.steps), std::max(1e6, 100.0 * nominal)));
  if (options.timeLimit > 0.0)
    world.options().deadline = std::chrono::steady_clock::now() +
                               std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(options.timeLimit));

  const std::size_t samples = std::max<std::size_t>(2, options.samples);
  out.frames.push_back(recordFrame(world, samples));
  const auto frameCount = static_cast<long long>(std::floor(def.duration * def.fps + 1e-9));
  try {
    for (long long k = 1; k <= frameCount + 1; ++k) {
      double t = static_cast<double>(k) / def.fps;
      if (k == frameCount + 1) {
        if (def.duration - world.time() <= 1e-9 * def.duration) break;
        t = def.duration;  // the last frame lands on the duration
      }
      world.advanceTo(t);
      out.frames.push_back(recordFrame(world, samples));
      if (options.progress) options.progress(world.time(), def.duration);
    }
  } catch (const std::runtime_error& e) {  // NumericalFailure, RunStopped
    if (!options.keepPartial) throw;
    out.complete = false;
    out.stopped = e.what();
  }
  out.stats = world.stats();
  if (contact) out.contactStats = contact->stats();
  if (out.stats.semiImplicitFallbacks > 0) {
    // Also in the stats object (semi_implicit_fallbacks, energy_fallbacks); said in words.
    std::ostringstream os;
    // Attempts, not accepted steps: a redone attempt that is then rejected and retried
    // smaller counts again, so the count can exceed the steps.
    os << "implicit midpoint: " << out.stats.semiImplicitFallbacks
       << " step attempts redone with the semi-implicit scheme, over " << out.stats.steps
       << " accepted steps (" << out.stats.energyFallbacks << " by the energy guard, "
       << out.stats.energyProjections
       << " of them with their velocities scaled onto its budget; the others for contact or a "
          "Newton failure at a fixed step); "
       << out.stats.newtonIterations << " Newton iterations";
    out.notes.push_back(os.str());
  }
  if (out.contactStats && out.contactStats->unconverged > 0) {
    std::ostringstream os;
    os << "contact: " << out.contactStats->unconverged << " of " << out.contactStats->contactSolves
       << " contact solves did not converge (largest residual "
       << readableNumber(out.contactStats->maxResidual)
       << " m/s); the motion near those contacts is approximate";
    out.notes.push_back(os.str());
  }
  if (!out.complete)
    out.notes.push_back("incomplete: " + out.stopped + "; " + std::to_string(out.frames.size()) +
                        " frames recorded, up to t = " + readableNumber(world.time()) + " s");
  return out;
}

}  // namespace sc::physics
