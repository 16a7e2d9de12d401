// A drawing with a photograph (docs/DESIGN.md, 9, a drawing with a photograph): the <image> (a file beside the SVG or a
// data: URI) becomes the frames' photo, the strokes traced over it rods that are not drawn;
// frame 1 of `animate` is the photo at the output size.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/io/trajectory_io.h"
#include "superclothoid/pipeline/animate.h"
#include "superclothoid/render/frame_renderer.h"
#include "superclothoid/render/image.h"
#include "superclothoid/render/photo.h"
#include "superclothoid/render/sequence.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::pipeline;
using namespace sc::render;
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("sc_photo_svg_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A 120 x 80 photo of smooth colour stripes.
Image stripes() {
  Image im(120, 80);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(std::lround(128 + 90 * std::sin(x / 3.0)));
      p[1] = static_cast<std::uint8_t>(std::lround(128 + 90 * std::cos(y / 4.0)));
      p[2] = 128;
      p[3] = 255;
    }
  return im;
}

std::string photoSvg(const std::string& href) {
  return R"(<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"
     width="120" height="80" viewBox="0 0 120 80">
  <image x="0" y="0" width="120" height="80" preserveAspectRatio="none" xlink:href=")" +
         href + R"("/>
  <path id="tail" d="M 20 40 C 50 35 80 30 100 20" fill="none" stroke="#ff0000" stroke-width="4"/>
</svg>)";
}

TEST(PhotoSvg, FrameOneIsThePhotoAndTheTracedStrokeIsNotDrawn) {
  const fs::path dir = tempDir("file");
  writePng(dir / "photo.png", stripes());
  std::ofstream(dir / "photo.svg") << photoSvg("photo.png");
  AnimateOptions options;
  options.input = dir / "photo.svg";
  options.outputDir = dir / "out";
  options.duration = 0.2;
  options.video = false;
  options.width = 240;  // twice the page
  options.height = 160;
  const AnimateResult result = runAnimate(options);
  EXPECT_TRUE(std::any_of(result.notes.begin(), result.notes.end(), [](const std::string& n) {
    return n.find("photo 120x80 px with 1 traced parts") != std::string::npos;
  }));
  const Image frame = readPng(options.outputDir / "frame_0001.png");
  // The photo at the output size, drawn as the renderer draws a picture.
  FrameDrawing d;
  d.width = 240;
  d.height = 160;
  d.picture = std::make_shared<Image>(stripes());
  d.pictureMax = {240.0, 160.0};
  CairoRenderer cairo;
  const Image photo = cairo.render(d);
  constexpr double kMinPsnr = 40.0;  // dB, issue 17: frame 1 equals the photo (no red stroke)
  EXPECT_GE(psnr(photo, frame), kMinPsnr);
}

