// A sketch or a scene file becomes a SceneDef: strokes fitted, mapped to world metres,
// clamped at the chosen end, split at corners into glued pieces, given materials, rest
// shapes and the default gust (animate.h lists the scene keys read here).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "photo.h"
#include "stage_clock.h"
#include "superclothoid/fitting/fit.h"
#include "superclothoid/fitting/sketch.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/geometry/obstacle.h"
#include "superclothoid/geometry/sketch_frame.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/io/trajectory_io.h"
#include "superclothoid/physics/inverse_statics.h"
#include "superclothoid/physics/limits.h"
#include "superclothoid/pipeline/animate.h"
#include "superclothoid/pipeline/drawing.h"
#include "superclothoid/pipeline/model_choice.h"

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
using namespace sc::render;
namespace {

using detail::Clock;
using detail::since;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Default material of a rod made from a sketch stroke: a light stem (20 g/m) whose first
// mode sways at ~0.6-1.7 Hz for 0.3-0.5 m strokes; inverse statics raises EI when the drawing
// needs it to stand.
Material defaultMaterial() {
  Material m;
  m.bendingStiffness = 1.5e-3;
  m.massPerLength = 0.02;
  m.internalDamping = 0.01;
  m.airDrag = 0.02;
  return m;
}

// The default material of a stroke drawn `width` px wide on a page `pageHeight` px tall: the
// light stem above at the reference width (0.5% of the page's height: 4 px on an 800 px
// page), scaled like a solid round section of one material, EI ~ w^4 and rhoS ~ w^2, so that
// a drawing's thick trunk is stiff and its thin twigs sway. The ratio is kept in [1/4, 8].
Material defaultMaterial(std::optional<double> width, double pageHeight) {
  Material m = defaultMaterial();
  if (!width || !(pageHeight > 0.0)) return m;
  const double ratio = std::clamp(*width / (0.005 * pageHeight), 0.25, 8.0);
  m.bendingStiffness *= std::pow(ratio, 4);
  m.massPerLength *= ratio * ratio;
  return m;
}

// Where a drawing's page is placed in the world (docs/DESIGN.md, 2): the page is
// kDefaultWorldHeight metres tall unless the scene or --world-height says otherwise, so a
// drawing behaves the same whatever unit or page size it was saved with. Half a metre is a
// garden flower's or a cat's height when the drawing fills an A4 page; a tree drawn on a page
// is a sapling unless asked (--world-height 4).
constexpr double kDefaultWorldHeight = 0.5;  // m
// Areal density of attached shapes: 0.2 kg/m^2 (heavy paper, a thin petal) makes a flower
// head of 5-6 cm a few grams on a 10 g stem, so it nods instead of snapping the stem.
constexpr double kDefaultArealDensity = 0.2;  // kg/m^2

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The abscissa of the point of `curve` nearest to p: dense samples, then Newton on
// (r(s) - p) . t(s) = 0 (the tangent is unit, so the step is the projection on it).
double nearestAbscissa(const AngleBasisCurve& curve, const Vec2& p) {
  constexpr int kSamples = 256;
  const double L = curve.length();
  double best = 0.0, bestD = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSamples; ++i) {
    const double s = L * i / kSamples;
    const double d = (curve.position(s) - p).squaredNorm();
    if (d < bestD) bestD = d, best = s;
  }
  for (int it = 0; it < 20; ++it) {
    const double step = (p - curve.position(best)).dot(curve.tangent(best));
    best = std::clamp(best + step, 0.0, L);
    if (std::abs(step) < 1e-14 * std::max(L, 1.0)) break;
  }
  return best;
}

// Polygon area (shoelace, absolute) and centroid; the vertex mean for a degenerate polygon.
std::pair<double, Vec2> areaAndCentroid(const std::vector<Vec2>& poly) {
  double a2 = 0.0;
  Vec2 c(0.0, 0.0);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    const double w = cross(p, q);
    a2 += w;
    c += w * (p + q);
  }
  if (std::abs(a2) < 1e-300) {
    Vec2 mean(0.0, 0.0);
    for (const Vec2& p : poly) mean += p;
    return {0.0, poly.empty() ? mean : Vec2(mean / static_cast<double>(poly.size()))};
  }
  return {std::abs(a2) / 2.0, c / (3.0 * a2)};
}

// A rod of a drawing held by another rod at abscissa s (a joint at the drawn angle), or the
// next piece of a stroke split at a corner (s = the parent's length).
struct Join {
  std::size_t parent = 0, child = 0;  // rod indices
  double s = 0.0;                     // m on the parent
  std::string where;
};

// The weight of attached shapes, carried by a rod at abscissa s.
struct Weight {
  std::size_t rod = 0;
  double s = 0.0;
  double mass = 0.0;   // kg
  Vec2 com{0.0, 0.0};  // m, world
};

// The rods a stroke became (pieces split at corners, root first).
struct StrokeRods {
  std::vector<std::size_t> rods;
};

// The strokes of a sketch as rods of a scene: fitted at the requested tolerance with the
// model's own basis (clothoids for super-clothoids, arcs for super-circles, polylines for
// rigid chains), mapped to world metres (y up), rooted at the requested end.
class StrokeRodBuilder {
 public:
  StrokeRodBuilder(const Sketch& sketch, const SketchFrame& page, double tolerance,
                   std::optional<ModelChoice> choice, std::vector<std::string>& notes)
      : sketch_(sketch),
        page_(page),
        tolerance_(tolerance),
        choice_(std::move(choice)),
        notes_(notes) {}

