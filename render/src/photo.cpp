// Photographs with moving parts (render/photo.h; docs/DESIGN.md, 10, photographs).
#include "superclothoid/render/photo.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include <Eigen/Sparse>

#include "superclothoid/geometry/input_error.h"
#include "superclothoid/render/frame_renderer.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

// Samples along a part's centreline: spacing about kSpacing photo px, within [kMin, kMax]
// segments (the piecewise-linear ribbon is within kappa h^2 / 8 of the curve, h the spacing:
// 0.02 px for a whisker of radius 100 px).
constexpr double kSpacing = 4.0;
constexpr int kMinSegments = 8, kMaxSegments = 128;

struct Centreline {
  std::vector<Vec2> points;    // canvas px, n + 1 samples uniform in arc length
  std::vector<Vec2> tangents;  // unit, canvas px (y down)
};

// The rod of a frame by name (nullptr when absent).
const RodState* rodNamed(const TrajectoryFrame& frame, const std::string& name) {
  for (const RodState& r : frame.rods)
    if (r.name == name) return &r;
  return nullptr;
}

// n + 1 samples uniform in arc length: from the exact curve when the frame has one, else from
// the recorded samples (themselves uniform in arc length) interpolated linearly, with
// central-difference tangents.
Centreline centreline(const RodState& rod, const CanvasMapping& mapping, int n) {
  Centreline c;
  c.points.resize(n + 1);
  c.tangents.resize(n + 1);
  if (rod.curve) {
    const double length = rod.curve->length();
    for (int i = 0; i <= n; ++i) {
      const double s = length * i / n;
      c.points[i] = mapping.toPixels(rod.curve->position(s));
      const double a = rod.curve->angle(s);
      c.tangents[i] = Vec2(std::cos(a), -std::sin(a));  // y up -> y down
    }
    return c;
  }
  const std::vector<Vec2>& p = rod.points;
  const std::size_t k = p.size();
  for (int i = 0; i <= n; ++i) {
    const double u = k < 2 ? 0.0 : static_cast<double>(i) / n * static_cast<double>(k - 1);
    const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(u), k >= 2 ? k - 2 : 0);
    const double f = u - static_cast<double>(j);
    const Vec2 q = k < 2 ? p.front() : (1.0 - f) * p[j] + f * p[j + 1];
    c.points[i] = mapping.toPixels(q);
  }
  for (int i = 0; i <= n; ++i) {
    const Vec2 d = c.points[std::min(i + 1, n)] - c.points[std::max(i - 1, 0)];
    const double len = d.norm();
    c.tangents[i] = len > 0.0 ? Vec2(d / len) : Vec2(1.0, 0.0);
  }
  return c;
}

// The ribbon's vertices: rows (cap before the root, the n + 1 samples, cap past the tip) of
// two vertices each, left (centre + h normal) then right, the normal the tangent turned by
// +90 degrees on the page.
std::vector<Vec2> ribbonVertices(const Centreline& c, double halfWidth, double cap) {
  const std::size_t n = c.points.size();
  std::vector<Vec2> v;
  v.reserve(2 * (n + 2));
  auto row = [&](const Vec2& p, const Vec2& t) {
    const Vec2 normal(-t.y(), t.x());
    v.push_back(p + halfWidth * normal);
    v.push_back(p - halfWidth * normal);
  };
  row(c.points.front() - cap * c.tangents.front(), c.tangents.front());
  for (std::size_t i = 0; i < n; ++i) row(c.points[i], c.tangents[i]);
  row(c.points.back() + cap * c.tangents.back(), c.tangents.back());
  return v;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double distanceToPolyline(const std::vector<Vec2>& poly, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    const Vec2 a = poly[i], ab = poly[i + 1] - poly[i];
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).squaredNorm());
  }
  if (poly.size() == 1) best = (poly.front() - p).squaredNorm();
  return std::sqrt(best);
}

}  // namespace

