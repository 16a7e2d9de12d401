// SVG numbers, lengths, transforms and the flattening of path data and basic shapes.
// Grammar after SVG 1.1 sections 8.3 (path data), 7.6 (transform), F.6 (elliptical arcs).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "svg_internal.h"

namespace sc::fitting::svg {
namespace {

bool isSeparator(char c) { return std::isspace(static_cast<unsigned char>(c)) || c == ','; }

int piecesFor(double bound, double tol) {
  if (!(bound > 0.0)) return 1;
  const double n = std::ceil(std::sqrt(bound / tol));
  return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(kMaxPiecesPerCurve)));
}

// Pieces of an arc of radius r and sweep `sweep` so that the sagitta r (1 - cos(d/2)) <= tol.
int arcPieces(double r, double sweep, double tol, int atLeast) {
  // For r >> tol, 1 - cos(d/2) ~ d^2 / 8 (acos(1 - x) loses x below 1e-16: a huge radius
  // would give a zero step and the pieces would be computed far from the huge centre).
  const double step = r <= tol         ? std::numbers::pi / 2.0
                      : tol / r < 1e-6 ? 2.0 * std::sqrt(2.0 * tol / r)
                                       : 2.0 * std::acos(1.0 - tol / r);
  // Clamp before converting: a huge radius makes step 0 (found by fuzz_svg), and with a zero
  // sweep the count is 0 / 0 (also found by fuzz_svg): `atLeast` pieces then.
  double pieces = std::ceil(std::abs(sweep) / step);
  if (!(pieces >= atLeast)) pieces = atLeast;
  return static_cast<int>(std::min(pieces, double(kMaxPiecesPerCurve)));
}

class PathFlattener {
 public:
  PathFlattener(Context& ctx, double tol, const std::string& where)
      : ctx_(ctx), tol_(tol), where_(where) {}