  // Appends the rods of stroke `index` (one per piece when split at corners, glued at the
  // corners) to `rods`, from the `spec` object (model, elements, material, ...). `rootIsLast`
  // is the plan's held end; a "clamp" in the spec wins. Returns the pieces (none when the
  // stroke could not be fitted).
  StrokeRods add(std::size_t index, const JsonView& spec, bool rootIsLast, bool loop,
                 std::vector<RodDef>& rods, std::vector<Join>& joins) {
    const SketchStroke& stroke = sketch_.strokes.at(index);
    const std::string who = describe(stroke);
    // Everything but the geometry, as for any rod; "name" defaults to the stroke's.
    const std::string base = stroke.name.empty() ? "stroke" + std::to_string(index) : stroke.name;
    RodDef proto;
    proto.name = base;
    proto.where = spec.path();
    const io::RodKeys given = io::readRodProperties(
        spec, proto, {"stroke", "clamp", "model", "elements", "role", "density"});
    // --accuracy picks the model and the least element count, unless the scene says.
    const bool chosen = choice_ && !given.model && !given.elements;
    const std::string modelName =
        chosen ? std::string(rodModelName(choice_->model)) : spec.string("model", "super-clothoid");
    const auto model = parseRodModel(modelName);
    if (!model)
      spec.at("model").fail("expected \"super-clothoid\", \"super-circle\" or \"rigid-chain\"");
    FitOptions fit;
    fit.model = toCurveModel(*model);
    fit.tolerance = tolerance_;
    if (const auto e = spec.find("elements")) {
      const long long n = e->integer();
      if (n < 1 || n > 1000) e->fail("expected an integer in [1, 1000]");
      fit.segments = static_cast<int>(n);
    }
    if (const auto c = spec.find("clamp")) {
      const std::string clamp = c->string();
      if (clamp != "first" && clamp != "last" && clamp != "lowest")
        c->fail("expected \"first\", \"last\" or \"lowest\", got \"" + clamp + "\"");
      rootIsLast = clamp == "last" ||
                   (clamp == "lowest" && stroke.points.back().y() > stroke.points.front().y());
    }

    const auto start = Clock::now();
    StrokeFit result = fitStroke(stroke.points, fit, stroke.closed);
    if (chosen && result.status != FitStatus::Skipped && result.pieces.size() == 1 &&
        result.segments < choice_->elements) {
      // The dynamics needs more elements than the shape: refit with the chosen count.
      fit.segments = elementsForRod(*choice_, result.segments);
      result = fitStroke(stroke.points, fit, stroke.closed);
    }
    fitSeconds_ += since(start);
    if (result.status == FitStatus::Skipped) {
      notes_.push_back(who + " skipped: " + result.message);
      return {};
    }
    ++strokes_;
    segments_ += result.segments;
    rmsWorst_ = std::max(rmsWorst_, result.rmsError);
    if (result.status != FitStatus::Ok)  // missed its tolerance, or its solve did not converge
      notes_.push_back(who + ": " + result.message);
    const bool closed = stroke.closed || (!result.pieces.empty() && result.pieces.front().closed);
    if (loop && !(closed && result.pieces.size() == 1))
      throw InputError(sketch_source(), who,
                       "a loop must be one smooth closed stroke (this one " +
                           std::string(closed ? "has corners" : "is open") +
                           "); make it a rod or a shape");
    if (closed && !loop)
      notes_.push_back(who + " is closed; simulated as an open rod held at one point");
    // The pieces in order from the root, in world metres.
    std::vector<AngleBasisCurve> chain;
    for (const CurveRecord& piece : result.pieces) chain.push_back(page_.toWorld(piece.curve));
    if (rootIsLast) {
      std::reverse(chain.begin(), chain.end());
      for (AngleBasisCurve& c : chain) c = c.reversed();
    }
    // The fit leaves pieces within a fraction of its tolerance of each other at a corner;
    // the glue closes that gap at the first step. Snap each piece onto its parent's end so
    // that the drawing itself satisfies the constraint.
    for (std::size_t p = 1; p < chain.size(); ++p)
      chain[p].setOrigin(chain[p - 1].nodePositions().back());
    StrokeRods out;
    for (std::size_t p = 0; p < chain.size(); ++p) {
      RodDef rod = proto;
      if (chain.size() > 1) rod.name.append(".").append(std::to_string(p));
      rod.model = *model;
      rod.curve = chain[p];
      rod.elements = chain[p].elementCount();
      if (!given.material) rod.material = defaultMaterial(stroke.width, sketch_.height);
      if (!given.rest) rod.rest = loop ? RestShape::AsDrawn : RestShape::InverseStatics;
      if (!given.color && stroke.color) rod.color = *stroke.color;
      if (!given.width && stroke.width) rod.width = *stroke.width;
      rod.paint = stroke.paint;
      rod.order = stroke.order;
      // Contact: rods of one SVG layer collide with each other only (docs/DESIGN.md, 6).
      if (!spec.has("group")) rod.collisionGroup = stroke.origin.layer;
      if (loop) {
        EndSpec free;
        free.end.mode = EndMode::Free;
        rod.leftEnd = {free, free, free};
      }
      if (p > 0) {
        if (*model == RodModel::RigidChain || rod.rest != RestShape::InverseStatics) {
          // Rigid chains keep the pieces clamped at the joints (their root-spring clamp shift
          // has no explicit form for a glued piece).
          notes_.push_back(who + ": piece " + std::to_string(p) +
                           " meets the previous one at a corner; clamped at the joint");
        } else {
          EndSpec free;
          free.end.mode = EndMode::Free;
          rod.leftEnd = {free, free, free};
          joins.push_back({rods.size() - 1, rods.size(), chain[p - 1].length(), spec.path()});
        }
      }
      out.rods.push_back(rods.size());
      rods.push_back(std::move(rod));
    }
    return out;
  }