// `animate photo.png --trace strokes.svg` is the SVG with the <image> fitted to its page:
// the same notes, and frame 1 the same picture (both the photo, the traced stroke not drawn).
TEST(PhotoSvg, APhotographWithATracingIsTheSvgWithItsImage) {
  const fs::path dir = tempDir("trace");
  writePng(dir / "photo.png", stripes());
  std::ofstream(dir / "photo.svg") << photoSvg("photo.png");
  std::ofstream(dir / "trace.svg")
      << R"(<svg xmlns="http://www.w3.org/2000/svg" width="120" height="80" viewBox="0 0 120 80">
  <path id="tail" d="M 20 40 C 50 35 80 30 100 20" fill="none" stroke="#ff0000" stroke-width="4"/>
</svg>)";
  AnimateOptions options;
  options.duration = 0.1;
  options.video = false;
  options.width = 120;
  options.height = 80;
  options.input = dir / "photo.svg";
  options.outputDir = dir / "svg";
  const AnimateResult fromSvg = runAnimate(options);
  options.input = dir / "photo.png";
  options.trace = dir / "trace.svg";
  options.outputDir = dir / "png";
  const AnimateResult fromPhoto = runAnimate(options);
  EXPECT_TRUE(std::any_of(fromPhoto.notes.begin(), fromPhoto.notes.end(), [](const std::string& n) {
    return n.find("photo 120x80 px with 1 traced parts") != std::string::npos;
  }));
  EXPECT_EQ(fromPhoto.frames, fromSvg.frames);
  // The same scene, the same photo: the same pixels up to the rasteriser's rounding.
  constexpr double kMinPsnr = 60.0;  // dB
  for (const char* frame : {"frame_0001.png", "frame_0004.png"})
    EXPECT_GE(psnr(readPng(dir / "svg" / frame), readPng(dir / "png" / frame)), kMinPsnr) << frame;
  // A photograph without a tracing, and a tracing over something else, are refused by name.
  options.trace.clear();
  EXPECT_THROW(runAnimate(options), InputError);
  options.input = dir / "photo.svg";
  options.trace = dir / "trace.svg";
  EXPECT_THROW(runAnimate(options), InputError);
}

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// The photo carried in the files (docs/FORMATS.md, render.photo): the scene.json that animate
// writes, simulated and rendered (`superclothoid simulate` + `render`), and animate's own
// trajectory.json rendered (`superclothoid render`), give animate's frames.
TEST(PhotoSvg, SceneAndTrajectoryFilesCarryThePhoto) {
  const fs::path dir = tempDir("files");
  writePng(dir / "photo.png", stripes());
  Image plate = stripes();  // a clean plate: the photo with a darker top half
  for (int y = 0; y < plate.height / 2; ++y)
    for (int x = 0; x < plate.width; ++x) plate.pixel(x, y)[2] = 40;
  writePng(dir / "plate.png", plate);
  std::string svg = photoSvg("photo.png");
  svg.insert(svg.find("  <path"),
             R"(  <image data-role="clean-plate" x="0" y="0" width="120" height="80" )"
             R"(preserveAspectRatio="none" xlink:href="plate.png"/>
)");
  std::ofstream(dir / "photo.svg") << svg;
  // A gust across the tail (3 x its weight per length) so that it moves visibly.
  std::ofstream(dir / "scene.json") << R"({"sketch": "photo.svg", "duration": 0.8,
    "gust": {"strength": 3.0, "direction": [0.0, 1.0], "from": 0.05, "to": 0.6}})";
  AnimateOptions options;
  options.input = dir / "scene.json";
  options.outputDir = dir / "animate";
  options.video = false;
  options.width = 240;
  options.height = 160;
  const AnimateResult animated = runAnimate(options);
  ASSERT_GT(animated.frames, 20);

  // Both files name the pictures relative to their folder, and the part with its width.
  for (const char* file : {"scene.json", "trajectory.json"}) {
    const nlohmann::json j = readJson(options.outputDir / file);
    const nlohmann::json& photo =
        file[0] == 's' ? j.at("render").at("photo") : j.at("scene").at("render").at("photo");
    EXPECT_EQ(photo.at("image"), "../photo.png") << file;
    EXPECT_EQ(photo.at("clean_plate"), "../plate.png") << file;
    ASSERT_EQ(photo.at("parts").size(), 1u) << file;
    EXPECT_EQ(photo.at("parts")[0].at("width"), 4.0) << file;
    EXPECT_EQ(photo.at("max"), nlohmann::json::array({120.0, 80.0})) << file;
  }

  // simulate DIR/scene.json -o SIM/trajectory.json; render it.
  const SceneDef scene = io::loadScene(options.outputDir / "scene.json");
  TrajectoryOptions trajectoryOptions;
  trajectoryOptions.samples = options.samples;
  const SimulationRecord record = simulateScene(scene, trajectoryOptions);
  const Trajectory simulated = trajectoryOf(scene, record, options.outputDir);
  fs::create_directories(dir / "sim");
  writeFileAtomically(dir / "sim" / "trajectory.json",
                      io::trajectoryToJson(simulated, record, dir / "sim").dump() + "\n");
  EXPECT_EQ(readJson(dir / "sim" / "trajectory.json")["scene"]["render"]["photo"]["image"],
            "../photo.png");
  RenderOptions render;
  render.width = options.width;
  render.height = options.height;
  const SequenceResult fromScene =
      renderSequence(io::readTrajectoryFile(dir / "sim" / "trajectory.json"), render, dir / "r1");
  // render DIR/trajectory.json.
  const SequenceResult fromTrajectory = renderSequence(
      io::readTrajectoryFile(options.outputDir / "trajectory.json"), render, dir / "r2");
  ASSERT_EQ(fromScene.frames, animated.frames);
  ASSERT_EQ(fromTrajectory.frames, animated.frames);
  // The same run of the same scene (the files carry every number to round-trip precision) and
  // the same photo: the same pixels but for rounding; 50 dB is an RMS error of 0.8 levels.
  constexpr double kMinPsnr = 50.0;  // dB
  const Image first = readPng(options.outputDir / "frame_0001.png");
  int moved = 0;  // the largest change of a channel against frame 1, levels
  for (int i = 0; i < animated.frames; i += 4) {
    const std::string name = frameFileName(i, "png");
    const Image a = readPng(options.outputDir / name);
    EXPECT_GE(psnr(a, readPng(dir / "r1" / name)), kMinPsnr) << name;
    EXPECT_GE(psnr(a, readPng(dir / "r2" / name)), kMinPsnr) << name;
    for (std::size_t k = 0; k < a.rgba.size(); ++k)
      moved = std::max(moved, std::abs(int(a.rgba[k]) - int(first.rgba[k])));
  }
  // Not vacuous: the tail moved (the clean plate's blue differs from the photo's by 88 levels
  // where the tail was; the stripes by up to 180 across a few px).
  constexpr int kMovedLevels = 40;
  EXPECT_GE(moved, kMovedLevels);
}

