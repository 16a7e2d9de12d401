#include "superclothoid/render/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <cairo-svg.h>
#include <cairo.h>

#include "cairo_util.h"

namespace sc::render {
using namespace sc::geometry;
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo = kInf, hi = -kInf;
  void add(double v, AxisScale scale) {
    if (!std::isfinite(v) || (scale == AxisScale::Log && v <= 0.0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

// The axis range after padding and user overrides.
void finish(Range& r, const Axis& axis) {
  if (!(r.lo <= r.hi)) {
    r.lo = axis.scale == AxisScale::Log ? 1.0 : 0.0;
    r.hi = axis.scale == AxisScale::Log ? 10.0 : 1.0;
  }
  if (axis.scale == AxisScale::Log) {
    if (r.hi <= r.lo) {
      r.lo /= 2.0;
      r.hi *= 2.0;
    }
    const double pad = std::pow(r.hi / r.lo, 0.04);
    r.lo /= pad;
    r.hi *= pad;
  } else {
    if (r.hi <= r.lo) {
      const double d = r.lo == 0.0 ? 1.0 : std::abs(r.lo) * 0.1;
      r.lo -= d;
      r.hi += d;
    }
    const double pad = 0.04 * (r.hi - r.lo);
    r.lo -= pad;
    r.hi += pad;
  }
  if (axis.min) r.lo = *axis.min;
  if (axis.max) r.hi = *axis.max;
}

double forward(double v, AxisScale scale) { return scale == AxisScale::Log ? std::log10(v) : v; }

std::string format(double v) {
  char buf[32];
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-3))
    std::snprintf(buf, sizeof buf, "%.0e", v);
  else std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

void setColor(cairo_t* cr, const Rgba& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void marker(cairo_t* cr, MarkerShape shape, double x, double y, double size) {
  const double h = 0.5 * size;
  switch (shape) {
    case MarkerShape::None: return;
    case MarkerShape::Circle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, h, 0, 2 * M_PI);
      cairo_fill(cr);
      return;
    case MarkerShape::Square:
      cairo_rectangle(cr, x - h, y - h, size, size);
      cairo_fill(cr);
      return;
    case MarkerShape::Triangle:
      cairo_move_to(cr, x, y - h);
      cairo_line_to(cr, x + h, y + h);
      cairo_line_to(cr, x - h, y + h);
      cairo_close_path(cr);
      cairo_fill(cr);
      return;
    case MarkerShape::Cross:
      cairo_set_line_width(cr, 1.5);
      cairo_move_to(cr, x - h, y - h);
      cairo_line_to(cr, x + h, y + h);
      cairo_move_to(cr, x - h, y + h);
      cairo_line_to(cr, x + h, y - h);
      cairo_stroke(cr);
      return;
  }
}

}  // namespace

Rgba Chart::paletteColor(std::size_t i) {
  // Tableau 10: distinct, colour-blind friendly enough, readable on white.
  static const Rgba kPalette[] = {{0.122, 0.467, 0.706, 1}, {1.000, 0.498, 0.055, 1},
                                  {0.173, 0.627, 0.173, 1}, {0.839, 0.153, 0.157, 1},
                                  {0.580, 0.404, 0.741, 1}, {0.549, 0.337, 0.294, 1},
                                  {0.890, 0.467, 0.761, 1}, {0.498, 0.498, 0.498, 1},
                                  {0.737, 0.741, 0.133, 1}, {0.090, 0.745, 0.812, 1}};
  return kPalette[i % 10];
}

Rgba Chart::heatColor(double t) {
  // Viridis at five stops, linearly interpolated.
  static const double kStops[5][3] = {{0.267, 0.005, 0.329},
                                      {0.229, 0.322, 0.546},
                                      {0.128, 0.567, 0.551},
                                      {0.369, 0.789, 0.383},
                                      {0.993, 0.906, 0.144}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double w = t - i;
  return {kStops[i][0] * (1 - w) + kStops[i + 1][0] * w,
          kStops[i][1] * (1 - w) + kStops[i + 1][1] * w,
          kStops[i][2] * (1 - w) + kStops[i + 1][2] * w, 1.0};
}

std::vector<double> Chart::ticks(double lo, double hi, AxisScale scale, int target) {
  std::vector<double> out;
  if (!(hi > lo)) return out;
  if (scale == AxisScale::Log) {
    if (lo <= 0.0) return out;
    const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
    const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    const int every = std::max(1, (e1 - e0 + 1) / std::max(1, target));
    for (int e = e0; e <= e1; e += every) out.push_back(std::pow(10.0, e));
    if (out.size() < 2) {
      out.clear();
      for (int e = e0 - 1; e <= e1; ++e)
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, e);
          if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) out.push_back(v);
        }
    }
    return out;
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  // Integer multiples of the step (accumulating v += step drifts: 0.6000000000000001).
  const long k0 = static_cast<long>(std::ceil(lo / step - 1e-9));
  const long k1 = static_cast<long>(std::floor(hi / step + 1e-9));
  const int digits = std::max(0, static_cast<int>(-std::floor(std::log10(step))));
  const double unit = std::pow(10.0, digits);
  for (long k = k0; k <= k1; ++k)
    out.push_back(digits > 0 ? std::round(k * step * unit) / unit : k * step);
  return out;
}

Series& Chart::addLine(std::string name, std::vector<double> xs, std::vector<double> ys) {
  Series s;
  s.name = std::move(name);
  s.x = std::move(xs);
  s.y = std::move(ys);
  s.color = paletteColor(series.size());
  series.push_back(std::move(s));
  return series.back();
}

Series& Chart::addMarkers(std::string name, std::vector<double> xs, std::vector<double> ys,
                          MarkerShape shape) {
  Series& s = addLine(std::move(name), std::move(xs), std::move(ys));
  s.lineWidth = 0.0;
  s.marker = shape;
  return s;
}

void Chart::addCell(double x0, double x1, double y0, double y1, double value) {
  cells.push_back({x0, x1, y0, y1, value});
}

void Chart::draw(cairo_t* cr, double left, double top, double width, double height) const {
  cairo_save(cr);
  cairo_rectangle(cr, left, top, width, height);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  Range rx, ry;
  for (const Series& s : series) {
    for (double v : s.x) rx.add(v, x.scale);
    for (double v : s.y) ry.add(v, y.scale);
  }
  for (const HeatCell& c : cells) {
    rx.add(c.x0, x.scale);
    rx.add(c.x1, x.scale);
    ry.add(c.y0, y.scale);
    ry.add(c.y1, y.scale);
  }
  finish(rx, x);
  finish(ry, y);

  const bool bar = !cells.empty();
  const double pl = left + 72, pr = left + width - (bar ? 90 : 18);
  const double pt = top + (title.empty() ? 14 : 34), pb = top + height - 48;
  double pw = std::max(10.0, pr - pl), ph = std::max(10.0, pb - pt);
  double fx0 = forward(rx.lo, x.scale), fx1 = forward(rx.hi, x.scale);
  double fy0 = forward(ry.lo, y.scale), fy1 = forward(ry.hi, y.scale);
  if (equalAspect && x.scale == AxisScale::Linear && y.scale == AxisScale::Linear) {
    // Widen the range of the axis with more pixels per unit until both agree.
    const double sx = pw / (fx1 - fx0), sy = ph / (fy1 - fy0);
    if (sx > sy) {
      const double c = 0.5 * (fx0 + fx1), half = 0.5 * pw / sy;
      fx0 = c - half;
      fx1 = c + half;
    } else {
      const double c = 0.5 * (fy0 + fy1), half = 0.5 * ph / sx;
      fy0 = c - half;
      fy1 = c + half;
    }
  }
  auto tx = [&](double v) {
    const double u = (forward(v, x.scale) - fx0) / (fx1 - fx0);
    return x.inverted ? pl + (1 - u) * pw : pl + u * pw;
  };
  auto ty = [&](double v) {
    const double u = (forward(v, y.scale) - fy0) / (fy1 - fy0);
    return y.inverted ? pt + u * ph : pt + (1 - u) * ph;
  };
  auto inverse = [](double f, AxisScale s) { return s == AxisScale::Log ? std::pow(10.0, f) : f; };
  const double xlo = inverse(fx0, x.scale), xhi = inverse(fx1, x.scale);
  const double ylo = inverse(fy0, y.scale), yhi = inverse(fy1, y.scale);
  const auto xt = ticks(xlo, xhi, x.scale), yt = ticks(ylo, yhi, y.scale);

  // Grid and ticks.
  cairo_set_line_width(cr, 1.0);
  cairo_set_font_size(cr, 11);
  cairo_text_extents_t ext;
  for (double v : xt) {
    const double px = std::round(tx(v)) + 0.5;
    if (grid) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, px, pt);
      cairo_line_to(cr, px, pb);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, px, pb);
    cairo_line_to(cr, px, pb + 5);
    cairo_stroke(cr);
    const std::string label = format(v);
    cairo_text_extents(cr, label.c_str(), &ext);
    cairo_move_to(cr, px - ext.width / 2 - ext.x_bearing, pb + 18);
    cairo_show_text(cr, label.c_str());
  }
  for (double v : yt) {
    const double py = std::round(ty(v)) + 0.5;
    if (grid) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, pl, py);
      cairo_line_to(cr, pr, py);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, pl - 5, py);
    cairo_line_to(cr, pl, py);
    cairo_stroke(cr);
    const std::string label = format(v);
    cairo_text_extents(cr, label.c_str(), &ext);
    cairo_move_to(cr, pl - 8 - ext.width - ext.x_bearing, py + 4);
    cairo_show_text(cr, label.c_str());
  }

  // Data, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, pl, pt, pw, ph);
  cairo_clip(cr);
  for (const HeatCell& c : cells) {
    const double t = cellMax > cellMin ? (c.value - cellMin) / (cellMax - cellMin) : 0.0;
    setColor(cr, heatColor(t));
    const double x0 = tx(c.x0), x1 = tx(c.x1), y0 = ty(c.y0), y1 = ty(c.y1);
    cairo_rectangle(cr, std::min(x0, x1), std::min(y0, y1), std::abs(x1 - x0) + 0.5,
                    std::abs(y1 - y0) + 0.5);
    cairo_fill(cr);
  }
  auto valid = [&](double vx, double vy) {
    return std::isfinite(vx) && std::isfinite(vy) && (x.scale == AxisScale::Linear || vx > 0) &&
           (y.scale == AxisScale::Linear || vy > 0);
  };
  for (const Series& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    setColor(cr, s.color);
    if (s.lineWidth > 0.0) {
      cairo_set_line_width(cr, s.lineWidth);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      if (s.dashed) {
        const double dash[] = {6.0, 4.0};
        cairo_set_dash(cr, dash, 2, 0);
      }
      bool pen = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!valid(s.x[i], s.y[i])) {
          pen = false;
          continue;
        }
        if (!pen) cairo_move_to(cr, tx(s.x[i]), ty(s.y[i]));
        else if (s.step) {
          cairo_line_to(cr, tx(s.x[i]), ty(s.y[i - 1]));
          cairo_line_to(cr, tx(s.x[i]), ty(s.y[i]));
        } else cairo_line_to(cr, tx(s.x[i]), ty(s.y[i]));
        pen = true;
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    for (std::size_t i = 0; i < n; ++i)
      if (valid(s.x[i], s.y[i])) marker(cr, s.marker, tx(s.x[i]), ty(s.y[i]), s.markerSize);
  }
  cairo_restore(cr);

  // Frame, labels, title.
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, std::round(pl) + 0.5, std::round(pt) + 0.5, std::round(pw), std::round(ph));
  cairo_stroke(cr);
  cairo_set_font_size(cr, 12);
  if (!x.label.empty()) {
    cairo_text_extents(cr, x.label.c_str(), &ext);
    cairo_move_to(cr, pl + pw / 2 - ext.width / 2, pb + 38);
    cairo_show_text(cr, x.label.c_str());
  }
  if (!y.label.empty()) {
    cairo_text_extents(cr, y.label.c_str(), &ext);
    cairo_save(cr);
    cairo_move_to(cr, left + 16, pt + ph / 2 + ext.width / 2);
    cairo_rotate(cr, -M_PI / 2);
    cairo_show_text(cr, y.label.c_str());
    cairo_restore(cr);
  }
  if (!title.empty()) {
    cairo_set_font_size(cr, 14);
    cairo_text_extents(cr, title.c_str(), &ext);
    cairo_move_to(cr, pl + pw / 2 - ext.width / 2, top + 22);
    cairo_show_text(cr, title.c_str());
  }

  // Legend, top right inside the plot.
  std::vector<const Series*> named;
  for (const Series& s : series)
    if (!s.name.empty()) named.push_back(&s);
  if (legend && !named.empty()) {
    cairo_set_font_size(cr, 11);
    double textWidth = 0;
    for (const Series* s : named) {
      cairo_text_extents(cr, s->name.c_str(), &ext);
      textWidth = std::max(textWidth, ext.x_advance);
    }
    const double lw = textWidth + 44, lh = 18.0 * named.size() + 8;
    const double lx = pr - lw - 8, ly = pt + 8;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, lx, ly, lw, lh);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    for (std::size_t i = 0; i < named.size(); ++i) {
      const Series& s = *named[i];
      const double yy = ly + 13 + 18.0 * i;
      setColor(cr, s.color);
      if (s.lineWidth > 0) {
        cairo_set_line_width(cr, s.lineWidth);
        if (s.dashed) {
          const double dash[] = {6.0, 4.0};
          cairo_set_dash(cr, dash, 2, 0);
        }
        cairo_move_to(cr, lx + 6, yy);
        cairo_line_to(cr, lx + 30, yy);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
      marker(cr, s.marker, lx + 18, yy, s.markerSize);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_move_to(cr, lx + 36, yy + 4);
      cairo_show_text(cr, s.name.c_str());
    }
  }

  // Colour bar of the heat map.
  if (bar) {
    const double bx = pr + 16, bw = 16;
    constexpr int kSteps = 64;
    for (int i = 0; i < kSteps; ++i) {
      setColor(cr, heatColor((i + 0.5) / kSteps));
      const double y0 = pb - ph * (i + 1) / kSteps;
      cairo_rectangle(cr, bx, y0, bw, ph / kSteps + 0.5);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_set_font_size(cr, 10);
    for (double v : ticks(cellMin, cellMax, AxisScale::Linear, 5)) {
      const double yy = pb - ph * (v - cellMin) / (cellMax - cellMin);
      const std::string label = format(v);
      cairo_move_to(cr, bx + bw + 4, yy + 3);
      cairo_show_text(cr, label.c_str());
    }
    if (!cellLabel.empty()) {
      cairo_save(cr);
      cairo_move_to(cr, bx + bw + 48, pt + ph / 2 + 30);
      cairo_rotate(cr, -M_PI / 2);
      cairo_show_text(cr, cellLabel.c_str());
      cairo_restore(cr);
    }
  }
  cairo_restore(cr);
}

void Chart::writePng(const std::filesystem::path& file, int width, int height) const {
  detail::writePicture(
      file, detail::PictureFormat::Png, width, height,
      [&](cairo_t* cr) { draw(cr, 0, 0, width, height); }, "chart");
}

void Chart::writeSvg(const std::filesystem::path& file, int width, int height) const {
  detail::writePicture(
      file, detail::PictureFormat::Svg, width, height,
      [&](cairo_t* cr) { draw(cr, 0, 0, width, height); }, "chart");
}

}  // namespace sc::render