  std::string sketch_source() const { return source_; }
  void setSource(std::string s) { source_ = std::move(s); }

  static std::string describe(const SketchStroke& s) {
    return s.origin.tag.empty()
               ? "stroke '" + (s.name.empty() ? std::string("unnamed") : s.name) + "'"
               : s.origin.describe();
  }

  std::string summary(std::size_t rods) const {
    std::ostringstream os;
    os << strokes_ << " strokes -> " << rods << " rods, " << segments_ << " elements, worst RMS "
       << rmsWorst_ << " px";
    return os.str();
  }

 private:
  const Sketch& sketch_;
  SketchFrame page_;
  double tolerance_;
  std::optional<ModelChoice> choice_;
  std::vector<std::string>& notes_;
  std::string source_;
  int strokes_ = 0, segments_ = 0;
  double rmsWorst_ = 0.0;
  double fitSeconds_ = 0.0;
};

// Inverse statics of a tree of joined rods and attached weights (docs/DESIGN.md, 7.3): from
// the leaves to the roots, each rod is solved as if clamped at its root under gravity and the
// loads of everything it holds, put where it is held: the weight of each subtree and the
// moment of that weight about the joint. That load is what a glue transmits at rest, so the
// drawing is an equilibrium of the whole assembly. Rest curvatures become explicit; EI is
// raised per rod when the rod alone, under those loads, would not be stable.
void assemblyStatics(SceneDef& scene, const std::vector<Join>& joins,
                     const std::vector<Weight>& weights, const InverseStaticsOptions& statics,
                     const std::function<std::string(std::size_t)>& who,
                     const std::function<void(std::size_t, const std::string&)>& refuse,
                     std::vector<std::string>& notes, std::vector<std::string>& details) {
  const std::size_t n = scene.rods.size();
  std::vector<std::vector<const Join*>> children(n);
  std::vector<bool> isChild(n, false);
  for (const Join& j : joins) {
    children[j.parent].push_back(&j);
    isChild[j.child] = true;
  }
  std::vector<std::vector<const Weight*>> carried(n);
  for (const Weight& w : weights) carried[w.rod].push_back(&w);
  // Post-order from every root.
  std::vector<std::size_t> order;
  std::vector<int> state(n, 0);
  std::function<void(std::size_t)> visit = [&](std::size_t r) {
    state[r] = 1;
    for (const Join* j : children[r])
      if (state[j->child] == 0) visit(j->child);
    order.push_back(r);
  };
  for (std::size_t r = 0; r < n; ++r)
    if (!isChild[r] && state[r] == 0) visit(r);
  for (std::size_t r = 0; r < n; ++r)
    if (state[r] == 0) visit(r);  // a cycle cannot happen (joins form a tree), kept safe

  std::vector<double> subtreeMass(n, 0.0);
  std::vector<Vec2> subtreeMoment(n, Vec2(0.0, 0.0));  // sum of m_i r_i
  const Vec2 g = scene.gravity;
  for (const std::size_t r : order) {
    RodDef& rod = scene.rods[r];
    if (!rod.curve) continue;
    const AngleBasisCurve& curve = *rod.curve;
    Material m = rod.material;
    Rod probe(rod.name, rod.model, curve, m);
    InverseStaticsOptions options = statics;
    double mass = probe.mass();
    Vec2 moment = mass * probe.centerOfMass();
    // A held subtree turns with the rod's tangent where it is held (the glue is rigid): its
    // arm enters the stability. An attached shape's moment is a dead torque in the
    // simulation (a PointForce), so it enters as such.
    auto load = [&](double s, double mSub, const Vec2& comSub, bool turns) {
      const Vec2 at = curve.position(s);
      const Vec2 f = mSub * g;
      options.loads.push_back({s, f, cross(comSub - at, f)});
      options.loadArmWork.push_back(turns ? f.dot(comSub - at) : 0.0);
    };
    for (const Join* j : children[r]) {
      const double mc = subtreeMass[j->child];
      if (mc > 0.0) load(j->s, mc, subtreeMoment[j->child] / mc, true);
      mass += mc;
      moment += subtreeMoment[j->child];
    }
    for (const Weight* w : carried[r]) {
      if (w->mass > 0.0) load(w->s, w->mass, w->com, false);
      mass += w->mass;
      moment += w->mass * w->com;
    }
    subtreeMass[r] = mass;
    subtreeMoment[r] = moment;
    if (rod.rest != RestShape::InverseStatics || rod.model == RodModel::RigidChain) continue;
    // A rod with a free base is held by its parent's glue: solved as clamped at its base.
    const InverseStaticsResult res = applyInverseStatics(probe, g, options);
    details.push_back(rod.name + ": " + res.message);
    if (!res.ok) {
      refuse(r, res.message);
      continue;
    }
    if (res.stiffnessRaised) {
      std::ostringstream os;
      os.precision(2);
      os << who(r) << " would fall over as drawn: made " << res.stiffness / res.originalStiffness
         << "x stiffer so that it stands (--strict refuses instead)";
      notes.push_back(os.str());
      rod.material.bendingStiffness = res.stiffness;
    }
    const Eigen::VectorXd& rest = probe.restCoordinates();
    rod.rest = RestShape::Explicit;
    rod.restCoordinates.assign(rest.data(), rest.data() + rest.size());
  }
}