Image inpaintHarmonic(const Image& image, const std::vector<std::uint8_t>& hole) {
  const int w = image.width, h = image.height;
  assert(hole.size() == static_cast<std::size_t>(w) * h);
  std::vector<int> index(hole.size(), -1);
  int unknowns = 0;
  for (std::size_t i = 0; i < hole.size(); ++i)
    if (hole[i]) index[i] = unknowns++;
  Image out = image;
  if (unknowns == 0 || unknowns == w * h) return out;
  // Laplace's equation, 4-neighbour stencil: deg(p) u_p - sum_{unknown q ~ p} u_q =
  // sum_{known q ~ p} photo_q; deg counts the neighbours inside the image (a natural boundary
  // at the border). Each hole component touches a known pixel (the image grid is connected
  // and the hole is not all of it), so the matrix is symmetric positive definite.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(unknowns) * 5);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int row = index[static_cast<std::size_t>(y) * w + x];
      if (row < 0) continue;
      int degree = 0;
      const int nx[4] = {x - 1, x + 1, x, x};
      const int ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
        ++degree;
        const int col = index[static_cast<std::size_t>(ny[k]) * w + nx[k]];
        if (col >= 0) {
          triplets.emplace_back(row, col, -1.0);
        } else {
          const std::uint8_t* q = image.pixel(nx[k], ny[k]);
          for (int c = 0; c < 3; ++c) rhs(row, c) += q[c];
        }
      }
      triplets.emplace_back(row, row, static_cast<double>(degree));
    }
  Eigen::SparseMatrix<double> a(unknowns, unknowns);
  a.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  const Eigen::MatrixXd u = solver.solve(rhs);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int row = index[static_cast<std::size_t>(y) * w + x];
      if (row < 0) continue;
      std::uint8_t* p = out.pixel(x, y);
      for (int c = 0; c < 3; ++c)
        p[c] = static_cast<std::uint8_t>(std::lround(std::clamp(u(row, c), 0.0, 255.0)));
    }
  return out;
}

double psnr(const Image& a, const Image& b, const std::vector<std::uint8_t>* mask) {
  assert(a.width == b.width && a.height == b.height);
  double sum = 0.0;
  std::size_t count = 0;
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t i = 0; i < n; ++i) {
    if (mask && !(*mask)[i]) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(a.rgba[4 * i + c]) - b.rgba[4 * i + c];
      sum += d * d;
    }
    count += 3;
  }
  if (count == 0 || sum == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / (sum / static_cast<double>(count)));
}

