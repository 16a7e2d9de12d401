// SVG sketches: shapes flattened to polylines in the canvas's user units (y down).
// Grammar after SVG 1.1 sections 8.3 (path data), 7.6 (transform), F.6 (elliptical arcs).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include <Eigen/Dense>
#include <pugixml.hpp>

#include "superclothoid/fitting/sketch.h"

namespace sc::fitting {
using namespace sc::geometry;
namespace {

// Guards against adversarial files (fuzzing): flattening stops being meaningful long before.
constexpr std::size_t kMaxPointsPerDocument = 4'000'000;
constexpr int kMaxPiecesPerCurve = 4096;
constexpr int kMaxDepth = 256;

struct Affine {
  Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  Vec2 b{0, 0};
  Vec2 operator()(const Vec2& p) const { return a * p + b; }
  Affine then(const Affine& inner) const {  // this * inner
    Affine r;
    r.a = a * inner.a;
    r.b = a * inner.b + b;
    return r;
  }
  double maxScale() const {
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(a);
    return svd.singularValues()[0];
  }
};

struct Style {
  std::optional<std::string> stroke;  // "#rrggbb", or nullopt when unset
  bool strokeNone = false;
  std::optional<double> width;
};

class SvgReader {
 public:
  SvgReader(std::string source) : source_(std::move(source)) {}

  Sketch read(const std::string& text) {
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed =
        doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed)
      throw InputError(source_, "byte " + std::to_string(parsed.offset),
                       std::string("XML error: ") + parsed.description());
    const pugi::xml_node root = doc.document_element();
    if (localName(root) != "svg")
      throw InputError(source_, "<" + std::string(root.name()) + ">",
                       "the root element is not <svg>");
    Affine canvas;
    const std::string rootWhere = "svg";
    std::optional<double> width, height;
    if (auto w = root.attribute("width")) width = length(w.value(), rootWhere + " attribute width");
    if (auto h = root.attribute("height"))
      height = length(h.value(), rootWhere + " attribute height");
    if (auto vb = root.attribute("viewBox")) {
      const std::vector<double> v = numberList(vb.value(), rootWhere + " attribute viewBox");
      if (v.size() != 4 || !(v[2] > 0.0) || !(v[3] > 0.0))
        throw InputError(source_, rootWhere + " attribute viewBox",
                         "expected 4 numbers 'min-x min-y width height' with width, height > 0");
      // Sketch units are the viewBox's user units, origin at its top-left corner.
      canvas.b = Vec2(-v[0], -v[1]);
      sketch_.width = v[2];
      sketch_.height = v[3];
    } else {
      sketch_.width = width.value_or(0.0);
      sketch_.height = height.value_or(0.0);
    }
    walk(root, canvas, Style{}, 0);
    return std::move(sketch_);
  }

 private:
  static std::string localName(const pugi::xml_node& node) {
    std::string name = node.name();
    const auto colon = name.find(':');
    return colon == std::string::npos ? name : name.substr(colon + 1);
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(source_, where, what);
  }

  // ---- numbers ------------------------------------------------------------------------

  // Scan one SVG number at text[pos...]; returns false when none is there.
  bool scanNumber(std::string_view text, std::size_t& pos, double& value,
                  const std::string& where) const {
    std::size_t i = pos;
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ','))
      ++i;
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

  std::vector<double> numberList(std::string_view text, const std::string& where) const {
    std::vector<double> out;
    std::size_t pos = 0;
    double v;
    while (scanNumber(text, pos, v, where)) out.push_back(v);
    while (pos < text.size() &&
           (std::isspace(static_cast<unsigned char>(text[pos])) || text[pos] == ','))
      ++pos;
    if (pos != text.size())
      fail(where, "unexpected '" + std::string(text.substr(pos, 12)) + "' in a list of numbers");
    return out;
  }

  double number(const pugi::xml_node& node, const char* attr, const std::string& where,
                double fallback) const {
    const pugi::xml_attribute a = node.attribute(attr);
    if (!a) return fallback;
    return length(a.value(), where + " attribute " + attr);
  }