// A trajectory whose photo names a rod it does not have, or a file that is not there, is
// refused with the JSON path.
TEST(PhotoSvg, ATrajectorysPhotoIsChecked) {
  const fs::path dir = tempDir("bad");
  writePng(dir / "photo.png", stripes());
  const std::string base = R"({"scene": {"rods": [{"name": "tail"}], "render": {"photo": {
      "image": "IMAGE", "min": [0, 0], "max": [120, 80], "parts": [{"rod": "ROD", "width": 4}]}}},
    "frames": [{"t": 0, "rods": [{"name": "tail", "points": [[0, 0], [0.1, 0]]}]}]})";
  auto parse = [&](const std::string& image, const std::string& rod) {
    std::string text = base;
    text.replace(text.find("IMAGE"), 5, image);
    text.replace(text.find("ROD"), 3, rod);
    const JsonView::Document doc = JsonView::parseString(text, "t.json");
    return io::parseTrajectory(doc.root(), dir);
  };
  const Trajectory ok = parse("photo.png", "tail");
  ASSERT_TRUE(ok.scene.photo);
  EXPECT_EQ(ok.scene.photo->photo->width, 120);
  EXPECT_EQ(ok.scene.photo->parts.at(0).width, 4.0);
  for (const auto& [image, rod, what] :
       {std::tuple<std::string, std::string, std::string>{"photo.png", "tip", "parts[0].rod"},
        {"nowhere.png", "tail", "photo.image"}}) {
    try {
      parse(image, rod);
      ADD_FAILURE() << "refused: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

TEST(PhotoSvg, DataUriPhotoAndMissingFileNamed) {
  const fs::path dir = tempDir("data");
  // The PNG as a base64 data: URI.
  writePng(dir / "p.png", stripes());
  std::ifstream in(dir / "p.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    b64 += kAlphabet[(v >> 18) & 63];
    b64 += kAlphabet[(v >> 12) & 63];
    b64 += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    b64 += i + 2 < bytes.size() ? kAlphabet[v & 63] : '=';
  }
  fs::remove(dir / "p.png");
  std::ofstream(dir / "inline.svg") << photoSvg("data:image/png;base64," + b64);
  AnimateOptions options;
  options.input = dir / "inline.svg";
  options.outputDir = dir / "out";
  options.duration = 0.1;
  options.video = false;
  const AnimateResult result = runAnimate(options);
  EXPECT_GT(result.frames, 0);
  // The decoded picture is written beside scene.json, which names it (docs/FORMATS.md).
  EXPECT_EQ(readJson(options.outputDir / "scene.json")["render"]["photo"]["image"], "photo.png");
  EXPECT_EQ(psnr(readPng(options.outputDir / "photo.png"), stripes()),
            std::numeric_limits<double>::infinity());

  std::ofstream(dir / "missing.svg") << photoSvg("nowhere.png");
  options.input = dir / "missing.svg";
  try {
    runAnimate(options);
    FAIL() << "a missing picture must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("image"), std::string::npos) << e.what();
  }
}

// The bundled photographs (samples/README.md): each animates with its traced parts held where
// the tracing starts, and frame 1 is the photo.
TEST(PhotoSvg, TheBundledPhotoSamplesAnimate) {
  struct Sample {
    const char* scene;
    const char* picture;
    int parts, width, height;
  };
  for (const Sample& sample : {Sample{"chelsea.json", "chelsea.png", 5, 451, 300},
                               Sample{"astronaut.json", "astronaut.png", 2, 512, 512}}) {
    const fs::path dir = fs::path(SUPERCLOTHOID_SOURCE_DIR) / "samples" / "photos";
    AnimateOptions options;
    options.input = dir / sample.scene;
    options.outputDir = tempDir(std::string("sample_") + sample.scene);
    options.duration = 0.1;
    options.video = false;
    options.width = sample.width;  // the photo's own size
    options.height = sample.height;
    const AnimateResult result = runAnimate(options);
    const std::string note = "photo " + std::to_string(sample.width) + "x" +
                             std::to_string(sample.height) + " px with " +
                             std::to_string(sample.parts) + " traced parts";
    EXPECT_TRUE(std::any_of(result.notes.begin(), result.notes.end(), [&](const std::string& n) {
      return n.find(note) != std::string::npos;
    })) << sample.scene;
    const auto held = std::count_if(result.notes.begin(), result.notes.end(), [](const auto& n) {
      return n.find("traced over the photo: held where the tracing starts") != std::string::npos;
    });
    EXPECT_EQ(held, sample.parts) << sample.scene;
    FrameDrawing d;
    d.width = sample.width;
    d.height = sample.height;
    d.picture = std::make_shared<Image>(readImage(dir / sample.picture));
    d.pictureMax = {double(sample.width), double(sample.height)};
    CairoRenderer cairo;
    constexpr double kMinPsnr = 40.0;  // dB, issue 17: frame 1 equals the photo
    EXPECT_GE(psnr(cairo.render(d), readPng(options.outputDir / "frame_0001.png")), kMinPsnr)
        << sample.scene;
  }
}

}  // namespace
}  // namespace sc
