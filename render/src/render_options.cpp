#include "superclothoid/render/render_options.h"

#include <sstream>

#include "superclothoid/geometry/input_error.h"

namespace sc::render {
using namespace sc::geometry;

std::string_view renderBackendName(RenderBackend backend) {
  return backend == RenderBackend::Cairo ? "cairo" : "gl";
}

std::optional<RenderBackend> parseRenderBackend(std::string_view name) {
  if (name == "cairo") return RenderBackend::Cairo;
  if (name == "gl" || name == "opengl" || name == "osmesa") return RenderBackend::Gl;
  return std::nullopt;
}

Overlays parseOverlays(const std::string& list) {
  Overlays o;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty() || item == "none") continue;
    if (item == "nodes") o.nodes = true;
    else if (item == "comb") o.comb = true;
    else if (item == "ghost") o.ghost = true;
    else if (item == "contacts") o.contacts = true;
    else if (item == "all") o = {true, true, true, true};
    else
      throw InputError("render options", "overlay",
                       "unknown overlay \"" + item + "\" (expected nodes, comb, ghost, contacts)");
  }
  return o;
}

std::string RenderOptions::validate() const {
  auto fail = [](const std::string& field, const std::string& what) { return field + ": " + what; };
  constexpr int kMaxSide = 16384;  // px: Cairo's image surface limit is 32767; keep memory sane
  if (width < 0 || width > kMaxSide)
    return fail("width", "expected 0 (scene) or 1.." + std::to_string(kMaxSide));
  if (height < 0 || height > kMaxSide)
    return fail("height", "expected 0 (scene) or 1.." + std::to_string(kMaxSide));
  if ((width > 0) != (height > 0)) return fail("width", "give both width and height, or neither");
  if (fps && !(*fps > 0.0 && *fps <= 1000.0)) return fail("fps", "expected a number in (0, 1000]");
  if (threads < 0) return fail("threads", "expected >= 0 (0 = all cores)");
  if (!(curveTolerance > 0.0)) return fail("curve_tolerance", "expected a number > 0 (px)");
  if (!(defaultRodWidth > 0.0)) return fail("rod_width", "expected a number > 0 (px)");
  if (!(margin >= 0.0)) return fail("margin", "expected a number >= 0 (px)");
  if (pngCompression < 0 || pngCompression > 9) return fail("png_compression", "expected 0..9");
  if (!png && !svg && !pdf && !video)
    return fail("png", "nothing to write: enable png, svg, pdf or a video");
  if (video) {
    const std::string ext = video->extension().string();
    if (ext != ".mp4" && ext != ".mov" && ext != ".mkv" && ext != ".gif")
      return fail("video", "unknown video format \"" + ext + "\" (expected .mp4 or .gif)");
  }
  if (background) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*background, ec))
      return fail("background", "picture \"" + background->string() + "\" does not exist");
  }
  return "";
}

}  // namespace sc::render