  void cubic(std::vector<Vec2>& out, const Vec2& p0, const Vec2& p1, const Vec2& p2,
             const Vec2& p3) {
    // |B''| <= 6 max(|p0 - 2p1 + p2|, |p1 - 2p2 + p3|); chord error <= |B''| / (8 n^2).
    const double m = 6.0 * std::max((p0 - 2 * p1 + p2).norm(), (p1 - 2 * p2 + p3).norm());
    const int n = piecesFor(m / 8.0, tol_);
    ctx_.addPoints(static_cast<std::size_t>(n), where_);
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n, u = 1.0 - t;
      out.push_back(u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3);
    }
  }

  void quadratic(std::vector<Vec2>& out, const Vec2& p0, const Vec2& p1, const Vec2& p2) {
    const double m = 2.0 * (p0 - 2 * p1 + p2).norm();
    const int n = piecesFor(m / 8.0, tol_);
    ctx_.addPoints(static_cast<std::size_t>(n), where_);
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n, u = 1.0 - t;
      out.push_back(u * u * p0 + 2 * u * t * p1 + t * t * p2);
    }
  }

  // Elliptical arc from p0 to p1 (SVG 1.1 appendix F.6.5, endpoint to centre conversion).
  void arc(std::vector<Vec2>& out, const Vec2& p0, double rx, double ry, double phiDeg, bool large,
           bool sweep, const Vec2& p1) {
    rx = std::abs(rx);
    ry = std::abs(ry);
    if (p0 == p1) return;
    if (rx == 0.0 || ry == 0.0) {
      ctx_.addPoints(1, where_);
      out.push_back(p1);
      return;
    }
    const double phi = phiDeg * std::numbers::pi / 180.0;
    const double c = std::cos(phi), s = std::sin(phi);
    const Vec2 h = 0.5 * (p0 - p1);
    const Vec2 q(c * h.x() + s * h.y(), -s * h.x() + c * h.y());
    const double lambda = (q.x() * q.x()) / (rx * rx) + (q.y() * q.y()) / (ry * ry);
    if (lambda > 1.0) {
      rx *= std::sqrt(lambda);
      ry *= std::sqrt(lambda);
    }
    // The minor arc bulges at most h^2 / rho off its chord, rho = rMin^2 / rMax the smallest
    // radius of curvature of the ellipse: within the tolerance it is its chord (and the
    // centre of a huge radius would overflow below; found with r = 1e300).
    const double rMin = std::min(rx, ry), rMax = std::max(rx, ry);
    if (!large && h.squaredNorm() * rMax <= tol_ * rMin * rMin) {
      ctx_.addPoints(1, where_);
      out.push_back(p1);
      return;
    }
    const double num = rx * rx * ry * ry - rx * rx * q.y() * q.y() - ry * ry * q.x() * q.x();
    const double den = rx * rx * q.y() * q.y() + ry * ry * q.x() * q.x();
    double k = den > 0.0 ? std::sqrt(std::max(0.0, num / den)) : 0.0;
    if (large == sweep) k = -k;
    const Vec2 cq(k * rx * q.y() / ry, -k * ry * q.x() / rx);
    const Vec2 centre = Vec2(c * cq.x() - s * cq.y(), s * cq.x() + c * cq.y()) + 0.5 * (p0 + p1);
    auto angleOf = [](const Vec2& v) { return std::atan2(v.y(), v.x()); };
    const double theta1 = angleOf(Vec2((q.x() - cq.x()) / rx, (q.y() - cq.y()) / ry));
    double dtheta = angleOf(Vec2((-q.x() - cq.x()) / rx, (-q.y() - cq.y()) / ry)) - theta1;
    if (sweep && dtheta < 0.0) dtheta += 2.0 * std::numbers::pi;
    if (!sweep && dtheta > 0.0) dtheta -= 2.0 * std::numbers::pi;
    if (!std::isfinite(dtheta) || !centre.allFinite()) {
      ctx_.addPoints(1, where_);
      out.push_back(p1);
      return;
    }
    const int n = arcPieces(std::max(rx, ry), dtheta, tol_, 1);
    ctx_.addPoints(static_cast<std::size_t>(n), where_);
    for (int i = 1; i <= n; ++i) {
      const double t = theta1 + dtheta * i / n;
      const Vec2 e(rx * std::cos(t), ry * std::sin(t));
      out.push_back(i == n ? p1
                           : Vec2(centre + Vec2(c * e.x() - s * e.y(), s * e.x() + c * e.y())));
    }
  }

  std::vector<Subpath> path(std::string_view d) {
    std::vector<Subpath> out;
    Subpath current;
    int index = 0;
    auto flush = [&] {
      current.index = index++;
      out.push_back(std::move(current));
      current = Subpath{};
    };
    Vec2 pen(0, 0), start(0, 0), lastControl(0, 0);
    char lastCommand = 0;
    std::size_t pos = 0;
    char command = 0;
    auto read = [&](double& v) {
      if (!ctx_.scanNumber(d, pos, v, where_))
        ctx_.fail(where_, std::string("command ") + command + " expects more numbers");
    };
    auto readFlag = [&](bool& flag) {
      while (pos < d.size() && isSeparator(d[pos])) ++pos;
      if (pos >= d.size() || (d[pos] != '0' && d[pos] != '1'))
        ctx_.fail(where_, "arc flag must be 0 or 1");
      flag = d[pos] == '1';
      ++pos;
    };
    auto ensureStarted = [&] {
      if (current.points.empty()) {
        current.points.push_back(pen);
        ctx_.addPoints(1, where_);
      }
    };
    while (true) {
      while (pos < d.size() && isSeparator(d[pos])) ++pos;
      if (pos >= d.size()) break;
      const char c = d[pos];
      if (std::isalpha(static_cast<unsigned char>(c))) {
        // SVG 1.1 section 8.3.2: path data must begin with a moveto.
        if (command == 0 && c != 'M' && c != 'm')
          ctx_.fail(where_,
                    "path data must start with a moveto (M or m), got '" + std::string(1, c) + "'");
        command = c;
        ++pos;
      } else if (command == 0) {
        ctx_.fail(where_, "path data must start with a command, got '" + std::string(1, c) + "'");
      } else if (command == 'Z' || command == 'z') {
        ctx_.fail(where_, "unexpected number after Z");
      }
      const bool rel = std::islower(static_cast<unsigned char>(command));
      const Vec2 base = rel ? pen : Vec2(0, 0);
      switch (std::toupper(static_cast<unsigned char>(command))) {
        case 'M': {
          double x, y;
          read(x);
          read(y);
          if (!current.points.empty()) flush();
          pen = base + Vec2(x, y);
          start = pen;
          current.points.push_back(pen);
          ctx_.addPoints(1, where_);
          command = rel ? 'l' : 'L';  // following pairs are line-to
          break;
        }
        case 'L': {
          double x, y;
          read(x);
          read(y);
          ensureStarted();
          pen = base + Vec2(x, y);
          current.points.push_back(pen);
          ctx_.addPoints(1, where_);
          break;
        }
        case 'H': {
          double x;
          read(x);
          ensureStarted();
          pen = Vec2(rel ? pen.x() + x : x, pen.y());
          current.points.push_back(pen);
          ctx_.addPoints(1, where_);
          break;
        }
        case 'V': {
          double y;
          read(y);
          ensureStarted();
          pen = Vec2(pen.x(), rel ? pen.y() + y : y);
          current.points.push_back(pen);
          ctx_.addPoints(1, where_);
          break;
        }
        case 'C': {
          double v[6];
          for (double& x : v) read(x);
          ensureStarted();
          const Vec2 p1 = base + Vec2(v[0], v[1]), p2 = base + Vec2(v[2], v[3]),
                     p3 = base + Vec2(v[4], v[5]);
          cubic(current.points, pen, p1, p2, p3);
          lastControl = p2;
          pen = p3;
          break;
        }
        case 'S': {
          double v[4];
          for (double& x : v) read(x);
          ensureStarted();
          const char prev =
              static_cast<char>(std::toupper(static_cast<unsigned char>(lastCommand)));
          const Vec2 p1 = (prev == 'C' || prev == 'S') ? Vec2(2 * pen - lastControl) : pen;
          const Vec2 p2 = base + Vec2(v[0], v[1]), p3 = base + Vec2(v[2], v[3]);
          cubic(current.points, pen, p1, p2, p3);
          lastControl = p2;
          pen = p3;
          break;
        }
        case 'Q': {
          double v[4];
          for (double& x : v) read(x);
          ensureStarted();
          const Vec2 p1 = base + Vec2(v[0], v[1]), p2 = base + Vec2(v[2], v[3]);
          quadratic(current.points, pen, p1, p2);
          lastControl = p1;
          pen = p2;
          break;
        }
        case 'T': {
          double v[2];
          for (double& x : v) read(x);
          ensureStarted();
          const char prev =
              static_cast<char>(std::toupper(static_cast<unsigned char>(lastCommand)));
          const Vec2 p1 = (prev == 'Q' || prev == 'T') ? Vec2(2 * pen - lastControl) : pen;
          const Vec2 p2 = base + Vec2(v[0], v[1]);
          quadratic(current.points, pen, p1, p2);
          lastControl = p1;
          pen = p2;
          break;
        }
        case 'A': {
          double rx, ry, phi, x, y;
          bool large, sweepFlag;
          read(rx);
          read(ry);
          read(phi);
          readFlag(large);
          readFlag(sweepFlag);
          read(x);
          read(y);
          ensureStarted();
          const Vec2 p1 = base + Vec2(x, y);
          arc(current.points, pen, rx, ry, phi, large, sweepFlag, p1);
          pen = p1;
          break;
        }
        case 'Z': {
          if (!current.points.empty()) {
            if (current.points.back() != start) {
              current.points.push_back(start);
              ctx_.addPoints(1, where_);
            }
            current.closed = true;
            flush();
          }
          pen = start;
          break;
        }
        default: ctx_.fail(where_, "unknown path command '" + std::string(1, command) + "'");
      }
      lastCommand = command;
    }
    if (!current.points.empty()) flush();
    return out;
  }

 private:
  Context& ctx_;
  double tol_;
  const std::string& where_;
};

}  // namespace

