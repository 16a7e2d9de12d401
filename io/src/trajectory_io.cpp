// Trajectory files <-> Trajectory (trajectory_io.h; the format is docs/FORMATS.md).
#include "superclothoid/io/trajectory_io.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "json_parts.h"
#include "superclothoid/geometry/curves_file.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/limits.h"
#include "superclothoid/render/image.h"

namespace sc::io {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
namespace {

using json = nlohmann::json;

json vec(const Vec2& v) { return {v.x(), v.y()}; }

// A shape of the trajectory's scene (io/src/json_parts.h), its attachment's rod one of
// `rods` (the scene's).
Shape parseShape(const JsonView& v, const std::vector<RodStyle>& rods) {
  Shape sh = detail::parseShape(v);
  if (sh.attachment && std::none_of(rods.begin(), rods.end(), [&](const RodStyle& r) {
        return r.name == sh.attachment->rod;
      }))
    v.at("attachment")
        .at("rod")
        .fail("no rod named \"" + sh.attachment->rod + "\" in $.scene.rods");
  return sh;
}

RodStyle parseRodStyle(const JsonView& view) {
  view.requireObject();
  RodStyle r;
  r.name = view.string("name", "");
  r.model = view.string("model", "");
  if (auto e = view.find("elements")) r.elements = static_cast<int>(e->integer());
  if (auto l = view.find("length")) r.length = l->nonNegativeNumber();
  if (auto c = view.find("color")) {
    r.color = c->string();
    if (!detail::isColour(*r.color))
      c->fail("expected a colour \"#rrggbb\", got \"" + *r.color + "\"");
  }
  if (auto w = view.find("width")) r.width = w->positiveNumber();
  if (auto w = view.find("tip_width")) r.tipWidth = w->nonNegativeNumber();
  if (auto rc = view.find("rest_curve")) r.restCurve = parseCurve(*rc);
  if (auto p = view.find("paint")) r.paint = detail::parsePaint(*p);
  if (auto o = view.find("order")) r.order = detail::orderOf(*o);
  return r;
}

RodState parseRodState(const JsonView& view) {
  view.requireObject();
  RodState r;
  r.name = view.string("name", "");
  const JsonView points = view.at("points");
  r.points = points.points();
  if (r.points.size() < 2) points.fail("expected at least 2 points");
  if (auto c = view.find("curve")) r.curve = parseCurve(*c);
  if (auto c = view.find("contacts")) r.contacts = c->points();
  if (auto q = view.find("q")) r.q = q->numbers();
  if (auto e = view.find("energy")) {
    e->requireObject();
    r.kinetic = e->number("kinetic", 0.0);
    r.elastic = e->number("elastic", 0.0);
    r.gravity = e->number("gravity", 0.0);
  }
  return r;
}

}  // namespace

Trajectory parseTrajectory(const JsonView& root, const std::filesystem::path& baseDir) {
  root.requireObject();
  Trajectory tr;
  tr.source = root.source();
  const JsonView scene = root.at("scene");
  scene.requireObject();
  TrajectoryScene& s = tr.scene;
  if (auto p = scene.find("pixels_per_meter")) s.pixelsPerMeter = p->positiveNumber();
  if (auto w = scene.find("width")) s.width = w->nonNegativeNumber();
  if (auto h = scene.find("height")) s.height = h->nonNegativeNumber();
  if ((s.width > 0.0) != (s.height > 0.0))
    scene.fail("give both \"width\" and \"height\" (> 0), or neither");
  if (auto g = scene.find("gravity")) s.gravity = g->vec2();
  if (auto g = scene.find("ground")) {
    s.groundY = g->at("y").number();
    s.groundFriction = g->number("friction", 0.0);
  }
  if (auto obs = scene.find("obstacles"))
    for (const JsonView& o : obs->elements()) s.obstacles.push_back(detail::parseObstacle(o));
  if (auto f = scene.find("fps")) s.fps = f->positiveNumber();
  if (auto d = scene.find("duration")) s.duration = d->nonNegativeNumber();
  if (auto rods = scene.find("rods"))
    for (const JsonView& r : rods->elements()) s.rods.push_back(parseRodStyle(r));
  if (auto shapes = scene.find("shapes"))
    for (const JsonView& sh : shapes->elements()) s.shapes.push_back(parseShape(sh, s.rods));
  if (auto pc = scene.find("page_color")) s.pageColor = detail::optionalColour(*pc);
  if (auto render = scene.find("render")) {
    render->requireObject();
    if (auto bg = render->find("background")) {
      s.backgroundName = bg->string();
      std::filesystem::path p = *s.backgroundName;
      if (p.is_relative()) p = baseDir / p;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec))
        bg->fail("background picture \"" + p.string() + "\" does not exist");
      s.background = p;
    }
    if (auto st = render->find("style")) {
      st->requireObject();
      for (const auto& item : st->raw().items()) {
        if (item.value().is_string()) s.style[item.key()] = item.value().get<std::string>();
        else if (item.value().is_number()) s.style[item.key()] = item.value().get<double>();
      }
    }
    if (auto ph = render->find("photo")) {
      const PhotoHint hint = detail::parsePhotoHint(*ph);
      const JsonView parts = ph->at("parts");
      for (std::size_t i = 0; i < hint.parts.size(); ++i)
        if (std::none_of(s.rods.begin(), s.rods.end(),
                         [&](const RodStyle& r) { return r.name == hint.parts[i].rod; }))
          parts.at(i).at("rod").fail("no rod named \"" + hint.parts[i].rod + "\" in $.scene.rods");
      s.photo = loadPhoto(hint, baseDir, root.source(), ph->path());
    }
  }

  const JsonView frames = root.at("frames");
  if (frames.size() == 0) frames.fail("expected at least one frame");
  for (const JsonView& fv : frames.elements()) {
    fv.requireObject();
    TrajectoryFrame f;
    f.t = fv.at("t").number();
    if (!tr.frames.empty() && f.t < tr.frames.back().t)
      fv.at("t").fail("frame times must not decrease (previous " +
                      std::to_string(tr.frames.back().t) + ")");
    for (const JsonView& rv : fv.at("rods").elements()) f.rods.push_back(parseRodState(rv));
    tr.frames.push_back(std::move(f));
  }
  return tr;
}

