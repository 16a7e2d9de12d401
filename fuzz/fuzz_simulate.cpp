// libFuzzer target: the physics. The fuzz bytes choose a small valid scene (1-3 rods of at
// most 6 elements, materials, rest shapes, ends and their motions, forces, constraints,
// ground, obstacles and contact within physical ranges; duration <= 0.05 s, dt >= 1e-3 s),
// written as a scene file and read by the scene reader, then simulated. The property
// (docs/DESIGN.md 13): no crash or sanitizer report, every number of every recorded frame
// finite, and bounded time (libFuzzer's -timeout). A std::runtime_error "cannot continue" and an
// InputError (a combination the reader or the world refuses, e.g. a curvature constraint on a
// rigid chain) are allowed outcomes.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "superclothoid/io/scene_io.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::io;
}  // namespace sc

namespace {

using json = nlohmann::json;

// The fuzz bytes as choices; past the end every choice is the smallest.
class Choices {
 public:
  Choices(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  unsigned byte() { return pos_ < size_ ? data_[pos_++] : 0u; }
  bool flag() { return byte() & 1u; }
  std::size_t pick(std::size_t n) { return byte() % n; }  // 0 .. n-1
  double unit() {                                         // [0, 1], 16 bits
    const unsigned hi = byte(), lo = byte();
    return static_cast<double>((hi << 8) | lo) / 65535.0;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double logUniform(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

constexpr double kPi = std::numbers::pi;

// Bounds of the generated scenes: below the limits the lead adds (frames, steps, elements per
// rod, contact pairs; issue 19), so that every unit is small.
constexpr std::size_t kMaxRods = 3;
constexpr std::size_t kMaxElements = 6;
constexpr double kMaxDuration = 0.05;  // s
constexpr double kMinDt = 1e-3;        // s

json vec(double x, double y) { return json::array({x, y}); }

// A base coordinate: clamped, free, or driven (a sine about the drawn value or keyframes).
json endMode(Choices& c, double amplitude, bool position) {
  switch (c.pick(4)) {
    case 0: return "clamped";
    case 1: return "free";
    case 2: {
      json sine = {{"frequency", c.uniform(0.0, 20.0)}, {"phase", c.uniform(-kPi, kPi)}};
      sine["amplitude"] =
          position ? vec(c.uniform(-amplitude, amplitude), c.uniform(-amplitude, amplitude))
                   : json(c.uniform(-amplitude, amplitude));
      return {{"sine", sine}};
    }
    default: {
      json keys = json::array();
      double t = 0.0;
      const std::size_t n = 1 + c.pick(3);
      for (std::size_t k = 0; k < n; ++k) {
        json key = {t, c.uniform(-amplitude, amplitude)};
        if (position) key.push_back(c.uniform(-amplitude, amplitude));
        keys.push_back(key);
        t += c.uniform(0.001, 0.03);
      }
      return {{"keyframes", keys}, {"relative", true}, {"smooth", c.flag()}};
    }
  }
}

struct RodInfo {
  std::string name;
  double length = 0.0;
  bool rigidChain = false;
  bool closed = false;            // drawn as a circle: a loop constraint holds at t = 0
  bool startsAtPrevious = false;  // r0 is the previous rod's end: a glue holds at t = 0
  sc::Vec2 end{0.0, 0.0};         // r(L) as drawn
};

// Constraints are valid when they hold at t = 0 (a loop on an open curve or a glue of two
// distant places makes the stepper halve its step down to 1e-8 s: a hang that the lead's step
// limit bounds, issue 19), so targets are left to their drawn defaults, loops go on rods drawn
// closed and glues on rods drawn end to start.
json rodJson(Choices& c, std::size_t index, RodInfo& info, const RodInfo* previous) {
  static constexpr const char* kModels[] = {"clothoid", "arcs", "polyline"};
  const std::size_t model = c.pick(3);
  const std::size_t n = 1 + c.pick(kMaxElements);
  json lengths = json::array();
  double length = 0.0;
  for (std::size_t e = 0; e < n; ++e) {
    const double l = c.uniform(0.02, 0.25);  // m
    lengths.push_back(l);
    length += l;
  }
  // Curvatures up to a few turns over the rod (a coil may touch itself: self-contact).
  const double kappaMax = c.uniform(0.0, 4.0 * kPi) / length;  // 1/m
  json kappa = json::array();
  const std::size_t m = model == 0 ? n + 1 : model == 1 ? n : n - 1;
  const bool closed = model != 2 && c.pick(6) == 0;  // a circle: constant 2 pi / L
  for (std::size_t j = 0; j < m; ++j)
    kappa.push_back(closed       ? 2.0 * kPi / length
                    : model == 2 ? c.uniform(-1.5, 1.5)
                                 : c.uniform(-kappaMax, kappaMax));
  static constexpr const char* kNames[kMaxRods] = {"r0", "r1", "r2"};
  info.name = kNames[index];
  info.length = length;
  info.rigidChain = model == 2;
  info.closed = closed;
  info.startsAtPrevious = previous && c.flag();
  const sc::Vec2 r0 =
      info.startsAtPrevious ? previous->end : sc::Vec2(c.uniform(-0.5, 0.5), c.uniform(0.0, 0.6));
  const double theta0 = c.uniform(-kPi, kPi);
  const sc::AngleBasisCurve curve(static_cast<sc::CurveModel>(model), r0, theta0,
                                  lengths.get<std::vector<double>>(),
                                  kappa.get<std::vector<double>>());
  info.end = curve.position(curve.length());
  json rod = {{"name", info.name},
              {"curve",
               {{"model", kModels[model]},
                {"r0", vec(r0.x(), r0.y())},
                {"theta0", theta0},
                {"lengths", lengths},
                {"kappa", kappa}}}};
  // Sometimes another element count or model: the curve is re-approximated.
  if (c.pick(4) == 0) rod["elements"] = 1 + c.pick(kMaxElements);
  if (c.pick(4) == 0) rod["model"] = kModels[c.pick(3)];
  json material = {{"EI", c.logUniform(1e-5, 1.0)}, {"rhoS", c.logUniform(1e-3, 1.0)}};
  if (c.flag()) material["damping"] = c.uniform(0.0, 0.05);
  if (c.flag()) material["air"] = c.uniform(0.0, 0.2);
  if (c.flag()) material["angle_damping"] = c.uniform(0.0, 0.01);
  rod["material"] = material;
  switch (c.pick(4)) {
    case 0: rod["rest"] = "as-drawn"; break;
    case 1: rod["rest"] = "straight"; break;
    case 2: rod["rest"] = "inverse-statics"; break;
    default: {
      // One per curvature coordinate of the rod as built (elements and model may differ from
      // the curve's); a wrong count is an InputError, which is allowed.
      json rest = json::array();
      for (std::size_t j = 0; j < m; ++j) rest.push_back(c.uniform(-10.0, 10.0));
      rod["rest"] = rest;
    }
  }
  json left = json::object();
  left["position"] = endMode(c, 0.05, true);
  if (c.pick(3) == 0) left["y"] = endMode(c, 0.05, false);
  left["angle"] = endMode(c, 0.5, false);
  rod["left_end"] = left;
  if (c.pick(3) == 0) rod["initial_velocity"] = vec(c.uniform(-2.0, 2.0), c.uniform(-2.0, 2.0));
  if (c.pick(3) == 0) rod["initial_angular_velocity"] = c.uniform(-10.0, 10.0);
  return rod;
}

json abscissa(Choices& c, const RodInfo& rod) {
  switch (c.pick(3)) {
    case 0: return "start";
    case 1: return "end";
    default: return c.uniform(0.0, rod.length);
  }
}

json sceneJson(Choices& c) {
  json scene;
  scene["gravity"] = c.flag() ? vec(0.0, -9.81) : vec(c.uniform(-20, 20), c.uniform(-20, 20));
  scene["duration"] = c.uniform(0.001, kMaxDuration);
  scene["dt"] = c.uniform(kMinDt, 0.01);
  switch (c.pick(3)) {
    case 0: scene["adaptive"] = false; break;
    case 1: scene["adaptive"] = true; break;
    default: scene["adaptive"] = {{"tolerance", c.logUniform(1e-7, 1e-2)}};
  }
  scene["integrator"] = c.flag() ? "implicit-midpoint" : "semi-implicit";
  scene["fps"] = c.uniform(10.0, 1000.0);

  std::vector<RodInfo> rods(1 + c.pick(kMaxRods));
  json rodList = json::array();
  for (std::size_t i = 0; i < rods.size(); ++i)
    rodList.push_back(rodJson(c, i, rods[i], i > 0 ? &rods[i - 1] : nullptr));
  scene["rods"] = rodList;

  json forces = json::array();
  for (std::size_t k = c.pick(3); k > 0; --k) {
    const RodInfo& rod = rods[c.pick(rods.size())];
    json f = {{"rod", rod.name}, {"force", vec(c.uniform(-0.5, 0.5), c.uniform(-0.5, 0.5))}};
    if (c.flag()) f["type"] = "gust";
    else f["s"] = c.uniform(0.0, rod.length);
    if (c.flag()) {
      const double from = c.uniform(0.0, kMaxDuration);
      f["from"] = from;
      f["to"] = from + c.uniform(0.001, kMaxDuration);
    }
    forces.push_back(f);
  }
  if (!forces.empty()) scene["forces"] = forces;

  json constraints = json::array();
  for (std::size_t k = c.pick(3); k > 0; --k) {
    const std::size_t i = c.pick(rods.size());
    const RodInfo& rod = rods[i];
    json con = {{"rod", rod.name}};
    static constexpr const char* kContinuity[] = {"G0", "G1", "G2"};
    switch (c.pick(5)) {
      case 0:
        con["type"] = "position";
        con["s"] = abscissa(c, rod);
        break;
      case 1:
        con["type"] = "angle";
        con["s"] = abscissa(c, rod);
        break;
      case 2:
        con["type"] = "curvature";
        con["s"] = abscissa(c, rod);
        break;
      case 3:
        if (!rod.closed) continue;
        con["type"] = "loop";
        con["continuity"] = kContinuity[c.pick(3)];
        break;
      default: {
        // This rod's start glued to the previous rod's end, G0 or G1 (the drawn corner).
        if (!rod.startsAtPrevious) continue;
        con["type"] = "glue";
        con["s"] = "start";
        con["other"] = rods[i - 1].name;
        con["other_s"] = "end";
        con["continuity"] = kContinuity[c.pick(2)];
      }
    }
    constraints.push_back(con);
  }
  if (!constraints.empty()) scene["constraints"] = constraints;

  switch (c.pick(3)) {
    case 0: break;
    case 1: scene["ground"] = c.uniform(-0.5, 0.3); break;
    default: {
      json ground = {{"y", c.uniform(-0.5, 0.3)}, {"friction", c.uniform(0.0, 1.5)}};
      if (c.flag()) ground["normal"] = vec(c.uniform(-0.7, 0.7), c.uniform(0.3, 1.0));
      scene["ground"] = ground;
    }
  }
  json obstacles = json::array();
  for (std::size_t k = c.pick(3); k > 0; --k) {
    json o = {{"friction", c.uniform(0.0, 1.0)}};
    switch (c.pick(3)) {
      case 0:
        o["type"] = "circle";
        o["center"] = vec(c.uniform(-0.6, 0.6), c.uniform(-0.3, 0.6));
        o["radius"] = c.uniform(0.01, 0.2);
        break;
      case 1:
        o["type"] = "segment";
        o["a"] = vec(c.uniform(-0.6, 0.6), c.uniform(-0.3, 0.6));
        o["b"] = vec(c.uniform(-0.6, 0.6), c.uniform(-0.3, 0.6));
        break;
      default:
        o["type"] = "halfplane";
        o["point"] = vec(c.uniform(-0.6, 0.6), c.uniform(-0.3, 0.3));
        o["normal"] = vec(c.uniform(-1.0, 1.0), c.uniform(0.1, 1.0));
    }
    obstacles.push_back(o);
  }
  if (!obstacles.empty()) scene["obstacles"] = obstacles;
  if (c.flag())
    scene["contact"] = {{"radius", c.uniform(0.0, 0.01)},
                        {"margin", c.logUniform(1e-4, 1e-2)},
                        {"self", c.flag()},
                        {"rods", c.flag()},
                        {"friction", c.uniform(0.0, 1.0)}};
  return scene;
}

bool finite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Choices choices(data, size);
  const json generated = sceneJson(choices);
  // FUZZ_PRINT_SCENE=1: the scene an input makes, on stderr (to turn a finding into a file).
  if (std::getenv("FUZZ_PRINT_SCENE")) std::fprintf(stderr, "%s\n", generated.dump(1).c_str());
  sc::SceneDef scene;
  try {
    const auto doc = sc::JsonView::parseString(generated.dump(), "fuzz-scene.json");
    scene = sc::parseScene(doc.root());
  } catch (const sc::InputError&) {
    return 0;
  }
  sc::SimulationRecord record;
  try {
    sc::TrajectoryOptions options;
    options.samples = 8;
    record = sc::simulateScene(scene, options);
  } catch (const sc::InputError&) {
    return 0;
  } catch (const std::runtime_error& e) {
    // "simulation cannot continue ..." is an allowed end (physics/world.h).
    if (std::string(e.what()).find("cannot continue") == std::string::npos) throw;
    return 0;
  }
  // Frames at t = 0, every 1/fps and at the duration.
  if (record.frames.empty()) __builtin_trap();
  for (const auto& frame : record.frames) {
    if (!std::isfinite(frame.t) || frame.rods.size() != scene.rods.size()) __builtin_trap();
    for (const auto& rod : frame.rods) {
      for (const auto& p : rod.points)
        if (!p.allFinite()) __builtin_trap();
      if (!finite(rod.q) || !std::isfinite(rod.kinetic) || !std::isfinite(rod.elastic) ||
          !std::isfinite(rod.gravity))
        __builtin_trap();
    }
  }
  return 0;
}