void Context::fail(const std::string& where, const std::string& what) const {
  throw InputError(source_, where, what);
}

void Context::addPoints(std::size_t count, const std::string& where) {
  total_ += count;
  if (total_ > kMaxPointsPerDocument)
    fail(where, "more than " + std::to_string(kMaxPointsPerDocument) + " points after flattening");
}

bool Context::scanNumber(std::string_view text, std::size_t& pos, double& value,
                         const std::string& where) const {
  std::size_t i = pos;
  while (i < text.size() && isSeparator(text[i])) ++i;
  const std::size_t start = i;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  if (i < text.size() && text[i] == '.') {
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
    if (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) {
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
      i = j;
    }
  }
  const char* first = text.data() + start;
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, text.data() + i, value);
  if (ec != std::errc() || !std::isfinite(value))
    fail(where, "number '" + std::string(text.substr(start, i - start)) + "' is out of range");
  (void)ptr;
  pos = i;
  return true;
}

std::vector<double> Context::numberList(std::string_view text, const std::string& where) const {
  std::vector<double> out;
  std::size_t pos = 0;
  double v;
  while (scanNumber(text, pos, v, where)) out.push_back(v);
  while (pos < text.size() && isSeparator(text[pos])) ++pos;
  if (pos != text.size())
    fail(where, "unexpected '" + std::string(text.substr(pos, 12)) + "' in a list of numbers");
  return out;
}