// A smooth gust on rod `rod`: `strength` x weight per length along `direction`, sin^2 in
// time over [from, to], as eight piecewise-constant windows (the simulator's distributed
// force is constant over a window).
void addGust(SceneDef& scene, std::size_t rod, double strength, const Vec2& direction, double from,
             double to) {
  const double rhoS = scene.rods[rod].material.massPerLength;
  const double g = 9.81;
  const Vec2 dir = direction.normalized();
  constexpr int kWindows = 8;
  for (int w = 0; w < kWindows; ++w) {
    const double a = from + (to - from) * w / kWindows;
    const double b = from + (to - from) * (w + 1) / kWindows;
    const double envelope = std::pow(std::sin(std::numbers::pi * (w + 0.5) / kWindows), 2);
    const Vec2 f = strength * envelope * rhoS * g * dir;
    scene.distributedForces.push_back({rod, f, a, b});
  }
}

// The stroke of the sketch a rod entry's "stroke" names (an index or a stroke name).
std::size_t strokeIndex(const JsonView& stroke, const Sketch& sketch) {
  if (stroke.isString()) {
    const std::string name = stroke.string();
    auto it = std::find_if(sketch.strokes.begin(), sketch.strokes.end(),
                           [&](const SketchStroke& s) { return s.name == name; });
    if (it == sketch.strokes.end()) stroke.fail("no stroke named \"" + name + "\" in the sketch");
    return static_cast<std::size_t>(it - sketch.strokes.begin());
  }
  const long long i = stroke.integer();
  if (i < 0 || static_cast<std::size_t>(i) >= sketch.strokes.size())
    stroke.fail("expected a stroke index in [0, " + std::to_string(sketch.strokes.size()) + ")");
  return static_cast<std::size_t>(i);
}

// The nearest point of a stroke's rods (its pieces) to p: (rod index, abscissa).
std::pair<std::size_t, double> nearestOnRods(const SceneDef& scene,
                                             const std::vector<std::size_t>& rods, const Vec2& p) {
  std::pair<std::size_t, double> best{rods.front(), 0.0};
  double bestD = std::numeric_limits<double>::infinity();
  for (const std::size_t r : rods) {
    const AngleBasisCurve& c = *scene.rods[r].curve;
    const double s = nearestAbscissa(c, p);
    const double d = (c.position(s) - p).norm();
    if (d < bestD) bestD = d, best = {r, s};
  }
  return best;
}

// m: the drawn outline of a shape made an obstacle is simplified (simplifyClosedOutline) to within
// this of the reader's polyline (itself within 0.1 px of the drawn curve): the contact's own
// accuracy, the chord deviation it allows between a rod's candidate points
// (ContactOptions::sagTolerance, 1e-4 m). A 0.12 m head becomes a polygon of ~80 points.
constexpr double kShapeOutlineTolerance = 1e-4;

// With a "contact" object (and unless its "shapes" is false), every static closed or filled
// shape of the drawing becomes a polygon obstacle (docs/DESIGN.md, 9): the rods drape on a
// drawn face, table or rock. Not drawn again (the drawing paints the shape); the contact's
// "friction"; a shape inside another one that is an obstacle (an eye on a face) is left out,
// as a rod cannot reach it without entering the other. Attached shapes move with their rod
// and are not obstacles. The rods drawn from inside a shape ignore it over that run (the
// contact's drawn exclusions, docs/DESIGN.md, 6).
void addShapeObstacles(const Sketch& sketch, const SketchFrame& page, const JsonView& root,
                       const std::vector<std::size_t>& staticShapes,
                       const std::function<std::string(std::size_t)>& describe, SceneDef& scene,
                       std::vector<std::string>& notes) {
  const auto contact = root.find("contact");
  if (!contact || !contact->isObject() || staticShapes.empty()) return;
  if (!contact->boolean("shapes", true)) {
    notes.push_back("contact.shapes is false: the drawn shapes are not obstacles");
    return;
  }
  struct Candidate {
    std::size_t stroke;
    Obstacle obstacle;
  };
  std::vector<Candidate> candidates;
  for (const std::size_t m : staticShapes) {
    std::vector<Vec2> outline;
    for (const Vec2& p : sketch.strokes[m].points) outline.push_back(page.toWorld(p));
    Obstacle o = Obstacle::polygon(simplifyClosedOutline(outline, kShapeOutlineTolerance),
                                   scene.contact.rodFriction);
    o.visible = false;
    if (!polygonProblem(o.points).empty() || o.points.size() > physics::limits::kMaxPolygonPoints) {
      notes.push_back(describe(m) + ": not an obstacle (its outline encloses no area)");
      continue;
    }
    candidates.push_back({m, std::move(o)});
  }
  auto inside = [](const Obstacle& inner, const Obstacle& outer) {
    constexpr double kStrictlyInside = 1e-9;  // m: a shared outline is not inside
    return std::all_of(inner.points.begin(), inner.points.end(), [&](const Vec2& p) {
      return obstacleGap(outer, p, nullptr) < -kStrictlyInside;
    });
  };
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    const auto cover = std::find_if(candidates.begin(), candidates.end(), [&](const Candidate& o) {
      return &o != &c && inside(c.obstacle, o.obstacle);
    });
    if (cover != candidates.end()) {
      notes.push_back(describe(c.stroke) + ": not an obstacle (inside " + describe(cover->stroke) +
                      ", which is one)");
      continue;
    }
    std::ostringstream os;
    os << describe(c.stroke) << ": an obstacle for the rods (a polygon of "
       << c.obstacle.points.size() << " points within " << kShapeOutlineTolerance
       << " m of the drawing, friction " << c.obstacle.friction
       << "; rods drawn from inside it ignore it there)";
    notes.push_back(os.str());
    scene.obstacles.push_back(c.obstacle);
  }
}