Trajectory readTrajectoryFile(const std::filesystem::path& file) {
  const JsonView::Document doc = JsonView::parseFile(file);
  return parseTrajectory(doc.root(), file.parent_path());
}

json contactStatsToJson(const ContactStatsSink& stats) {
  json j;
  j["solves"] = stats.solves;
  j["contact_solves"] = stats.contactSolves;
  j["max_contacts"] = stats.maxContacts;
  j["newton_iterations"] = stats.newtonIterations;
  j["gauss_seidel_sweeps"] = stats.gaussSeidelSweeps;
  j["fallbacks"] = stats.fallbacks;
  j["unconverged"] = stats.unconverged;
  j["rejected"] = stats.rejected;
  // JSON has no inf or nan (nlohmann writes null): a residual that was not finite is said so.
  if (std::isfinite(stats.maxResidual)) j["max_residual"] = stats.maxResidual;
  else j["max_residual"] = "not finite";
  j["max_constraint_error"] = stats.maxConstraintError;
  return j;
}

json trajectoryToJson(const Trajectory& trajectory, const SimulationRecord& run,
                      const std::filesystem::path& fileDir) {
  const TrajectoryScene& s = trajectory.scene;
  json rods = json::array();
  for (const RodStyle& r : s.rods) {
    json j = {{"name", r.name}, {"model", r.model}, {"elements", r.elements}, {"length", r.length}};
    j["color"] = r.color ? json(*r.color) : json(nullptr);
    j["width"] = r.width ? json(*r.width) : json(nullptr);
    if (r.tipWidth) j["tip_width"] = *r.tipWidth;
    if (r.restCurve) j["rest_curve"] = toJson(*r.restCurve);
    if (r.paint) j["paint"] = detail::paintToJson(*r.paint);
    if (r.order) j["order"] = *r.order;
    rods.push_back(std::move(j));
  }
  json scene = {{"pixels_per_meter", s.pixelsPerMeter},
                {"width", s.width},
                {"height", s.height},
                {"gravity", vec(s.gravity)},
                {"fps", s.fps},
                {"duration", s.duration},
                {"rods", rods}};
  if (s.groundY) scene["ground"] = {{"y", *s.groundY}};
  if (!s.shapes.empty()) {
    json shapes = json::array();
    for (const Shape& sh : s.shapes) {
      json j = detail::shapeToJson(sh);
      shapes.push_back(std::move(j));
    }
    scene["shapes"] = std::move(shapes);
  }
  if (s.pageColor) scene["page_color"] = *s.pageColor;
  if (!s.obstacles.empty()) {
    json obstacles = json::array();
    for (const Obstacle& o : s.obstacles) obstacles.push_back(detail::obstacleToJson(o));
    scene["obstacles"] = std::move(obstacles);
  }
  // A photo not read from a file (a data: URI the pipeline has not written out) is left out.
  const bool photo = s.photo && !s.photo->photoFile.empty();
  if (s.backgroundName || !s.style.empty() || photo) {
    json render = json::object();
    if (s.backgroundName) render["background"] = *s.backgroundName;
    if (photo) render["photo"] = detail::photoHintToJson(photoHintOf(*s.photo, fileDir));
    if (!s.style.empty()) {
      json style = json::object();
      for (const auto& [key, value] : s.style)
        std::visit([&, &name = key](const auto& v) { style[name] = v; }, value);
      render["style"] = std::move(style);
    }
    scene["render"] = std::move(render);
  }

  json frames = json::array();
  for (const TrajectoryFrame& f : trajectory.frames) {
    json fr = json::array();
    for (const RodState& r : f.rods) {
      json points = json::array();
      for (const Vec2& p : r.points) points.push_back(vec(p));
      json j = {
          {"name", r.name},
          {"points", std::move(points)},
          {"q", r.q},
          {"energy", {{"kinetic", r.kinetic}, {"elastic", r.elastic}, {"gravity", r.gravity}}}};
      if (r.curve) j["curve"] = toJson(*r.curve);
      if (!r.contacts.empty()) {
        json contacts = json::array();
        for (const Vec2& p : r.contacts) contacts.push_back(vec(p));
        j["contacts"] = std::move(contacts);
      }
      fr.push_back(std::move(j));
    }
    frames.push_back({{"t", f.t}, {"rods", std::move(fr)}});
  }

  const WorldStats& st = run.stats;
  json stats = {{"steps", st.steps},      {"retries", st.retries},
                {"cpu_s", st.cpuSeconds}, {"min_step", st.minStep},
                {"max_step", st.maxStep}, {"frames", trajectory.frames.size()},
                {"notes", run.notes}};
  // The implicit midpoint's work (docs/DESIGN.md, Time stepping); zero under semi-implicit.
  stats["newton_iterations"] = st.newtonIterations;
  stats["semi_implicit_fallbacks"] = st.semiImplicitFallbacks;
  stats["energy_fallbacks"] = st.energyFallbacks;
  stats["energy_projections"] = st.energyProjections;
  if (run.contactStats) stats["contact"] = contactStatsToJson(*run.contactStats);
  stats["attempts"] = st.attempts;
  // A run that stopped early (the time limit, a step that cannot succeed) says so here and
  // in the notes; its frames end where it stopped.
  stats["complete"] = run.complete;
  if (!run.complete) stats["stopped"] = run.stopped;
  return {{"scene", std::move(scene)}, {"frames", std::move(frames)}, {"stats", std::move(stats)}};
}

