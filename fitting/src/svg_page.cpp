// The page of an SVG document: its size in rendered px from the root's width, height,
// viewBox and preserveAspectRatio (SVG 1.1 sections 7.7, 7.8; CSS px, 96 per inch), and the
// map from user units to page px.
#include <algorithm>
#include <set>

#include "svg_internal.h"

namespace sc::fitting::svg {

Page readPage(const Context& ctx, const pugi::xml_node& root, const std::string& where) {
  Page page;
  // A percentage (of a viewport the file does not give) leaves the size unknown.
  auto size = [&](const char* name) -> std::optional<double> {
    const pugi::xml_attribute a = root.attribute(name);
    const std::string value = a.value();
    if (!a || value.find('%') != std::string::npos || value.empty()) return std::nullopt;
    const double v = ctx.length(value, where + " attribute " + name);
    if (v < 0.0 || v > kMaxPagePx)
      ctx.fail(where + " attribute " + name, "must be >= 0 and <= 1e15");
    return v > 0.0 ? std::optional<double>(v) : std::nullopt;
  };
  std::optional<double> width = size("width"), height = size("height");
  const pugi::xml_attribute vbAttr = root.attribute("viewBox");
  if (!vbAttr) {
    page.width = width.value_or(0.0);
    page.height = height.value_or(0.0);
    page.viewport = Vec2(page.width, page.height);
    return page;
  }
  const std::vector<double> v = ctx.numberList(vbAttr.value(), where + " attribute viewBox");
  if (v.size() != 4 || !(v[2] > 0.0) || !(v[3] > 0.0))
    ctx.fail(where + " attribute viewBox",
             "expected 4 numbers 'min-x min-y width height' with width, height > 0");
  if (!width && !height) {
    width = v[2];
    height = v[3];
  } else if (!width) {
    width = *height * v[2] / v[3];
  } else if (!height) {
    height = *width * v[3] / v[2];
  }
  double sx = *width / v[2], sy = *height / v[3];
  Vec2 offset(0, 0);
  // SVG 1.1 section 7.8: "[defer] <align> [meet | slice]", default xMidYMid meet.
  std::string align = "xmidymid", fit = "meet";
  {
    std::string par = root.attribute("preserveAspectRatio").value();
    std::transform(par.begin(), par.end(), par.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::vector<std::string> words;
    std::string word;
    for (char c : par + " ") {
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!word.empty() && word != "defer") words.push_back(word);
        word.clear();
      } else {
        word += c;
      }
    }
    if (!words.empty()) align = words[0];
    if (words.size() > 1) fit = words[1];
    static const std::set<std::string> kAligns = {"none",     "xminymin", "xmidymin", "xmaxymin",
                                                  "xminymid", "xmidymid", "xmaxymid", "xminymax",
                                                  "xmidymax", "xmaxymax"};
    if (!kAligns.count(align) || (fit != "meet" && fit != "slice") || words.size() > 2)
      ctx.fail(where + " attribute preserveAspectRatio",
               "expected none or xMinYMin ... xMaxYMax, then meet or slice, got '" +
                   std::string(root.attribute("preserveAspectRatio").value()) + "'");
  }
  if (align != "none") {
    const double s = fit == "meet" ? std::min(sx, sy) : std::max(sx, sy);
    sx = sy = s;
    const double freeX = *width - v[2] * s, freeY = *height - v[3] * s;
    const std::string ax = align.substr(1, 3), ay = align.substr(5, 3);
    offset = Vec2(ax == "min"   ? 0.0
                  : ax == "mid" ? freeX / 2
                                : freeX,
                  ay == "min"   ? 0.0
                  : ay == "mid" ? freeY / 2
                                : freeY);
  }
  page.canvas.a = Eigen::DiagonalMatrix<double, 2>(sx, sy);
  page.canvas.b = offset - Vec2(v[0] * sx, v[1] * sy);
  page.width = *width;
  page.height = *height;
  // With preserveAspectRatio="none" the two scales differ: their geometric mean.
  page.pixelsPerUnit = std::sqrt(sx * sy);
  page.viewport = Vec2(v[2], v[3]);
  return page;
}

}  // namespace sc::fitting::svg