// A drawing (sketch) becomes rods, joints, attached and static shapes (drawing.h has the
// rule). Returns the fit stage's summary.
std::string assembleDrawing(const Sketch& sketch, const std::string& source, const JsonView& root,
                            double tolerance, const std::optional<ModelChoice>& choice,
                            SceneDef& scene, std::vector<std::string>& notes,
                            std::vector<std::string>& details,
                            std::shared_ptr<const PhotoLayer>* photo) {
  const SketchFrame page{scene.pixelsPerMeter, scene.height};
  for (const std::string& h : sketch.hidden) notes.push_back("left out (hidden): " + h);
  auto describe = [&](std::size_t i) {
    const SketchStroke& st = sketch.strokes[i];
    return st.name.empty() && st.origin.tag.empty() ? "stroke " + std::to_string(i)
                                                    : StrokeRodBuilder::describe(st);
  };

  // Elements by SVG id (all the subpaths of one element) and by stroke name.
  std::map<std::string, std::vector<std::size_t>> byId;
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i) {
    const SketchStroke& st = sketch.strokes[i];
    byId[st.origin.element.empty() ? st.name : st.origin.element].push_back(i);
    if (st.name != st.origin.element) byId[st.name].push_back(i);
  }
  // "parts": {"<id>": {"role", "density", rod keys...}}.
  RoleOverrides overrides;
  std::map<std::size_t, JsonView> partOf;
  std::map<std::string, Role> textRoles;
  const auto parts = root.find("parts");
  if (parts) {
    parts->requireObject();
    for (auto it = parts->raw().begin(); it != parts->raw().end(); ++it) {
      if (it.key() == JsonView::kCommentKey) continue;
      const JsonView part = parts->at(it.key());
      part.requireObject();
      // A part's keys are checked here whatever its role: a typo on a shape that is never a
      // rod would otherwise pass unread.
      part.requireKeys({"role", "density", "name", "material", "rest", "left_end",
                        "initial_velocity", "initial_angular_velocity", "color", "width", "paint",
                        "order", "clamp", "model", "elements"});
      const bool isText =
          std::any_of(sketch.texts.begin(), sketch.texts.end(),
                      [&](const SketchText& t) { return t.origin.element == it.key(); });
      const auto found = byId.find(it.key());
      if (found == byId.end() && !isText)
        part.fail("no element with id \"" + it.key() + "\" in " + source);
      std::optional<Role> role;
      if (const auto r = part.find("role")) {
        role = parseRole(r->string());
        if (!role)
          r->fail("expected rod, attached, static, loop or hidden, got \"" + r->string() + "\"");
      }
      if (isText && role) textRoles[it.key()] = *role;
      if (found == byId.end()) continue;
      for (const std::size_t i : found->second) {
        if (role) overrides[i] = *role;
        partOf.emplace(i, part);
      }
    }
  }
  // "rods": [{"stroke": ...}] makes the listed strokes rods, with their own keys.
  std::map<std::size_t, JsonView> rodEntry;
  std::vector<JsonView> geometryRods;
  if (const auto rods = root.find("rods")) {
    for (const JsonView& rod : rods->elements()) {
      if (const auto stroke = rod.find("stroke")) {
        const std::size_t i = strokeIndex(*stroke, sketch);
        overrides[i] = Role::Rod;
        rodEntry.emplace(i, rod);
      } else {
        geometryRods.push_back(rod);
      }
    }
    // Strokes the list leaves out are drawn (static or riding), never simulated.
    for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
      if (!overrides.count(i) && !sketch.strokes[i].role && !isShape(sketch.strokes[i]))
        overrides[i] = Role::Static;
  }
  const DrawingPlan plan = planDrawing(sketch, overrides);

  // The keys of a stroke rod: its "rods" entry, else "defaults" overlaid with its "parts" entry.
  std::deque<nlohmann::json> merged;
  const auto defaults = root.find("defaults");
  if (defaults) defaults->requireObject();
  std::map<std::size_t, JsonView> specs;  // built once per stroke
  auto specOf = [&](std::size_t i) -> JsonView {
    if (const auto e = rodEntry.find(i); e != rodEntry.end()) return e->second;
    if (const auto e = specs.find(i); e != specs.end()) return e->second;
    nlohmann::json j = defaults ? defaults->raw() : nlohmann::json::object();
    std::string path = "$.defaults";
    if (const auto p = partOf.find(i); p != partOf.end()) {
      for (auto it = p->second.raw().begin(); it != p->second.raw().end(); ++it) j[it.key()] = *it;
      path = p->second.path();
    }
    merged.push_back(std::move(j));
    return specs.emplace(i, JsonView(merged.back(), root.source(), path)).first->second;
  };
  auto densityOf = [&](std::size_t i) {
    const JsonView spec = specOf(i);
    const auto d = spec.find("density");
    return d ? d->nonNegativeNumber() : kDefaultArealDensity;
  };

  // Whether a stroke's own entry ("rods" or "parts", not "defaults") gives its left_end.
  auto ownsLeftEnd = [&](std::size_t i) {
    if (const auto e = rodEntry.find(i); e != rodEntry.end()) return e->second.has("left_end");
    const auto p = partOf.find(i);
    return p != partOf.end() && p->second.has("left_end");
  };

  // Rods, parents before children.
  StrokeRodBuilder builder(sketch, page, tolerance, choice, notes);
  builder.setSource(source);
  std::vector<Join> joins;
  std::map<std::size_t, StrokeRods> rodsOf;
  for (const std::size_t i : plan.rodOrder) {
    const ElementPlan& e = plan.strokes[i];
    const bool loop = e.role == Role::Loop;
    StrokeRods made = builder.add(i, specOf(i), e.rootIsLast, loop, scene.rods, joins);
    if (made.rods.empty()) continue;
    std::string reason = e.reason;
    if (loop) {
      ConstraintDef c;
      c.type = ConstraintDef::Type::Loop;
      c.where = describe(i);
      c.rod = made.rods.front();
      c.continuity = 2;
      scene.constraints.push_back(c);
    } else if (e.holder == Holder::Rod) {
      const auto parent = rodsOf.find(e.parent);
      if (parent == rodsOf.end()) {
        reason = "its holder " + describe(e.parent) + " was not fitted: clamped where drawn";
      } else if (ownsLeftEnd(i)) {
        // The scene's own left_end for this stroke (its "rods" or "parts" entry) wins over
        // the joint (docs/DESIGN.md 9, Joints): a driven root is held where drawn.
        reason = "starts on " + describe(e.parent) +
                 " but is held where drawn by its own left_end (not glued to its holder)";
      } else if (scene.rods[made.rods.front()].model == RodModel::RigidChain ||
                 scene.rods[made.rods.front()].rest != RestShape::InverseStatics) {
        // As at corners: a rigid chain's root spring has no explicit glued rest, and a rod
        // with a given rest is not solved with its parent; held where it was drawn.
        reason = "starts on " + describe(e.parent) +
                 " but is clamped where drawn (a rigid chain or a rod with a given rest is not "
                 "glued to its holder)";
      } else {
        // Joined where its root lies on the parent: the drawing is snapped onto the parent
        // (a shift within the touch tolerance) so that the glue holds at t = 0.
        RodDef& root0 = scene.rods[made.rods.front()];
        const auto [rod, s] = nearestOnRods(scene, parent->second.rods, root0.curve->origin());
        const Vec2 shift = scene.rods[rod].curve->position(s) - root0.curve->origin();
        for (const std::size_t r : made.rods)
          scene.rods[r].curve->setOrigin(scene.rods[r].curve->origin() + shift);
        EndSpec free;
        free.end.mode = EndMode::Free;
        root0.leftEnd = {free, free, free};
        joins.push_back({rod, made.rods.front(), s, describe(i)});
        std::ostringstream os;
        os.precision(3);
        os << reason << " (at " << 100.0 * s / scene.rods[rod].curve->length() << "% of "
           << scene.rods[rod].name << ")";
        reason = os.str();
      }
    }
    notes.push_back(describe(i) + ": rod, " + reason);
    rodsOf.emplace(i, std::move(made));
  }

  // Shapes: riding on their carrier, or static.
  auto worldPaths = [&](std::size_t i) {
    ShapePath path;
    for (const Vec2& p : sketch.strokes[i].points) path.points.push_back(page.toWorld(p));
    path.closed = sketch.strokes[i].closed;
    return path;
  };
  auto shapeOf = [&](std::size_t i) {
    Shape shape;
    shape.id = sketch.strokes[i].name;
    shape.paths.push_back(worldPaths(i));
    shape.paint = sketch.strokes[i].paint;
    shape.order = sketch.strokes[i].order;
    return shape;
  };
  std::vector<Weight> weights;
  std::vector<std::size_t> staticShapes;  // static closed or filled shapes (obstacles, below)
  for (const ClusterPlan& c : plan.clusters) {
    const auto carrier = c.carrier ? rodsOf.find(*c.carrier) : rodsOf.end();
    if (c.isStatic || carrier == rodsOf.end()) {
      for (const std::size_t m : c.strokes) {
        if (plan.strokes[m].role == Role::Hidden) continue;
        if (isShape(sketch.strokes[m])) staticShapes.push_back(m);
        scene.render.shapes.push_back(shapeOf(m));
        notes.push_back(describe(m) + ": " +
                        (c.isStatic ? plan.strokes[m].reason
                                    : "static (the rod it would ride on was not fitted)"));
      }
      continue;
    }
    const auto [rod, s] = nearestOnRods(scene, carrier->second.rods, page.toWorld(c.attachPoint));
    const AngleBasisCurve& curve = *scene.rods[rod].curve;
    Shape::Attachment at{scene.rods[rod].name, s, curve.position(s), curve.angle(s)};
    double mass = 0.0;
    Vec2 moment(0.0, 0.0);
    for (const std::size_t m : c.strokes) {
      Shape shape = shapeOf(m);
      const auto [area, centroid] = areaAndCentroid(shape.paths.front().points);
      const double mm = area * densityOf(m);
      mass += mm;
      moment += mm * centroid;
      shape.attachment = at;
      scene.render.shapes.push_back(std::move(shape));
      std::ostringstream os;
      os.precision(3);
      os << describe(m) << ": attached, " << plan.strokes[m].reason << " at "
         << 100.0 * s / curve.length() << "% of " << scene.rods[rod].name;
      notes.push_back(os.str());
    }
    if (mass > 0.0) {
      const Vec2 com = moment / mass;
      weights.push_back({rod, s, mass, com});
      const Vec2 f = mass * scene.gravity;
      scene.pointForces.push_back({rod, s, f, cross(com - curve.position(s), f), 0.0, 1e300});
    }
  }
  for (std::size_t i = 0; i < sketch.strokes.size(); ++i)
    if (plan.strokes[i].role == Role::Static && plan.strokes[i].cluster < 0) {
      scene.render.shapes.push_back(shapeOf(i));  // a static open stroke (a drawn ground, ...)
      notes.push_back(describe(i) + ": " + plan.strokes[i].reason);
    } else if (plan.strokes[i].role == Role::Hidden && plan.strokes[i].cluster < 0) {
      notes.push_back(describe(i) + ": hidden (as asked)");
    }
  for (const SketchText& t : sketch.texts) {
    const auto role = textRoles.find(t.origin.element);
    if ((role != textRoles.end() && role->second == Role::Hidden) ||
        (t.role && *t.role == "hidden"))
      continue;
    Shape shape;
    shape.id = t.origin.element;
    ShapeText text;
    text.text = t.text;
    text.position = page.toWorld(t.position);
    text.angle = -t.angle;  // y down, clockwise on the page -> y up, counter-clockwise
    text.fontSize = t.fontSize;
    text.fontFamily = t.fontFamily;
    text.bold = t.bold;
    text.italic = t.italic;
    text.anchor = t.anchor;
    shape.text = text;
    shape.paint = t.paint;
    shape.order = t.order;
    scene.render.shapes.push_back(std::move(shape));
  }
  std::stable_sort(scene.render.shapes.begin(), scene.render.shapes.end(),
                   [](const Shape& a, const Shape& b) { return a.order < b.order; });
  if (sketch.pageColor) scene.render.pageColor = sketch.pageColor;

  // Rods given by their geometry in a sketch scene, then the scene's own interactions.
  for (const JsonView& rod : geometryRods)
    scene.rods.push_back(io::readRod(rod, scene.rods.size(), scene,
                                     root.source().empty()
                                         ? std::filesystem::path()
                                         : std::filesystem::path(root.source()).parent_path()));
  io::readInteractions(root, scene, {"shapes"});
  addShapeObstacles(sketch, page, root, staticShapes, describe, scene, notes);
  for (const Join& j : joins) {
    ConstraintDef glue;
    glue.type = ConstraintDef::Type::Glue;
    glue.where = j.where;
    glue.rod = j.parent;
    glue.s = {j.s, false};
    glue.other = j.child;
    glue.otherS = {0.0, false};
    glue.continuity = 1;
    scene.constraints.push_back(glue);
  }

  // The assembly stands as drawn.
  std::map<std::size_t, std::size_t> strokeOfRod;
  for (const auto& [stroke, made] : rodsOf)
    for (const std::size_t r : made.rods) strokeOfRod[r] = stroke;
  auto whoRod = [&](std::size_t r) {
    const auto it = strokeOfRod.find(r);
    return it == strokeOfRod.end() ? "rod '" + scene.rods[r].name + "'" : describe(it->second);
  };
  assemblyStatics(
      scene, joins, weights, scene.inverseStatics, whoRod,
      [&](std::size_t r, const std::string& why) {
        // The material comes from a scene file the user wrote, or is the default one.
        const std::string from = root.raw().empty() ? ""
                                                    : "; its material is " + root.source() + " " +
                                                          scene.rods[r].where + ".material";
        throw InputError(source, whoRod(r),
                         "would fall over as drawn, and --strict forbids making it stiffer (" +
                             why + ")" + from);
      },
      notes, details);
  if (!sketch.images.empty()) {
    // A photo drawing (docs/DESIGN.md 9): every rod made from a stroke is a traced part of the photo, its
    // painted width the part's width.
    std::vector<TracedPart> parts;
    for (const auto& [stroke, made] : rodsOf)
      for (const std::size_t r : made.rods)
        parts.push_back(
            {scene.rods[r].name, sketch.strokes[stroke].width.value_or(
                                     scene.rods[r].width > 0.0 ? scene.rods[r].width : 4.0)});
    auto layer =
        photoLayerOf(sketch, std::filesystem::path(source).parent_path(), source, std::move(parts));
    if (layer) {
      notes.push_back("photo " + std::to_string(layer->photo->width) + "x" +
                      std::to_string(layer->photo->height) + " px with " +
                      std::to_string(layer->parts.size()) +
                      " traced parts (moved with their rods, not drawn as strokes)");
      // The scene carries it too (render.photo, docs/FORMATS.md), so that DIR/scene.json
      // simulated and rendered draws the photo; a data: URI picture has no file yet (runAnimate
      // writes it beside scene.json).
      if (!layer->photoFile.empty()) scene.render.photo = io::photoHintOf(*layer, {});
      if (photo) *photo = std::move(layer);
    }
  }
  std::ostringstream os;
  os << builder.summary(scene.rods.size()) << ", " << scene.render.shapes.size() << " shapes";
  return os.str();
}

}  // namespace

