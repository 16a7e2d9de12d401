#pragma once
// Helpers for the render tests: one-rod trajectories, ink masks, distances to a curve.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "superclothoid/geometry/curve.h"
#include "superclothoid/render/frame_renderer.h"
#include "superclothoid/render/trajectory.h"

namespace sc::test {
using namespace sc::geometry;
using namespace sc::render;

constexpr double kPpm = 1000.0;  // px per metre of the test scenes

// A scene with one frame holding `curves` (world metres) drawn black on white.
inline Trajectory singleFrame(const std::vector<AngleBasisCurve>& curves, int width, int height,
                              double rodWidth, bool exactCurve, std::size_t samples = 80) {
  Trajectory tr;
  tr.source = "<test>";
  tr.scene.pixelsPerMeter = kPpm;
  tr.scene.width = width;
  tr.scene.height = height;
  TrajectoryFrame f;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    RodStyle style;
    style.name = "rod" + std::to_string(i);
    style.color = "#000000";
    style.width = rodWidth;
    tr.scene.rods.push_back(style);
    RodState rod;
    rod.name = style.name;
    rod.points = curves[i].sample(samples);
    if (exactCurve) rod.curve = curves[i];
    f.rods.push_back(rod);
  }
  tr.frames.push_back(f);
  return tr;
}

// World -> pixels, written out independently of CanvasMapping: x * ppm, H - y * ppm.
inline Vec2 toPixels(const Vec2& w, double height) { return {w.x() * kPpm, height - w.y() * kPpm}; }

// Dense pixel polyline of the curve (spacing ~0.05 px, far below the tolerances).
inline std::vector<Vec2> densePixels(const AngleBasisCurve& c, double height) {
  const std::size_t n = static_cast<std::size_t>(c.length() * kPpm / 0.05) + 2;
  std::vector<Vec2> out;
  for (const Vec2& p : c.sample(n)) out.push_back(toPixels(p, height));
  return out;
}

// How far each pixel centre is from a polyline, via a brute-force pass over a coarse grid.
inline std::vector<double> distanceField(const std::vector<Vec2>& pts, int w, int h) {
  std::vector<double> d(static_cast<std::size_t>(w) * h, 1e30);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], b = pts[i + 1];
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - 12)));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + 12)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - 12)));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + 12)));
    const Vec2 ab = b - a;
    const double len2 = std::max(ab.squaredNorm(), 1e-30);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Vec2 p(x + 0.5, y + 0.5);
        const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
        double& cell = d[static_cast<std::size_t>(y) * w + x];
        cell = std::min(cell, (p - (a + t * ab)).norm());
      }
  }
  return d;
}

// Ink: a pixel that differs from the white background by at least `threshold` in a channel.
inline bool inked(const Image& img, int x, int y, int threshold = 128) {
  const std::uint8_t* p = img.pixel(x, y);
  return 255 - std::min({p[0], p[1], p[2]}) >= threshold;
}
inline bool background(const Image& img, int x, int y) {
  const std::uint8_t* p = img.pixel(x, y);
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

// Intersection over union of the inked pixels (threshold 64) of two pictures of one size:
// the cross-backend agreement metric.
inline double inkIoU(const Image& a, const Image& b) {
  int both = 0, either = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const bool ia = inked(a, x, y, 64), ib = inked(b, x, y, 64);
      both += ia && ib;
      either += ia || ib;
    }
  return either ? static_cast<double>(both) / either : 1.0;
}

inline std::filesystem::path freshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sc_render_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace sc::test