std::shared_ptr<const PreparedPhoto> preparePhoto(const PhotoLayer& layer,
                                                  const Trajectory& trajectory,
                                                  const TrajectoryFrame& rest,
                                                  const CanvasMapping& mapping) {
  if (!layer.photo || layer.photo->width <= 0 || layer.photo->height <= 0)
    throw InputError(trajectory.source, "photo", "the photo is empty");
  const Image& photo = *layer.photo;
  if (layer.cleanPlate &&
      (layer.cleanPlate->width != photo.width || layer.cleanPlate->height != photo.height))
    throw InputError(trajectory.source, "clean plate",
                     "expected the photo's size " + std::to_string(photo.width) + "x" +
                         std::to_string(photo.height) + ", got " +
                         std::to_string(layer.cleanPlate->width) + "x" +
                         std::to_string(layer.cleanPlate->height));
  auto out = std::make_shared<PreparedPhoto>();
  // Scene px -> canvas px: the scene's canvas is [sceneMin, sceneMax] of ours.
  const double sceneW = trajectory.scene.width > 0.0
                            ? trajectory.scene.width
                            : (mapping.sceneMax.x() - mapping.sceneMin.x());
  const double k = (mapping.sceneMax.x() - mapping.sceneMin.x()) / sceneW;
  out->canvasMin = mapping.sceneMin + k * layer.min;
  out->canvasMax = mapping.sceneMin + k * layer.max;
  const double canvasW = out->canvasMax.x() - out->canvasMin.x();
  if (!(canvasW > 0.0) || !(out->canvasMax.y() > out->canvasMin.y()))
    throw InputError(trajectory.source, "photo", "the photo's rectangle is empty");
  out->photoPerCanvas = photo.width / canvasW;
  const double ppc = out->photoPerCanvas;
  const double scenePerPhoto = (layer.max.x() - layer.min.x()) / photo.width;
  auto toPhoto = [&](const Vec2& canvas) { return Vec2((canvas - out->canvasMin) * ppc); };

  const int w = photo.width, h = photo.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> alpha(n, 0.0f);
  std::vector<int> owner(n, -1);
  struct Rest {
    Centreline line;  // photo px
    int segments = 0;
  };
  std::vector<Rest> rests;
  for (const TracedPart& part : layer.parts) {
    const RodState* rod = rodNamed(rest, part.rod);
    if (!rod) continue;
    PreparedPhoto::Part p;
    p.rod = part.rod;
    p.coreHalfWidth = 0.5 * part.width / scenePerPhoto;
    const double falloff = std::max(layer.falloff, p.coreHalfWidth);
    p.halfWidth = p.coreHalfWidth + falloff;
    p.capLength = p.halfWidth;  // the square cap covers the round fall-off past the end
    // The rest centreline in photo px, its length to choose the sampling.
    Centreline probe = centreline(*rod, mapping, kMaxSegments);
    double length = 0.0;
    for (std::size_t i = 1; i < probe.points.size(); ++i)
      length += (probe.points[i] - probe.points[i - 1]).norm() * ppc;
    const int segments =
        std::clamp(static_cast<int>(std::ceil(length / kSpacing)), kMinSegments, kMaxSegments);
    Rest r{centreline(*rod, mapping, segments), segments};
    for (Vec2& q : r.line.points) q = toPhoto(q);
    // Alpha: 1 within the painted half width of the centreline, a smoothstep down to 0 over
    // the fall-off (round at the ends: the distance to the polyline).
    Vec2 lo = r.line.points.front(), hi = lo;
    for (const Vec2& q : r.line.points) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    const int x0 = std::max(0, static_cast<int>(std::floor(lo.x() - p.halfWidth)));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo.y() - p.halfWidth)));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(hi.x() + p.halfWidth)));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(hi.y() + p.halfWidth)));
    const int index = static_cast<int>(out->parts.size());
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double d = distanceToPolyline(r.line.points, Vec2(x + 0.5, y + 0.5));
        const float a = static_cast<float>(1.0 - smoothstep((d - p.coreHalfWidth) / falloff));
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (a > alpha[i]) alpha[i] = a, owner[i] = index;  // crossing parts: the nearer owns
      }
    out->parts.push_back(std::move(p));
    rests.push_back(std::move(r));
  }

  // The background: the clean plate, or the photo with the parts' cores (alpha 1: the
  // painted width) inpainted; the fall-off band keeps the photo, so that the part (alpha M)
  // over it gives the photo back at rest exactly and the fill meets the photo continuously.
  std::vector<std::uint8_t> hole(n, 0);
  for (std::size_t i = 0; i < n; ++i) hole[i] = alpha[i] >= 1.0f ? 1 : 0;
  out->hole = static_cast<double>(std::count(hole.begin(), hole.end(), std::uint8_t{1}));
  auto background =
      std::make_shared<Image>(layer.cleanPlate ? *layer.cleanPlate : inpaintHarmonic(photo, hole));
  for (std::size_t i = 0; i < n; ++i) background->rgba[4 * i + 3] = photo.rgba[4 * i + 3];
  out->background = background;

  // Each part's texture: the photo premultiplied by the alpha M, over the pixels it owns
  // (cropped to their box plus one transparent pixel for bilinear lookups). At rest
  // M photo + (1 - M) B = photo: B = photo where M < 1 (without a clean plate).
  for (std::size_t j = 0; j < out->parts.size(); ++j) {
    PreparedPhoto::Part& p = out->parts[j];
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (owner[static_cast<std::size_t>(y) * w + x] == static_cast<int>(j))
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    if (x1 < 0) x0 = y0 = 0, x1 = y1 = 0;
    x0 -= 1, y0 -= 1, x1 += 1, y1 += 1;
    auto tex = std::make_shared<Image>(x1 - x0 + 1, y1 - y0 + 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        if (owner[i] != static_cast<int>(j)) continue;
        const double m = alpha[i] * photo.rgba[4 * i + 3] / 255.0;
        std::uint8_t* t = tex->pixel(x - x0, y - y0);
        for (int c = 0; c < 3; ++c)
          t[c] = static_cast<std::uint8_t>(std::lround(m * photo.rgba[4 * i + c]));
        t[3] = static_cast<std::uint8_t>(std::lround(255.0 * m));
      }
    p.texture = tex;
    p.textureOrigin = Vec2(x0, y0);
    p.restUv = ribbonVertices(rests[j].line, p.halfWidth, p.capLength);
    for (Vec2& v : p.restUv) v -= p.textureOrigin;
  }
  return out;
}

void addPhotoMeshes(FrameDrawing& drawing, const PreparedPhoto& photo, const TrajectoryFrame& frame,
                    const CanvasMapping& mapping) {
  const double cpp = 1.0 / photo.photoPerCanvas;  // canvas px per photo px
  for (const PreparedPhoto::Part& part : photo.parts) {
    const RodState* rod = rodNamed(frame, part.rod);
    if (!rod || part.restUv.size() < 6) continue;
    const int segments = static_cast<int>(part.restUv.size() / 2) - 3;
    const Centreline now = centreline(*rod, mapping, segments);
    TexturedMesh mesh;
    mesh.texture = part.texture;
    mesh.positions = ribbonVertices(now, part.halfWidth * cpp, part.capLength * cpp);
    mesh.uv = part.restUv;
    const int rows = static_cast<int>(mesh.positions.size() / 2);
    for (int r = 0; r + 1 < rows; ++r) {
      mesh.triangles.push_back({2 * r, 2 * r + 1, 2 * r + 2});
      mesh.triangles.push_back({2 * r + 1, 2 * r + 3, 2 * r + 2});
    }
    drawing.meshes.push_back(std::move(mesh));
  }
}

}  // namespace sc::render