SceneDef assembleScene(const AnimateOptions& options, std::vector<std::string>& notes,
                       std::vector<StageReport>& stages, std::vector<std::string>* verbose,
                       std::shared_ptr<const PhotoLayer>* photo) {
  std::vector<std::string> ignored;
  std::vector<std::string>& details = verbose ? *verbose : ignored;
  const std::filesystem::path& input = options.input;
  const std::string ext = lower(input.extension().string());
  std::optional<Sketch> sketch;
  const std::filesystem::path baseDir = input.parent_path();
  bool bareSketch = false;
  JsonView::Document doc{nlohmann::json::object(), input.string()};
  std::string sketchSource = input.string();
  const bool photograph = ext == ".png" || ext == ".jpg" || ext == ".jpeg";
  if (!options.trace.empty() && !photograph)
    throw InputError("--trace", "",
                     "traces go over a photograph (.png, .jpg); " + input.string() +
                         " is not one (an SVG holds its own <image>)");
  if (photograph) {
    // `animate photo.png --trace strokes.svg`: the same as an SVG whose <image> is the photo,
    // fitted to the tracing's page (docs/DESIGN.md 9, a drawing with a photograph).
    if (options.trace.empty())
      throw InputError(input.string(), "",
                       "a photograph needs the strokes traced over it: --trace strokes.svg");
    sketch = readSketch(options.trace);
    sketchSource = options.trace.string();
    bareSketch = true;
    if (!(sketch->width > 0.0 && sketch->height > 0.0))
      throw InputError(options.trace.string(), "svg",
                       "the tracing needs a page size (width and height, or a viewBox): the "
                       "photo is fitted to it");
    SketchImage photo;
    photo.href = std::filesystem::absolute(input).string();
    photo.max = {sketch->width, sketch->height};
    sketch->images.assign(1, photo);  // the photo given replaces any <image> of the tracing
  } else if (ext == ".svg") {
    sketch = readSketch(input);
    bareSketch = true;
  } else if (ext == ".json") {
    doc = JsonView::parseFile(input);
    const JsonView root = doc.root();
    root.requireObject();
    if (root.has("strokes")) {
      sketch = parseSketchJson(root);
      bareSketch = true;
      doc.json = nlohmann::json::object();  // a bare sketch: the scene is all defaults
    } else if (const auto s = root.find("sketch")) {
      sketch = readSketch(baseDir / s->string());
      sketchSource = (baseDir / s->string()).string();
    }
  } else {
    throw InputError(input.string(), "",
                     "expected a sketch (.svg, .json), a scene (.json) or a photograph (.png, "
                     ".jpg) with --trace");
  }
  const JsonView root = doc.root();

  SceneDef scene;
  if (bareSketch) {
    scene.duration = 4.0;
    scene.fps = 30.0;
    scene.dt = 0.005;
    scene.adaptive = true;
  }
  if (sketch) {
    scene.width = sketch->width;
    scene.height = sketch->height;
  }
  InverseStaticsOptions statics;
  statics.safety = options.safety;
  statics.strict = options.strict;
  io::readSettings(root, scene, {"sketch", "fit", "gust", "defaults", "parts", "world_height"},
                   statics);
  double tolerance = options.tolerance;
  if (const auto fit = root.find("fit")) {
    fit->requireKeys({"tolerance"});
    tolerance = fit->at("tolerance").positiveNumber();
  }

  // --accuracy: the cheapest model and element count meeting the target on the measured
  // speed-accuracy front (docs/results/RESULTS.md).
  std::optional<ModelChoice> choice;
  if (options.accuracy) {
    if (!(*options.accuracy > 0.0) || !std::isfinite(*options.accuracy))
      throw InputError("--accuracy", "",
                       "expected a number > 0 (error relative to the rod length)");
    choice = chooseModel(*options.accuracy);
    notes.push_back("--accuracy " + std::to_string(*options.accuracy) + ": " + choice->reason);
  }

  const auto fitStart = Clock::now();
  if (sketch) {
    // The world size comes from the drawing, not from its unit (docs/DESIGN.md, 2).
    if (!root.has("pixels_per_meter") && sketch->height > 0.0) {
      double worldHeight = kDefaultWorldHeight;
      if (const auto h = root.find("world_height")) worldHeight = h->positiveNumber();
      if (options.worldHeight) {
        if (!(*options.worldHeight > 0.0) || !std::isfinite(*options.worldHeight))
          throw InputError("--world-height", "", "expected a height > 0 in metres");
        worldHeight = *options.worldHeight;
      }
      scene.pixelsPerMeter = sketch->height / worldHeight;
    }
    const std::string summary = assembleDrawing(*sketch, sketchSource, root, tolerance, choice,
                                                scene, notes, details, photo);
    stages.push_back({"fit", since(fitStart), summary});
    if (scene.rods.empty() && scene.render.shapes.empty())
      throw InputError(input.string(), "", "nothing to draw: no stroke could be fitted");
  } else {
    const JsonView rods = root.at("rods");
    for (const JsonView& rod : rods.elements())
      scene.rods.push_back(io::readRod(rod, scene.rods.size(), scene, baseDir));
    if (scene.rods.empty()) rods.fail("expected at least one rod");
    io::readInteractions(root, scene, {"shapes"});  // no drawing: no shape obstacles
  }
  for (std::size_t i = 0; i < scene.rods.size(); ++i)
    if (scene.rodIndex(scene.rods[i].name) != i)
      throw InputError(input.string(), scene.rods[i].where,
                       "duplicate rod name \"" + scene.rods[i].name + "\"");

  // The gust: on by default for bare sketches ("something must move"); `true` is the default
  // gust, `false` none.
  const auto g = root.find("gust");
  if (g && !g->isObject() && !g->raw().is_boolean()) g->fail("expected an object, true or false");
  const bool defaultGust =
      g ? g->raw().is_boolean() && g->raw().get<bool>() : bareSketch && options.gust;
  if (g && g->isObject()) {
    g->requireKeys({"strength", "direction", "from", "to"});
    const double strength = g->number("strength", options.gustStrength);
    const Vec2 direction = g->find("direction") ? g->at("direction").vec2() : Vec2(1.0, 0.0);
    if (direction.norm() == 0) g->at("direction").fail("expected a non-zero direction");
    const double from = g->number("from", 0.3), to = g->number("to", 1.3);
    if (!(to > from)) g->fail("expected \"to\" > \"from\"");
    for (std::size_t i = 0; i < scene.rods.size(); ++i)
      addGust(scene, i, strength, direction, from, to);
  } else if (defaultGust) {
    for (std::size_t i = 0; i < scene.rods.size(); ++i)
      addGust(scene, i, options.gustStrength, Vec2(1.0, 0.0), 0.3, 1.3);
  }
  if (options.duration) scene.duration = *options.duration;
  if (options.fps) scene.fps = *options.fps;
  if (options.integrator) scene.integrator = *options.integrator;
  return scene;
}

}  // namespace sc::pipeline