  // A length: a number with an optional unit (px or none; pt, mm, cm, in converted to px).
  double length(std::string_view text, const std::string& where) const {
    std::size_t pos = 0;
    double v;
    if (!scanNumber(text, pos, v, where))
      fail(where, "expected a number, got '" + std::string(text) + "'");
    std::string unit(text.substr(pos));
    unit.erase(
        std::remove_if(unit.begin(), unit.end(), [](unsigned char c) { return std::isspace(c); }),
        unit.end());
    static const std::map<std::string, double> kUnits = {
        {"", 1.0},           {"px", 1.0},         {"pt", 96.0 / 72.0}, {"pc", 16.0},
        {"mm", 96.0 / 25.4}, {"cm", 96.0 / 2.54}, {"in", 96.0}};
    const auto it = kUnits.find(unit);
    if (it == kUnits.end())
      fail(where, "unsupported unit '" + unit + "' (expected px, pt, pc, mm, cm or in)");
    return v * it->second;
  }

  // ---- transforms and style -------------------------------------------------------------

  Affine transform(std::string_view text, const std::string& where) const {
    Affine total;
    std::size_t pos = 0;
    auto skipSpace = [&] {
      while (pos < text.size() &&
             (std::isspace(static_cast<unsigned char>(text[pos])) || text[pos] == ','))
        ++pos;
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
    }
    return total;
  }

  static std::optional<std::string> colour(std::string value) {
    value.erase(
        std::remove_if(value.begin(), value.end(), [](unsigned char c) { return std::isspace(c); }),
        value.end());
    std::transform(value.begin(), value.end(), value.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    auto hex = [](int v) {
      static const char* digits = "0123456789abcdef";
      return std::string{digits[(v >> 4) & 15], digits[v & 15]};
    };
    if (value.size() == 7 && value[0] == '#' &&
        value.find_first_not_of("0123456789abcdef", 1) == std::string::npos)
      return value;
    if (value.size() == 4 && value[0] == '#' &&
        value.find_first_not_of("0123456789abcdef", 1) == std::string::npos)
      return std::string("#") + value[1] + value[1] + value[2] + value[2] + value[3] + value[3];
    if (value.rfind("rgb(", 0) == 0 && value.back() == ')') {
      std::stringstream in(value.substr(4, value.size() - 5));
      int rgb[3];
      char comma;
      if ((in >> rgb[0] >> comma >> rgb[1] >> comma >> rgb[2]) && in.peek() == EOF) {
        std::string out = "#";
        for (int c : rgb) out += hex(std::clamp(c, 0, 255));
        return out;
      }
      return std::nullopt;
    }
    static const std::map<std::string, std::string> kNamed = {
        {"black", "#000000"},     {"white", "#ffffff"},       {"red", "#ff0000"},
        {"green", "#008000"},     {"blue", "#0000ff"},        {"gray", "#808080"},
        {"grey", "#808080"},      {"brown", "#a52a2a"},       {"orange", "#ffa500"},
        {"yellow", "#ffff00"},    {"purple", "#800080"},      {"pink", "#ffc0cb"},
        {"darkgreen", "#006400"}, {"forestgreen", "#228b22"}, {"olive", "#808000"},
        {"navy", "#000080"},      {"maroon", "#800000"},      {"teal", "#008080"},
        {"silver", "#c0c0c0"}};
    const auto it = kNamed.find(value);
    if (it != kNamed.end()) return it->second;
    return std::nullopt;
  }

  Style style(const pugi::xml_node& node, Style inherited, const std::string& where) const {
    std::map<std::string, std::string> props;
    for (const char* name : {"stroke", "stroke-width"})
      if (auto a = node.attribute(name)) props[name] = a.value();
    if (auto a = node.attribute("style")) {
      std::stringstream in(a.value());
      std::string decl;
      while (std::getline(in, decl, ';')) {
        const auto colon = decl.find(':');
        if (colon == std::string::npos) continue;
        auto trim = [](std::string s) {
          const auto b = s.find_first_not_of(" \t\r\n");
          const auto e = s.find_last_not_of(" \t\r\n");
          return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
        };
        props[trim(decl.substr(0, colon))] = trim(decl.substr(colon + 1));
      }
    }
    if (auto it = props.find("stroke"); it != props.end()) {
      if (it->second == "none") {
        inherited.strokeNone = true;
        inherited.stroke.reset();
      } else if (auto c = colour(it->second)) {
        inherited.stroke = c;
        inherited.strokeNone = false;
      }  // other paints (url(#gradient), currentColor) keep the inherited colour
    }
    if (auto it = props.find("stroke-width"); it != props.end())
      inherited.width = std::abs(length(it->second, where + " attribute stroke-width"));
    return inherited;
  }

  // ---- flattening -----------------------------------------------------------------------

  void addPoints(std::size_t count) {
    total_ += count;
    if (total_ > kMaxPointsPerDocument)
      fail(current_,
           "more than " + std::to_string(kMaxPointsPerDocument) + " points after flattening");
  }

  static int piecesFor(double bound, double tol) {
    if (!(bound > 0.0)) return 1;
    const double n = std::ceil(std::sqrt(bound / tol));
    return static_cast<int>(std::clamp(n, 1.0, static_cast<double>(kMaxPiecesPerCurve)));
  }

  void cubic(std::vector<Vec2>& out, const Vec2& p0, const Vec2& p1, const Vec2& p2, const Vec2& p3,
             double tol) {
    // |B''| <= 6 max(|p0 - 2p1 + p2|, |p1 - 2p2 + p3|); chord error <= |B''| / (8 n^2).
    const double m = 6.0 * std::max((p0 - 2 * p1 + p2).norm(), (p1 - 2 * p2 + p3).norm());
    const int n = piecesFor(m / 8.0, tol);
    addPoints(static_cast<std::size_t>(n));
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n, u = 1.0 - t;
      out.push_back(u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3);
    }
  }

