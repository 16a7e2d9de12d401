// runAnimate: the stages in order, handing typed values to each other (animate.h).
#include "superclothoid/pipeline/animate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "stage_clock.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/io/trajectory_io.h"
#include "superclothoid/render/image.h"
#include "superclothoid/render/render_options.h"
#include "superclothoid/render/sequence.h"

namespace sc::pipeline {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;
namespace {

using detail::Clock;
using detail::since;

}  // namespace

Trajectory trajectoryOf(const SceneDef& scene, const SimulationRecord& run,
                        const std::filesystem::path& baseDir,
                        std::shared_ptr<const PhotoLayer> photo) {
  Trajectory tr;
  tr.source = scene.source;
  TrajectoryScene& s = tr.scene;
  s.pixelsPerMeter = scene.pixelsPerMeter;
  s.width = scene.width;
  s.height = scene.height;
  s.gravity = scene.gravity;
  s.fps = scene.fps;
  // An incomplete run ends at its last recorded frame: nothing is drawn past it.
  s.duration = run.complete || run.frames.empty() ? scene.duration : run.frames.back().t;
  s.obstacles = scene.obstacles;
  if (scene.ground) {
    if (!scene.ground->normal) {
      s.groundY = scene.ground->y;
    } else {
      // An inclined ground is drawn as the half-plane it is.
      Obstacle incline;
      incline.kind = Obstacle::Kind::HalfPlane;
      incline.a = Vec2(0.0, scene.ground->y);
      incline.normal = scene.ground->normal->normalized();
      incline.friction = scene.ground->friction;
      s.obstacles.push_back(incline);
    }
  }
  for (std::size_t i = 0; i < run.rods.size(); ++i) {
    const RodSummary& rod = run.rods[i];
    RodStyle style;
    style.name = rod.name;
    style.model = std::string(rodModelName(rod.model));
    style.elements = static_cast<int>(rod.elements);
    style.length = rod.length;
    if (i < scene.rods.size() && !scene.rods[i].color.empty()) style.color = scene.rods[i].color;
    if (i < scene.rods.size() && scene.rods[i].width > 0.0) style.width = scene.rods[i].width;
    if (i < scene.rods.size()) {
      style.paint = scene.rods[i].paint;
      style.order = scene.rods[i].order;
    }
    s.rods.push_back(std::move(style));
  }
  if (scene.render.background) {
    // Written as an absolute path: the trajectory file may live in another folder.
    const std::filesystem::path p = *scene.render.background;
    s.background = std::filesystem::absolute(p.is_relative() ? baseDir / p : p);
    s.backgroundName = s.background->string();
  }
  s.style = scene.render.style;
  s.shapes = scene.render.shapes;
  s.pageColor = scene.render.pageColor;
  if (photo) s.photo = std::move(photo);
  else if (scene.render.photo)
    s.photo = io::loadPhoto(*scene.render.photo, baseDir, scene.source, "$.render.photo");
  for (const FrameRecord& frame : run.frames) {
    TrajectoryFrame f;
    f.t = frame.t;
    for (std::size_t i = 0; i < frame.rods.size(); ++i) {
      const RodFrame& r = frame.rods[i];
      RodState state;
      state.name = run.rods.at(i).name;
      state.points = r.points;
      state.q = r.q;
      // The exact curve, so that the renderer places attached shapes and draws the rod from
      // it rather than from the samples (when the built rod is the defined curve).
      if (i < scene.rods.size() && scene.rods[i].curve &&
          scene.rods[i].curve->generalizedCount() == r.q.size()) {
        AngleBasisCurve c = *scene.rods[i].curve;
        c.setGeneralizedCoordinates(
            Eigen::Map<const Eigen::VectorXd>(r.q.data(), static_cast<Eigen::Index>(r.q.size())));
        state.curve = std::move(c);
      }
      state.kinetic = r.kinetic;
      state.elastic = r.elastic;
      state.gravity = r.gravity;
      f.rods.push_back(std::move(state));
    }
    tr.frames.push_back(std::move(f));
  }
  return tr;
}

AnimateResult runAnimate(const AnimateOptions& options,
                         const std::function<void(const StageReport&)>& log,
                         const std::function<void(int, int)>& progress) {
  AnimateResult result;
  auto report = [&](const StageReport& stage) {
    result.stages.push_back(stage);
    if (log) log(stage);
  };
  std::vector<StageReport> fitStages;
  std::shared_ptr<const PhotoLayer> photo;  // a drawing with a photograph (docs/DESIGN.md 9)
  SceneDef scene = assembleScene(options, result.notes, fitStages, &result.details, &photo);
  const bool drawing = !fitStages.empty();  // a sketch was fitted
  for (const StageReport& s : fitStages) report(s);

  if (const std::string why = checkRunLimits(scene, options.samples, options.limits); !why.empty())
    throw InputError(scene.source, "", why.substr(why.find(": ") + 2));
  for (const int side : {options.width, options.height})
    if (side > options.limits.imageSide)
      throw InputError("--width/--height", "",
                       std::to_string(side) + " px is past the limit of " +
                           std::to_string(options.limits.imageSide) + " px per side");
  const bool canEncode = options.video && ffmpegAvailable();
  if (!options.frames && !canEncode)
    throw InputError("--no-frames", "",
                     options.video ? "ffmpeg is not installed: nothing would be written"
                                   : "with --no-video nothing would be written");
  {
    std::error_code ec;
    std::filesystem::create_directories(options.outputDir, ec);
    if (ec)
      throw InputError(options.outputDir.string(), "",
                       "cannot create the output folder: " + ec.message());
  }
  const std::filesystem::path incompleteMarker = options.outputDir / "INCOMPLETE";
  std::filesystem::remove(incompleteMarker);  // of an earlier run
  if (!photo && scene.render.photo)           // a scene that names its photo (render.photo)
    photo = io::loadPhoto(*scene.render.photo, options.input.parent_path(), scene.source,
                          "$.render.photo");
  if (photo && photo->photoFile.empty()) {
    // A photo from a data: URI: its pictures are written beside scene.json, so that the scene
    // and trajectory files can name them (docs/FORMATS.md, render.photo).
    auto layer = std::make_shared<PhotoLayer>(*photo);
    layer->photoFile = std::filesystem::absolute(options.outputDir / "photo.png");
    writePng(layer->photoFile, *layer->photo);
    if (layer->cleanPlate && layer->cleanPlateFile.empty()) {
      layer->cleanPlateFile = std::filesystem::absolute(options.outputDir / "clean_plate.png");
      writePng(layer->cleanPlateFile, *layer->cleanPlate);
    }
    scene.render.photo = io::photoHintOf(*layer, {});
    photo = std::move(layer);
  }
  {
    // scene.json lives in the output folder: a relative picture is written as an absolute path;
    // the photo's files relative to the folder.
    SceneDef written = scene;
    if (photo) written.render.photo = io::photoHintOf(*photo, options.outputDir);
    if (written.render.background &&
        std::filesystem::path(*written.render.background).is_relative())
      written.render.background =
          std::filesystem::absolute(options.input.parent_path() / *written.render.background)
              .string();
    writeFileAtomically(options.outputDir / "scene.json", io::sceneToJson(written).dump(2) + "\n");
  }

  // Simulate (inverse statics happens as the rods are built: RestShape::InverseStatics).
  const auto simStart = Clock::now();
  TrajectoryOptions trajectoryOptions;
  trajectoryOptions.samples = options.samples;
  trajectoryOptions.limits = options.limits;
  trajectoryOptions.timeLimit = options.timeLimit;
  trajectoryOptions.keepPartial = true;
  trajectoryOptions.progress = options.simulateProgress;
  const SimulationRecord record = simulateScene(scene, trajectoryOptions);
  result.complete = record.complete;
  result.stopped = record.stopped;
  if (!record.complete)
    writeFileAtomically(incompleteMarker,
                        "This folder holds an incomplete run: " + record.stopped + "\n");
  for (const std::string& note : record.notes) result.notes.push_back(note);
  Trajectory trajectory = trajectoryOf(scene, record, options.input.parent_path(), photo);
  writeFileAtomically(options.outputDir / "trajectory.json",
                      io::trajectoryToJson(trajectory, record, options.outputDir).dump() + "\n");
  {
    std::ostringstream os;
    os << scene.rods.size() << " rods, " << scene.duration << " s: " << record.stats.steps
       << " steps, " << record.stats.retries << " retries, " << record.stats.cpuSeconds << " s CPU";
    report({"simulate", since(simStart), os.str()});
  }

  // Render.
  const auto renderStart = Clock::now();
  if (trajectory.scene.background) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*trajectory.scene.background, ec))
      throw InputError(
          scene.source, "$.render.background",
          "background picture \"" + trajectory.scene.background->string() + "\" does not exist");
  }
  RenderOptions renderOptions;
  const auto backend = parseRenderBackend(options.backend);
  if (!backend) throw InputError("--backend", "", "expected cairo or gl, got " + options.backend);
  renderOptions.backend = *backend;
  renderOptions.width = options.width;
  renderOptions.height = options.height;
  if (drawing && options.width <= 0 && options.height <= 0 && scene.width > 0 && scene.height > 0 &&
      options.longSide > 0) {
    // A drawing's frames follow its page's aspect ratio, the longer side options.longSide.
    const double k = options.longSide / std::max(scene.width, scene.height);
    renderOptions.width = std::max(1, static_cast<int>(std::lround(scene.width * k)));
    renderOptions.height = std::max(1, static_cast<int>(std::lround(scene.height * k)));
  }
  renderOptions.fps = scene.fps;
  // The MP4 is encoded from memory while the frames render (raw pixels piped to ffmpeg),
  // through a temporary file renamed when complete (render/sequence.h).
  // An incomplete run gets its frames and no video: the previous video stays (see INCOMPLETE).
  renderOptions.png = options.frames || !record.complete;
  const bool encode = canEncode && record.complete;
  if (encode) renderOptions.video = options.outputDir / "animation.mp4";
  const SequenceResult frames =
      renderSequence(trajectory, renderOptions, options.outputDir, [&](int done, int total) {
        if (progress) progress(done, total);
      });
  result.frames = frames.frames;
  {
    std::ostringstream os;
    os << frames.frames << " frames " << frames.width << "x" << frames.height << " ("
       << options.backend << (options.frames ? "" : ", no frame files") << ")";
    report({"render", since(renderStart), os.str()});
  }
  if (options.video && !record.complete)
    report(
        {"video", 0.0, "skipped: the run is incomplete (see " + incompleteMarker.string() + ")"});
  else if (options.video && !encode)
    report({"video", 0.0, "skipped: ffmpeg is not installed (frames are in the folder)"});
  if (encode) {
    result.video = frames.video;
    report({"video", frames.videoSeconds, frames.video.string() + " (encoded while rendering)"});
  }
  return result;
}

}  // namespace sc::pipeline