std::shared_ptr<const PhotoLayer> loadPhoto(const PhotoHint& hint,
                                            const std::filesystem::path& baseDir,
                                            const std::string& source, const std::string& where) {
  auto layer = std::make_shared<PhotoLayer>();
  auto read = [&](const std::string& name, const std::string& key) {
    std::filesystem::path file = name;
    if (file.is_relative()) file = baseDir / file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
      throw InputError(source, where + "." + key,
                       "the picture \"" + file.string() + "\" does not exist");
    try {
      return std::make_pair(std::filesystem::absolute(file).lexically_normal(),
                            std::make_shared<const Image>(readImage(file)));
    } catch (const InputError& e) {
      throw InputError(source, where + "." + key, e.what());
    }
  };
  std::tie(layer->photoFile, layer->photo) = read(hint.image, "image");
  if (layer->photo->width <= 0 || layer->photo->height <= 0)
    throw InputError(source, where + ".image", "the picture is empty");
  if (hint.cleanPlate) {
    std::tie(layer->cleanPlateFile, layer->cleanPlate) = read(*hint.cleanPlate, "clean_plate");
    if (layer->cleanPlate->width != layer->photo->width ||
        layer->cleanPlate->height != layer->photo->height)
      throw InputError(source, where + ".clean_plate",
                       "the clean plate must have the photo's size (" +
                           std::to_string(layer->photo->width) + "x" +
                           std::to_string(layer->photo->height) + " px)");
  }
  layer->min = hint.min;
  layer->max = hint.max;
  layer->falloff = hint.falloff;
  for (const PhotoHint::Part& p : hint.parts) layer->parts.push_back({p.rod, p.width});
  return layer;
}

}  // namespace sc::io