  void quadratic(std::vector<Vec2>& out, const Vec2& p0, const Vec2& p1, const Vec2& p2,
                 double tol) {
    const double m = 2.0 * (p0 - 2 * p1 + p2).norm();
    const int n = piecesFor(m / 8.0, tol);
    addPoints(static_cast<std::size_t>(n));
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n, u = 1.0 - t;
      out.push_back(u * u * p0 + 2 * u * t * p1 + t * t * p2);
    }
  }

  // Elliptical arc from p0 to p1 (SVG 1.1 appendix F.6.5, endpoint to centre conversion).
  void arc(std::vector<Vec2>& out, const Vec2& p0, double rx, double ry, double phiDeg, bool large,
           bool sweep, const Vec2& p1, double tol) {
    rx = std::abs(rx);
    ry = std::abs(ry);
    if (p0 == p1) return;
    if (rx == 0.0 || ry == 0.0) {
      addPoints(1);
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
      addPoints(1);
      out.push_back(p1);
      return;
    }
    // Sagitta r (1 - cos(d/2)) <= tol.
    const double r = std::max(rx, ry);
    const double step = r > tol ? 2.0 * std::acos(1.0 - tol / r) : std::numbers::pi / 2.0;
    // Clamp before converting: a huge radius makes step 0 (found by fuzz_svg), and with a zero
    // sweep the count is 0 / 0 (also found by fuzz_svg): one piece then.
    double pieces = std::ceil(std::abs(dtheta) / step);
    if (!(pieces >= 1.0)) pieces = 1.0;
    const int n = static_cast<int>(std::min(pieces, double(kMaxPiecesPerCurve)));
    addPoints(static_cast<std::size_t>(n));
    for (int i = 1; i <= n; ++i) {
      const double t = theta1 + dtheta * i / n;
      const Vec2 e(rx * std::cos(t), ry * std::sin(t));
      out.push_back(i == n ? p1
                           : Vec2(centre + Vec2(c * e.x() - s * e.y(), s * e.x() + c * e.y())));
    }
  }

  // ---- elements ---------------------------------------------------------------------------

  void emit(std::vector<Vec2> points, bool closed, const Affine& xf, const Style& st,
            const std::string& name) {
    if (points.size() < 2) return;
    SketchStroke stroke;
    stroke.name = name;
    for (Vec2& p : points) p = xf(p);
    stroke.points = std::move(points);
    stroke.closed = closed;
    stroke.color = st.stroke;
    if (st.width) stroke.width = *st.width * std::sqrt(std::abs(xf.a.determinant()));
    if (stroke.width && !(*stroke.width > 0.0 && std::isfinite(*stroke.width)))
      stroke.width.reset();
    for (const Vec2& p : stroke.points)
      if (!p.allFinite()) fail(current_, "a transformed point is not finite");
    sketch_.strokes.push_back(std::move(stroke));
  }

  void path(std::string_view d, const Affine& xf, const Style& st, const std::string& where,
            const std::string& name) {
    const double tol = kSvgFlatteningTolerance / std::max(xf.maxScale(), 1e-300);
    std::vector<Vec2> current;
    bool closed = false;
    int subpath = 0;
    Vec2 pen(0, 0), start(0, 0), lastControl(0, 0);
    char lastCommand = 0;
    auto flush = [&] {
      emit(std::move(current), closed, xf, st,
           subpath == 0 ? name : name + "." + std::to_string(subpath));
      if (current.size() >= 2 || true) ++subpath;
      current.clear();
      closed = false;
    };
    std::size_t pos = 0;
    char command = 0;
    auto read = [&](double& v) {
      if (!scanNumber(d, pos, v, where))
        fail(where, std::string("command ") + command + " expects more numbers");
    };
    auto readFlag = [&](bool& flag) {
      while (pos < d.size() && (std::isspace(static_cast<unsigned char>(d[pos])) || d[pos] == ','))
        ++pos;
      if (pos >= d.size() || (d[pos] != '0' && d[pos] != '1'))
        fail(where, "arc flag must be 0 or 1");
      flag = d[pos] == '1';
      ++pos;
    };
    auto ensureStarted = [&] {
      if (current.empty()) {
        current.push_back(pen);
        addPoints(1);
      }
    };
    while (true) {
      while (pos < d.size() && (std::isspace(static_cast<unsigned char>(d[pos])) || d[pos] == ','))
        ++pos;
      if (pos >= d.size()) break;
      const char c = d[pos];
      if (std::isalpha(static_cast<unsigned char>(c))) {
        command = c;
        ++pos;
      } else if (command == 0) {
        fail(where, "path data must start with a command, got '" + std::string(1, c) + "'");
      } else if (command == 'Z' || command == 'z') {
        fail(where, "unexpected number after Z");
      }
      const bool rel = std::islower(static_cast<unsigned char>(command));
      const Vec2 base = rel ? pen : Vec2(0, 0);
      switch (std::toupper(static_cast<unsigned char>(command))) {
        case 'M': {
          double x, y;
          read(x);
          read(y);
          if (!current.empty()) flush();
          pen = base + Vec2(x, y);
          start = pen;
          current.push_back(pen);
          addPoints(1);
          command = rel ? 'l' : 'L';  // following pairs are line-to
          break;
        }
        case 'L': {
          double x, y;
          read(x);
          read(y);
          ensureStarted();
          pen = base + Vec2(x, y);
          current.push_back(pen);
          addPoints(1);
          break;
        }
        case 'H': {
          double x;
          read(x);
          ensureStarted();
          pen = Vec2(rel ? pen.x() + x : x, pen.y());
          current.push_back(pen);
          addPoints(1);
          break;
        }
        case 'V': {
          double y;
          read(y);
          ensureStarted();
          pen = Vec2(pen.x(), rel ? pen.y() + y : y);
          current.push_back(pen);
          addPoints(1);
          break;
        }
        case 'C': {
          double v[6];
          for (double& x : v) read(x);
          ensureStarted();
          const Vec2 p1 = base + Vec2(v[0], v[1]), p2 = base + Vec2(v[2], v[3]),
                     p3 = base + Vec2(v[4], v[5]);
          cubic(current, pen, p1, p2, p3, tol);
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
          cubic(current, pen, p1, p2, p3, tol);
          lastControl = p2;
          pen = p3;
          break;
        }
        case 'Q': {
          double v[4];
          for (double& x : v) read(x);
          ensureStarted();
          const Vec2 p1 = base + Vec2(v[0], v[1]), p2 = base + Vec2(v[2], v[3]);
          quadratic(current, pen, p1, p2, tol);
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
          quadratic(current, pen, p1, p2, tol);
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
          arc(current, pen, rx, ry, phi, large, sweepFlag, p1, tol);
          pen = p1;
          break;
        }
        case 'Z': {
          if (!current.empty()) {
            if (current.back() != start) {
              current.push_back(start);
              addPoints(1);
            }
            closed = true;
            flush();
          }
          pen = start;
          break;
        }
        default: fail(where, "unknown path command '" + std::string(1, command) + "'");
      }
      lastCommand = command;
    }
    if (!current.empty()) flush();
  }

  std::vector<Vec2> pointsAttribute(const pugi::xml_node& node, const std::string& where) {
    const std::vector<double> v =
        numberList(node.attribute("points").value(), where + " attribute points");
    if (v.size() % 2 != 0)
      fail(where + " attribute points",
           "expected an even count of numbers, got " + std::to_string(v.size()));
    addPoints(v.size() / 2);
    std::vector<Vec2> out;
    for (std::size_t i = 0; i + 1 < v.size(); i += 2) out.emplace_back(v[i], v[i + 1]);
    return out;
  }

  std::vector<Vec2> ellipse(const Vec2& c, double rx, double ry, double tol,
                            const std::string& where) {
    if (!(rx > 0.0) || !(ry > 0.0)) fail(where, "radius must be > 0");
    const double r = std::max(rx, ry);
    const double step = r > tol ? 2.0 * std::acos(1.0 - tol / r) : std::numbers::pi / 2.0;
    const int n = static_cast<int>(
        std::clamp(std::ceil(2.0 * std::numbers::pi / step), 8.0, double(kMaxPiecesPerCurve)));
    addPoints(static_cast<std::size_t>(n) + 1);
    std::vector<Vec2> out;
    for (int i = 0; i <= n; ++i) {
      const double t = 2.0 * std::numbers::pi * (i % n) / n;
      out.push_back(c + Vec2(rx * std::cos(t), ry * std::sin(t)));
    }
    return out;
  }

  void walk(const pugi::xml_node& node, const Affine& parent, const Style& parentStyle, int depth) {
    if (depth > kMaxDepth)
      fail(current_, "elements nested deeper than " + std::to_string(kMaxDepth));
    for (pugi::xml_node child = node.first_child(); child; child = child.next_sibling()) {
      if (child.type() != pugi::node_element) continue;
      const std::string tag = localName(child);
      static const char* kSkipped[] = {"defs",           "clipPath",       "mask",     "symbol",
                                       "marker",         "pattern",        "metadata", "title",
                                       "desc",           "style",          "text",     "script",
                                       "linearGradient", "radialGradient", "filter",   "image"};
      if (std::find(std::begin(kSkipped), std::end(kSkipped), tag) != std::end(kSkipped)) continue;
      const int ordinal = ++counts_[tag];
      std::string where = tag + "#" + std::to_string(ordinal);
      const std::string id = child.attribute("id").value();
      if (!id.empty()) where += " (id " + id + ")";
      current_ = where;
      const std::string name = id.empty() ? tag + std::to_string(ordinal) : id;
      Affine xf = parent;
      if (auto t = child.attribute("transform"))
        xf = parent.then(transform(t.value(), where + " attribute transform"));
      const Style st = style(child, parentStyle, where);
      const double tol = kSvgFlatteningTolerance / std::max(xf.maxScale(), 1e-300);
      if (tag == "g" || tag == "svg" || tag == "a" || tag == "switch") {
        walk(child, xf, st, depth + 1);
      } else if (tag == "path") {
        path(child.attribute("d").value(), xf, st, where + " attribute d", name);
      } else if (tag == "polyline" || tag == "polygon") {
        std::vector<Vec2> pts = pointsAttribute(child, where);
        const bool closed = tag == "polygon";
        if (closed && pts.size() >= 2 && pts.back() != pts.front()) pts.push_back(pts.front());
        emit(std::move(pts), closed, xf, st, name);
      } else if (tag == "line") {
        const Vec2 a(number(child, "x1", where, 0.0), number(child, "y1", where, 0.0));
        const Vec2 b(number(child, "x2", where, 0.0), number(child, "y2", where, 0.0));
        addPoints(2);
        emit({a, b}, false, xf, st, name);
      } else if (tag == "rect") {
        const double x = number(child, "x", where, 0.0), y = number(child, "y", where, 0.0);
        const double w = number(child, "width", where, 0.0),
                     h = number(child, "height", where, 0.0);
        if (!(w > 0.0) || !(h > 0.0)) continue;  // SVG: a zero-size rect is not rendered
        addPoints(5);
        emit({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}, {x, y}}, true, xf, st, name);
      } else if (tag == "circle") {
        const double r = number(child, "r", where, 0.0);
        if (!(r > 0.0)) continue;
        emit(ellipse({number(child, "cx", where, 0.0), number(child, "cy", where, 0.0)}, r, r, tol,
                     where),
             true, xf, st, name);
      } else if (tag == "ellipse") {
        const double rx = number(child, "rx", where, 0.0), ry = number(child, "ry", where, 0.0);
        if (!(rx > 0.0) || !(ry > 0.0)) continue;
        emit(ellipse({number(child, "cx", where, 0.0), number(child, "cy", where, 0.0)}, rx, ry,
                     tol, where),
             true, xf, st, name);
      }
      // Other elements draw no strokes.
    }
  }

  std::string source_;
  Sketch sketch_;
  std::map<std::string, int> counts_;
  std::string current_ = "svg";
  std::size_t total_ = 0;
};

}  // namespace

Sketch parseSvg(const std::string& text, const std::string& source) {
  return SvgReader(source).read(text);
}

}  // namespace sc::fitting