double Context::length(std::string_view text, const std::string& where,
                       std::optional<double> percentOf) const {
  std::size_t pos = 0;
  double v;
  if (!scanNumber(text, pos, v, where))
    fail(where, "expected a number, got '" + std::string(text) + "'");
  std::string unit(text.substr(pos));
  unit.erase(
      std::remove_if(unit.begin(), unit.end(), [](unsigned char c) { return std::isspace(c); }),
      unit.end());
  if (unit == "%") {
    if (!percentOf)
      fail(where, "a percentage is not supported here (expected px, pt, pc, mm, cm or in)");
    return v / 100.0 * *percentOf;
  }
  static const std::map<std::string, double> kUnits = {
      {"", 1.0},           {"px", 1.0},         {"pt", 96.0 / 72.0}, {"pc", 16.0},
      {"mm", 96.0 / 25.4}, {"cm", 96.0 / 2.54}, {"in", 96.0}};
  const auto it = kUnits.find(unit);
  if (it == kUnits.end())
    fail(where, "unsupported unit '" + unit + "' (expected px, pt, pc, mm, cm or in)");
  const double out = v * it->second;
  if (!std::isfinite(out)) fail(where, "length '" + std::string(text) + "' is out of range");
  return out;
}

Affine Context::transform(std::string_view text, const std::string& where) const {
  Affine total;
  std::size_t pos = 0;
  auto skipSpace = [&] {
    while (pos < text.size() && isSeparator(text[pos])) ++pos;
  };
  while (true) {
    skipSpace();
    if (pos >= text.size()) break;
    std::size_t nameEnd = pos;
    while (nameEnd < text.size() && std::isalpha(static_cast<unsigned char>(text[nameEnd])))
      ++nameEnd;
    const std::string name(text.substr(pos, nameEnd - pos));
    pos = nameEnd;
    skipSpace();
    if (pos >= text.size() || text[pos] != '(') fail(where, "expected '(' after '" + name + "'");
    const std::size_t close = text.find(')', pos);
    if (close == std::string_view::npos) fail(where, "missing ')' after '" + name + "('");
    const std::vector<double> v = numberList(text.substr(pos + 1, close - pos - 1), where);
    pos = close + 1;
    Affine t;
    auto need = [&](std::initializer_list<std::size_t> counts) {
      if (std::find(counts.begin(), counts.end(), v.size()) == counts.end())
        fail(where, name + "() has " + std::to_string(v.size()) + " arguments");
    };
    const double deg = std::numbers::pi / 180.0;
    if (name == "matrix") {
      need({6});
      t.a << v[0], v[2], v[1], v[3];
      t.b = Vec2(v[4], v[5]);
    } else if (name == "translate") {
      need({1, 2});
      t.b = Vec2(v[0], v.size() > 1 ? v[1] : 0.0);
    } else if (name == "scale") {
      need({1, 2});
      t.a = Eigen::DiagonalMatrix<double, 2>(v[0], v.size() > 1 ? v[1] : v[0]);
    } else if (name == "rotate") {
      need({1, 3});
      const double c = std::cos(v[0] * deg), s = std::sin(v[0] * deg);
      t.a << c, -s, s, c;
      if (v.size() == 3) t.b = Vec2(v[1], v[2]) - t.a * Vec2(v[1], v[2]);
    } else if (name == "skewX") {
      need({1});
      t.a << 1.0, std::tan(v[0] * deg), 0.0, 1.0;
    } else if (name == "skewY") {
      need({1});
      t.a << 1.0, 0.0, std::tan(v[0] * deg), 1.0;
    } else {
      fail(where, "unknown transform '" + name +
                      "' (expected matrix, translate, scale, rotate, skewX, skewY)");
    }
    if (!t.a.allFinite() || !t.b.allFinite()) fail(where, name + "() is not finite");
    total = total.then(t);
    if (!total.a.allFinite() || !total.b.allFinite()) fail(where, "the transform is not finite");
  }
  return total;
}

