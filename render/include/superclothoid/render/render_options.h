#pragma once
// What a user configures about rendering, with defaults and units; validated once with
// RenderOptions::validate (the first problem, naming the field; the caller reports it).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace sc::render {

enum class RenderBackend { Cairo, Gl };
std::string_view renderBackendName(RenderBackend backend);  // "cairo", "gl"
std::optional<RenderBackend> parseRenderBackend(std::string_view name);

// Optional drawings over the rods.
struct Overlays {
  bool nodes = false;     // element nodes as dots
  bool comb = false;      // curvature comb (normal hairs of length proportional to curvature)
  bool ghost = false;     // the rest shape ("rest_curve") or else the first frame, faded
  bool contacts = false;  // contact points
};
// "nodes,comb,ghost,contacts" (any subset, "none" or "" for none, "all"); throws InputError.
Overlays parseOverlays(const std::string& list);

struct RenderOptions {
  int width = 0;  // canvas px; 0 = the scene's (or derived) canvas
  int height = 0;
  RenderBackend backend = RenderBackend::Cairo;
  std::optional<double> fps;  // output frames per second; unset = the recorded frames
  std::optional<std::filesystem::path> background;  // overrides the scene's picture (PNG)
  Overlays overlays;
  bool taper = true;             // honour the rods' tip_width
  int threads = 0;               // worker threads; 0 = all cores
  bool png = true;               // write frame_NNNN.png
  bool svg = false;              // also frame_NNNN.svg (Cairo SVG surface)
  bool pdf = false;              // also frame_NNNN.pdf
  double curveTolerance = 0.05;  // px: Bezier conversion of exact curves
  double defaultRodWidth = 4.0;  // px, rods without "width"
  double margin = 40.0;          // px around the frames' box when the canvas is derived
  std::uint32_t backgroundColor = 0xffffffff;  // ARGB, under the picture
  int pngCompression =
      1;  // 0..9: 1 fastest (run-length, libdeflate 1 for photos), 0 stored, 2..9 libdeflate levels (encodePng)
  // The video encoded from memory while the frames render (raw pixels through a pipe to
  // ffmpeg, in order; no PNG is read back), written to a temporary file beside it and renamed
  // when complete: .mp4 (H.264 yuv420p) or .gif. Unset: no video.
  std::optional<std::filesystem::path> video;
  std::string ffmpeg = "ffmpeg";  // the encoder program (tests put a failing one here)

  // Empty when valid, else the first problem, naming the field ("width: expected ...").
  std::string validate() const;
};

}  // namespace sc::render