std::vector<Subpath> flattenPath(Context& ctx, std::string_view d, double tol,
                                 const std::string& where) {
  return PathFlattener(ctx, tol, where).path(d);
}

std::vector<Vec2> flattenEllipse(Context& ctx, const Vec2& c, double rx, double ry, double tol,
                                 const std::string& where) {
  if (!(rx > 0.0) || !(ry > 0.0)) ctx.fail(where, "radius must be > 0");
  const int n = arcPieces(std::max(rx, ry), 2.0 * std::numbers::pi, tol, 8);
  ctx.addPoints(static_cast<std::size_t>(n) + 1, where);
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * std::numbers::pi * (i % n) / n;
    out.push_back(c + Vec2(rx * std::cos(t), ry * std::sin(t)));
  }
  return out;
}

std::vector<Vec2> flattenRect(Context& ctx, double x, double y, double w, double h, double rx,
                              double ry, double tol, const std::string& where) {
  if (!(rx > 0.0) || !(ry > 0.0)) {
    ctx.addPoints(5, where);
    return {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}, {x, y}};
  }
  // SVG 1.1 section 9.2: start after the top-left corner, clockwise on the page (y down),
  // each corner a quarter of the ellipse rx, ry.
  const int n = arcPieces(std::max(rx, ry), std::numbers::pi / 2.0, tol, 2);
  ctx.addPoints(4 * static_cast<std::size_t>(n + 1) + 1, where);
  const Vec2 centres[4] = {
      {x + w - rx, y + ry}, {x + w - rx, y + h - ry}, {x + rx, y + h - ry}, {x + rx, y + ry}};
  std::vector<Vec2> out;
  for (int corner = 0; corner < 4; ++corner) {
    const double from = (corner - 1) * std::numbers::pi / 2.0;  // -90 deg: the top edge
    for (int i = 0; i <= n; ++i) {
      const double t = from + std::numbers::pi / 2.0 * i / n;
      out.push_back(centres[corner] + Vec2(rx * std::cos(t), ry * std::sin(t)));
    }
  }
  out.push_back(out.front());
  return out;
}

}  // namespace sc::fitting::svg
