// The SVG reader on whole drawings: units and the page, paint and its inheritance, hidden
// elements, roles, origins and order, <use>, <text>, the page colour, JSON sketch fields,
// and that the bundled drawings read as before.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "superclothoid/fitting/sketch.h"

namespace sc {
using namespace sc::geometry;
using namespace sc::fitting;
namespace {

// Points computed by a few affine operations: exact up to rounding.
constexpr double kExact = 1e-9;
// The mm and px pages differ only by the rounding of 96 / 25.4 and the viewBox scale.
constexpr double kSameRelative = 1e-9;
constexpr double kMmToPx = 96.0 / 25.4;

Sketch svg(const std::string& body, const std::string& root = R"svg(width="200" height="100")svg") {
  return parseSvg(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" "
      "xmlns:sodipodi=\"http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd\" " +
          root + ">" + body + "</svg>",
      "drawing.svg");
}

std::string svgError(const std::string& body, const std::string& root = R"svg(width="200")svg") {
  try {
    svg(body, root);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const SketchStroke& stroke(const Sketch& s, const std::string& name) {
  for (const SketchStroke& k : s.strokes)
    if (k.name == name) return k;
  throw std::runtime_error("no stroke " + name);
}

// ---- 1. units ---------------------------------------------------------------------------

TEST(SvgUnits, AMillimetrePageReadsInPixels) {
  const std::string body =
      R"svg(<path d="M 10 20 C 50 0 100 80 150 40" stroke="#000" stroke-width="0.5" fill="none"/>)svg"
      R"svg(<text x="20" y="280" font-size="4">A</text>)svg";
  const Sketch mm = svg(body, R"svg(width="210mm" height="297mm" viewBox="0 0 210 297")svg");
  EXPECT_NEAR(mm.width, 210 * kMmToPx, kExact);    // 793.7 px
  EXPECT_NEAR(mm.height, 297 * kMmToPx, kExact);   // 1122.5 px
  EXPECT_NEAR(mm.pixelsPerUnit, kMmToPx, kExact);  // 3.7795
  const SketchStroke& k = mm.strokes.at(0);
  EXPECT_LT((k.points.front() - Vec2(10, 20) * kMmToPx).norm(), kExact);
  EXPECT_NEAR(*k.width, 0.5 * kMmToPx, kExact);
  EXPECT_NEAR(mm.texts.at(0).fontSize, 4 * kMmToPx, kExact);

  // The same drawing saved in px: every coordinate times 96 / 25.4.
  const double f = kMmToPx;
  std::ostringstream px;
  px.precision(17);
  px << "<path d=\"M " << 10 * f << " " << 20 * f << " C " << 50 * f << " 0 " << 100 * f << " "
     << 80 * f << " " << 150 * f << " " << 40 * f << "\" stroke=\"#000\" stroke-width=\"" << 0.5 * f
     << "\" fill=\"none\"/><text x=\"" << 20 * f << "\" y=\"" << 280 * f << "\" font-size=\""
     << 4 * f << "\">A</text>";
  std::ostringstream root;
  root.precision(17);
  root << "width=\"" << 210 * f << "\" height=\"" << 297 * f << "\"";
  const Sketch p = svg(px.str(), root.str());
  EXPECT_NEAR(p.width, mm.width, kSameRelative * mm.width);
  EXPECT_EQ(p.pixelsPerUnit, 1.0);
  ASSERT_EQ(p.strokes.at(0).points.size(), k.points.size());
  for (std::size_t i = 0; i < k.points.size(); ++i)
    EXPECT_LT((p.strokes[0].points[i] - k.points[i]).norm(), kSameRelative * k.points[i].norm());
  EXPECT_NEAR(*p.strokes[0].width, *k.width, kSameRelative * *k.width);
  EXPECT_NEAR(p.texts.at(0).fontSize, mm.texts[0].fontSize, kSameRelative * 16);
  EXPECT_LT((p.texts[0].position - mm.texts[0].position).norm(), kSameRelative * 1000);
}

TEST(SvgUnits, EveryUnitOfTheRootSize) {
  const std::pair<const char*, double> cases[] = {
      {"100", 100.0}, {"100px", 100.0}, {"1in", 96.0},   {"72pt", 96.0},
      {"6pc", 96.0},  {"2.54cm", 96.0}, {"25.4mm", 96.0}};
  for (const auto& [width, px] : cases) {
    const Sketch s = svg("", std::string("width=\"") + width + "\" height=\"10\"");
    EXPECT_NEAR(s.width, px, kExact) << width;
  }
  // A percentage is a fraction of a viewport the file does not give: the viewBox decides.
  const Sketch pct = svg(R"svg(<path d="M 1 1 L 2 2" stroke="red"/>)svg",
                         R"svg(width="100%" height="100%" viewBox="0 0 300 150")svg");
  EXPECT_EQ(pct.width, 300);
  EXPECT_EQ(pct.height, 150);
  EXPECT_EQ(pct.pixelsPerUnit, 1.0);
  EXPECT_EQ(svg("", R"svg(width="100%")svg").width, 0.0);
  // Only one of width and height: the other follows the viewBox's aspect ratio.
  EXPECT_NEAR(svg("", R"svg(width="400" viewBox="0 0 200 100")svg").height, 200, kExact);
}

TEST(SvgUnits, PreserveAspectRatio) {
  const std::string body = R"svg(<path d="M 0 0 L 100 100" stroke="red"/>)svg";
  // Default xMidYMid meet: scale min(200/100, 100/100) = 1, centred: x offset (200 - 100) / 2.
  const Sketch meet = svg(body, R"svg(width="200" height="100" viewBox="0 0 100 100")svg");
  EXPECT_LT((meet.strokes[0].points[0] - Vec2(50, 0)).norm(), kExact);
  EXPECT_LT((meet.strokes[0].points[1] - Vec2(150, 100)).norm(), kExact);
  EXPECT_EQ(meet.pixelsPerUnit, 1.0);
  // none: each axis scaled on its own.
  const Sketch none = svg(
      body, R"svg(width="200" height="100" viewBox="0 0 100 100" preserveAspectRatio="none")svg");
  EXPECT_LT((none.strokes[0].points[1] - Vec2(200, 100)).norm(), kExact);
  EXPECT_NEAR(none.pixelsPerUnit, std::sqrt(2.0), kExact);
  // xMaxYMin slice: scale max(2, 1) = 2, the right edge aligned: x offset 200 - 200 = 0,
  // y offset 0 (the bottom half is cut).
  const Sketch slice = svg(
      body,
      R"svg(width="200" height="100" viewBox="10 0 100 100" preserveAspectRatio="xMaxYMin slice")svg");
  EXPECT_LT((slice.strokes[0].points[0] - Vec2(-20, 0)).norm(), kExact);
  EXPECT_LT((slice.strokes[0].points[1] - Vec2(180, 200)).norm(), kExact);
  EXPECT_NE(svgError("", R"svg(viewBox="0 0 1 1" preserveAspectRatio="xMidYMad")svg"), "no error");
}

// ---- 2. paint ---------------------------------------------------------------------------

TEST(SvgPaint, InitialValuesInheritanceAndStyleWins) {
  const Sketch s = svg(R"svg(
    <path id="plain" d="M 0 0 L 10 0 L 10 10 Z"/>
    <g stroke="blue" stroke-width="4" fill="none" stroke-linecap="round" style="stroke-linejoin:bevel">
      <path id="inherits" d="M 0 0 L 10 0"/>
      <path id="own" d="M 0 0 L 10 0" stroke="red" style="stroke:#00ff00; stroke-width:2px"
            fill="yellow" fill-rule="evenodd" stroke-miterlimit="10"/>
      <g transform="scale(3)"><path id="scaled" d="M 0 0 L 10 0"/></g>
    </g>)svg");
  const SketchStroke& plain = stroke(s, "plain");
  EXPECT_EQ(plain.paint.fill, "#000000");        // SVG: the initial fill is black
  EXPECT_FALSE(plain.paint.stroke.has_value());  // ... and the stroke none
  EXPECT_FALSE(plain.color.has_value());
  EXPECT_FALSE(plain.width.has_value());
  const SketchStroke& inherits = stroke(s, "inherits");
  EXPECT_EQ(inherits.color, "#0000ff");
  EXPECT_EQ(inherits.width, 4.0);
  EXPECT_FALSE(inherits.paint.fill.has_value());
  EXPECT_EQ(inherits.paint.cap, LineCap::Round);
  EXPECT_EQ(inherits.paint.join, LineJoin::Bevel);
  EXPECT_EQ(inherits.paint.miterLimit, 4.0);
  const SketchStroke& own = stroke(s, "own");
  EXPECT_EQ(own.color, "#00ff00");  // the style attribute wins over the presentation attribute
  EXPECT_EQ(own.paint.stroke, "#00ff00");
  EXPECT_EQ(own.width, 2.0);
  EXPECT_EQ(own.paint.fill, "#ffff00");
  EXPECT_TRUE(own.paint.evenOdd);
  EXPECT_EQ(own.paint.miterLimit, 10.0);
  EXPECT_EQ(stroke(s, "scaled").width, 12.0);  // the width is scaled by the transform
}

TEST(SvgPaint, OpacitiesMultiplyDownTheTree) {
  const Sketch s = svg(R"svg(
    <g opacity="0.5"><g style="opacity:50%">
      <path id="a" d="M 0 0 L 10 0" stroke="#123456" stroke-opacity="0.4" fill="red"
            fill-opacity="0.25" opacity="0.8"/>
    </g></g>
    <path id="b" d="M 0 0 L 10 0" stroke="rgba(255, 0, 0, 0.5)" fill="#00ff0080"/>
    <path id="c" d="M 0 0 L 10 0" stroke="#f008" fill="rgb(100%, 50%, 0%)"/>)svg");
  const SketchStroke& a = stroke(s, "a");
  EXPECT_NEAR(a.paint.opacity, 0.5 * 0.5 * 0.8, kExact);  // group opacity, approximated
  EXPECT_NEAR(a.paint.strokeOpacity, 0.4, kExact);
  EXPECT_NEAR(a.paint.fillOpacity, 0.25, kExact);
  const SketchStroke& b = stroke(s, "b");
  EXPECT_EQ(b.paint.stroke, "#ff0000");
  EXPECT_NEAR(b.paint.strokeOpacity, 0.5, kExact);  // the colour's alpha goes to the opacity
  EXPECT_EQ(b.paint.fill, "#00ff00");
  EXPECT_NEAR(b.paint.fillOpacity, 128.0 / 255.0, kExact);
  const SketchStroke& c = stroke(s, "c");
  EXPECT_EQ(c.paint.stroke, "#ff0000");
  EXPECT_NEAR(c.paint.strokeOpacity, 136.0 / 255.0, kExact);
  EXPECT_EQ(c.paint.fill, "#ff8000");  // 50% of 255 = 127.5, rounded
}

TEST(SvgPaint, NamedColoursCurrentColorAndGradients) {
  const Sketch s = svg(R"svg(
    <defs>
      <linearGradient id="stops"><stop offset="0" stop-color="#ff0000"/>
        <stop offset="1" style="stop-color:#0000ff;stop-opacity:0.5"/></linearGradient>
      <radialGradient id="ref" xlink:href="#stops"/>
      <linearGradient id="empty"/>
    </defs>
    <g color="darkslategray">
      <path id="current" d="M 0 0 L 10 0" stroke="currentColor" fill="currentcolor" color="tomato"/>
      <path id="inherited" d="M 0 0 L 10 0" stroke="currentColor"/>
    </g>
    <path id="named" d="M 0 0 L 10 0" stroke="LightGoldenrodYellow" fill="DarkOliveGreen"/>
    <path id="gradient" d="M 0 0 L 10 0 L 5 5 Z" fill="url(#ref)" stroke="url(#missing) green"/>
    <path id="nostops" d="M 0 0 L 10 0 L 5 5 Z" fill="url(#empty)" stroke="black"/>
    <path id="icc" d="M 0 0 L 10 0" stroke="#ff0000 icc-color(acmecmyk, 0.11, 0.48, 0.83, 0.00)"/>)svg");
  EXPECT_EQ(stroke(s, "current").paint.stroke, "#ff6347");
  EXPECT_EQ(stroke(s, "current").paint.fill, "#ff6347");
  EXPECT_EQ(stroke(s, "inherited").paint.stroke, "#2f4f4f");
  EXPECT_EQ(stroke(s, "named").paint.stroke, "#fafad2");
  EXPECT_EQ(stroke(s, "named").paint.fill, "#556b2f");
  const SketchStroke& g = stroke(s, "gradient");
  EXPECT_EQ(g.paint.fill, "#800080");  // the stops averaged: (255 + 0) / 2 = 127.5 -> 0x80
  EXPECT_NEAR(g.paint.fillOpacity, 0.75, kExact);
  EXPECT_EQ(g.paint.stroke, "#008000");  // url() with a fallback colour
  EXPECT_FALSE(stroke(s, "nostops").paint.fill.has_value());
  EXPECT_EQ(stroke(s, "icc").paint.stroke, "#ff0000");
}

TEST(SvgPaint, BadValuesAreErrorsNamingTheElementAndProperty) {
  EXPECT_NE(svgError(R"svg(<path id="p" d="M 0 0 L 1 1" stroke="blak"/>)svg")
                .find("drawing.svg: path 'p' (line 1) attribute stroke: unknown colour 'blak'"),
            std::string::npos)
      << svgError(R"svg(<path id="p" d="M 0 0 L 1 1" stroke="blak"/>)svg");
  EXPECT_NE(svgError(R"svg(<path d="M 0 0 L 1 1" style="fill-opacity:lots"/>)svg")
                .find("path 'path1' (line 1) style fill-opacity: expected an opacity"),
            std::string::npos);
  EXPECT_NE(
      svgError(R"svg(<path d="M 0 0 L 1 1" stroke="red" stroke-width="-2"/>)svg").find(">= 0"),
      std::string::npos);
  EXPECT_NE(
      svgError(R"svg(<path d="M 0 0 L 1 1" stroke-linecap="pointy"/>)svg").find("butt, round"),
      std::string::npos);
}

// Illustrator's exports style by class: <style> rules with simple selectors, between the
// presentation attributes and the style attribute (CSS 2.1 section 6.4).
TEST(SvgPaint, StyleSheetRulesBySpecificity) {
  const Sketch s = svg(R"svg(<defs><style type="text/css"><![CDATA[
      /* comment { fill: red } */
      .st0 { fill: none; stroke: #112233; stroke-width: 2 }
      path.st1, #special { stroke: red }
      #special { stroke: blue }
      .st1 { stroke: green; stroke-width: 5 }
      g .st0, a:hover, [x] { stroke: magenta }
      @media print { .st0 { stroke: yellow } }
      * { stroke-linecap: round }
    ]]></style></defs>
    <path class="st0" d="M 0 0 L 1 1" stroke="black"/>
    <path class="st0 st1" d="M 0 0 L 1 1"/>
    <path id="special" class="st1" d="M 0 0 L 1 1" style="stroke-width: 7"/>)svg");
  ASSERT_EQ(s.strokes.size(), 3u);
  EXPECT_EQ(s.strokes[0].color, "#112233");  // the rule beats the presentation attribute
  EXPECT_FALSE(s.strokes[0].paint.fill.has_value());
  EXPECT_EQ(s.strokes[0].paint.cap, LineCap::Round);
  EXPECT_EQ(s.strokes[1].color, "#ff0000");  // path.st1 (11) beats .st1 (10), written later
  EXPECT_EQ(s.strokes[1].width, 5.0);
  EXPECT_EQ(s.strokes[2].color, "#0000ff");  // #special (100), the later of the two
  EXPECT_EQ(s.strokes[2].width, 7.0);        // the style attribute wins
}

// ---- 3. hidden elements -------------------------------------------------------------------

TEST(SvgHidden, HiddenElementsAreLeftOutAndListed) {
  const Sketch s = svg(R"svg(<path id="shown" d="M 0 0 L 1 1" stroke="red"/>
<path id="none" d="M 0 0 L 1 1" stroke="red" style="display:none"/>
<g inkscape:groupmode="layer" inkscape:label="Sketch" style="display:none">
  <path id="in-layer" d="M 0 0 L 1 1" stroke="red" style="display:inline"/>
</g>
<g id="grp" display="none"><text id="t" x="1" y="1">hi</text></g>
<g visibility="hidden">
  <path id="invisible" d="M 0 0 L 1 1" stroke="red"/>
  <path id="visible-again" d="M 0 0 L 1 1" stroke="red" visibility="visible"/>
</g>
<g opacity="0"><path id="transparent" d="M 0 0 L 1 1" stroke="red"/></g>
<path id="nothing" d="M 0 0 L 1 1 Z" fill="none"/>
<path id="zero-alpha" d="M 0 0 L 1 1 Z" fill="red" fill-opacity="0" stroke="blue" stroke-opacity="0"/>
<line id="fill-only" x2="5"/>
<path id="role" d="M 0 0 L 1 1" stroke="red" data-role="hidden"/>
<defs><path id="in-defs" d="M 0 0 L 1 1" stroke="red"/></defs>
<symbol><path id="in-symbol" d="M 0 0 L 1 1" stroke="red"/></symbol>
<path id="collapse" d="M 0 0 L 1 1" stroke="red" style="visibility:collapse"/>
<image href="cat.png" width="5" height="5"/><flowRoot id="flow"/>)svg");
  ASSERT_EQ(s.strokes.size(), 2u);
  EXPECT_EQ(s.strokes[0].name, "shown");
  EXPECT_EQ(s.strokes[1].name, "visible-again");
  EXPECT_TRUE(s.texts.empty());
  EXPECT_EQ(s.images.size(), 1u);  // a photograph is read (SvgImage below), not hidden
  const std::vector<std::string> expected = {
      "path 'none' (line 2): display:none",
      "path 'in-layer' (line 4): display:none (hidden layer 'Sketch')",
      "text 't' (line 6): display:none on g 'grp' (line 6)",
      "path 'invisible' (line 8): visibility:hidden",
      "path 'transparent' (line 11): opacity 0",
      "path 'nothing' (line 12): nothing to paint (no fill and no stroke, or both transparent)",
      "path 'zero-alpha' (line 13): nothing to paint (no fill and no stroke, or both "
      "transparent)",
      "line 'fill-only' (line 14): nothing to paint (a line without a stroke)",
      "path 'role' (line 15): data-role hidden",
      "path 'collapse' (line 18): visibility:collapse",
      "flowRoot 'flow' (line 19): flowed text is not read (Inkscape: Text > Convert to Text)"};
  EXPECT_EQ(s.hidden, expected);
}

// An <image> is placed through its groups' transforms, in page px; a rotated one is refused.
TEST(SvgImage, PlacedThroughTransformsAndRefusedWhenRotated) {
  const Sketch s = svg(R"svg(<g transform="translate(10 20) scale(2)">
  <image id="photo" x="1" y="2" width="30" height="40" xlink:href="cat.png"
         preserveAspectRatio="none" data-role="clean-plate"/></g>
<image href="data:image/png;base64,AAAA" width="5" height="6"/>)svg");
  ASSERT_EQ(s.images.size(), 2u);
  constexpr double kExact = 1e-12;  // affine maps of small integers
  EXPECT_EQ(s.images[0].href, "cat.png");
  EXPECT_NEAR(s.images[0].min.x(), 12.0, kExact);
  EXPECT_NEAR(s.images[0].min.y(), 24.0, kExact);
  EXPECT_NEAR(s.images[0].max.x(), 72.0, kExact);
  EXPECT_NEAR(s.images[0].max.y(), 104.0, kExact);
  EXPECT_FALSE(s.images[0].keepAspect);
  EXPECT_EQ(s.images[0].role.value_or(""), "clean-plate");
  EXPECT_EQ(s.images[0].origin.element, "photo");
  EXPECT_TRUE(s.images[1].keepAspect);
  EXPECT_EQ(s.images[1].href.rfind("data:", 0), 0u);
  EXPECT_THROW(svg(R"svg(<image href="a.png" width="5" height="5" transform="rotate(10)"/>)svg"),
               InputError);
}

// ---- 4. roles -----------------------------------------------------------------------------

TEST(SvgRoles, NearestDataRoleWinsAndBadRolesAreErrors) {
  const Sketch s = svg(R"svg(
    <g data-role="static">
      <path id="a" d="M 0 0 L 1 1 M 5 5 L 6 6" stroke="red"/>
      <g data-role="attached"><path id="b" d="M 0 0 L 1 1" stroke="red"/>
        <path id="c" d="M 0 0 L 1 1" stroke="red" data-role="loop"/>
        <text data-role="rod" y="5">x</text></g>
    </g>
    <path id="d" d="M 0 0 L 1 1" stroke="red"/>)svg");
  EXPECT_EQ(stroke(s, "a").role, "static");
  EXPECT_EQ(stroke(s, "a.1").role, "static");  // every subpath has the element's role
  EXPECT_EQ(stroke(s, "b").role, "attached");
  EXPECT_EQ(stroke(s, "c").role, "loop");
  EXPECT_FALSE(stroke(s, "d").role.has_value());
  EXPECT_EQ(s.texts.at(0).role, "rod");
  const std::string bad =
      svgError("\n\n<path id=\"petal-1\" d=\"M 0 0 L 1 1\" data-role=\"flaot\"/>");
  EXPECT_NE(bad.find("drawing.svg: path 'petal-1' (line 3): data-role \"flaot\": expected rod, "
                     "attached, static, loop or hidden"),
            std::string::npos)
      << bad;
  EXPECT_NE(
      svgError(R"svg(<g data-role="Rod"><path d="M 0 0 L 1 1"/></g>)svg").find("g 'g1' (line 1)"),
      std::string::npos);
}

// ---- 5. origins and order -----------------------------------------------------------------

TEST(SvgOrigins, IdsLinesLayersOrderAndNames) {
  const Sketch s = svg(R"svg(
<g inkscape:groupmode="layer" inkscape:label="Plants" id="layer1">
  <path id="stem" d="M 0 0 L 1 1 M 2 2 L 3 3 Z M 9 9 M 4 4 L 5 5" stroke="red"/>
  <text x="1" y="2">label</text>
  <g><circle r="3" fill="green"/></g>
</g>
<path d="M 0 0 L 1 1" stroke="red"/>)svg");
  ASSERT_EQ(s.strokes.size(), 5u);
  // The first subpath keeps the element's name, later ones count every subpath (the lone
  // "M 9 9" is dropped but counted, as before).
  EXPECT_EQ(s.strokes[0].name, "stem");
  EXPECT_EQ(s.strokes[1].name, "stem.1");
  EXPECT_EQ(s.strokes[2].name, "stem.3");
  EXPECT_EQ(s.strokes[2].subpath, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.strokes[i].origin.element, "stem");
    EXPECT_EQ(s.strokes[i].origin.tag, "path");
    EXPECT_EQ(s.strokes[i].origin.line, 3);
    EXPECT_EQ(s.strokes[i].origin.layer, "Plants");
    EXPECT_EQ(s.strokes[i].order, 0);
  }
  EXPECT_EQ(s.texts.at(0).order, 1);  // texts and strokes share the document order
  EXPECT_EQ(s.texts[0].origin.describe(), "text 'text1' (line 4)");
  EXPECT_EQ(s.strokes[3].name, "circle1");
  EXPECT_EQ(s.strokes[3].order, 2);
  EXPECT_EQ(s.strokes[3].origin.layer, "Plants");
  EXPECT_EQ(s.strokes[4].name, "path2");
  EXPECT_EQ(s.strokes[4].origin.describe(), "path 'path2' (line 7)");
  EXPECT_EQ(s.strokes[4].origin.layer, "");
  EXPECT_EQ(s.strokes[4].order, 3);
}

// ---- 6. use -------------------------------------------------------------------------------

TEST(SvgUse, ClonesMoveInheritAndAreNamedAfterTheUse) {
  const Sketch s = svg(R"svg(
<defs><path id="petal" d="M 0 0 L 10 0"/>
  <g id="pair" stroke-width="3"><path d="M 0 0 L 1 0"/><circle id="dot" r="1"/></g></defs>
<symbol id="sym"><path d="M 0 0 L 0 1"/></symbol>
<path id="orig" d="M 0 0 L 1 1" stroke="red"/>
<use id="u1" xlink:href="#petal" x="5" y="7" stroke="blue" fill="none"
     transform="rotate(90)" data-role="attached"/>
<g transform="translate(100 0)"><use href="#pair" stroke="green" opacity="0.5"/></g>
<use xlink:href="#orig" y="10"/>
<use href="#sym" stroke="black"/>)svg");
  // rotate(90) then translate(5, 7): (10, 0) -> (15, 7) -> (-7, 15).
  const SketchStroke& u1 = stroke(s, "u1");
  EXPECT_LT((u1.points[0] - Vec2(-7, 5)).norm(), kExact);
  EXPECT_LT((u1.points[1] - Vec2(-7, 15)).norm(), kExact);
  EXPECT_EQ(u1.color, "#0000ff");  // the clone inherits from the use element
  EXPECT_EQ(u1.role, "attached");
  EXPECT_EQ(u1.origin.describe(), "use 'u1' (line 6)");
  // A group clone: one name per stroke, "use2", "use2.1" (the second use of the file).
  const SketchStroke& g0 = stroke(s, "use2");
  const SketchStroke& g1 = stroke(s, "use2.1");
  EXPECT_LT((g0.points[0] - Vec2(100, 0)).norm(), kExact);
  EXPECT_EQ(g0.width, 3.0);
  EXPECT_EQ(g0.color, "#008000");
  EXPECT_NEAR(g1.paint.opacity, 0.5, kExact);
  EXPECT_TRUE(g1.closed);
  EXPECT_EQ(g1.origin.element, "use2");
  EXPECT_NE(g0.order, g1.order);  // each cloned element keeps its place in the order
  // A clone of a drawn element: both are drawn.
  EXPECT_LT((stroke(s, "use3").points[1] - Vec2(1, 11)).norm(), kExact);
  EXPECT_LT((stroke(s, "orig").points[1] - Vec2(1, 1)).norm(), kExact);
  EXPECT_EQ(stroke(s, "use4").color, "#000000");  // a symbol through use
  EXPECT_EQ(s.strokes.size(), 6u);
}

TEST(SvgUse, RecursionAndMissingTargetsAreErrors) {
  EXPECT_NE(svgError(R"svg(<g id="a"><use id="self" href="#a"/></g>)svg")
                .find("use 'self' (line 1) attribute href: \"#a\" contains the use element"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<defs><use id="x" href="#y"/><use id="y" href="#x"/></defs>
                        <use href="#x"/>)svg")
                .find("refers back to itself"),
            std::string::npos);
  EXPECT_NE(
      svgError(R"svg(<use id="u" href="#nope"/>)svg").find("\"#nope\": no element has this id"),
      std::string::npos);
  // Clones of clones multiply: bounded by the point and element limits, not a hang.
  std::string body = R"svg(<defs><path id="l0" d="M 0 0 L 1 1" stroke="red"/>)svg";
  for (int i = 1; i <= 30; ++i)
    body += "<g id=\"l" + std::to_string(i) + "\"><use href=\"#l" + std::to_string(i - 1) +
            "\"/><use href=\"#l" + std::to_string(i - 1) + "\"/></g>";
  body += "</defs><use href=\"#l30\"/>";
  EXPECT_NE(svgError(body).find("more than"), std::string::npos);
}

// ---- 7. text ------------------------------------------------------------------------------

TEST(SvgText, LinesPositionsFontsAndFill) {
  const Sketch s = svg(R"svg(
<g transform="translate(10 20) rotate(30) scale(2)" font-family="'DejaVu Serif', serif">
  <text id="t" x="5 6 7" y="8" style="font-size:12pt;font-weight:bold;fill:#336699"
        text-anchor="middle">
    <tspan sodipodi:role="line" x="5" y="8">Hello <tspan font-style="italic">big</tspan>
      world</tspan>
    <tspan sodipodi:role="line" x="5" y="20" style="font-size:0.5em;fill:red">second</tspan>
    <tspan sodipodi:role="line" x="5" y="32"></tspan>
  </text>
</g>
<text x="1" y="2" font-weight="300" font-style="oblique">plain <tspan dx="3">words</tspan></text>
<text id="fill-on-lines" style="fill:none"><tspan sodipodi:role="line" y="5" style="fill:#0000ff">blue</tspan>
  <tspan sodipodi:role="line" y="9" visibility="hidden">hidden</tspan></text>
<text id="all-hidden" fill="none"><tspan y="1">a</tspan><tspan y="2" fill-opacity="0">b</tspan></text>)svg");
  ASSERT_EQ(s.texts.size(), 4u);
  EXPECT_EQ(s.texts[3].text, "blue");
  EXPECT_EQ(s.texts[3].paint.fill, "#0000ff");
  EXPECT_EQ(s.hidden, std::vector<std::string>{"text 'all-hidden' (line 14): nothing to paint (no "
                                               "fill and no stroke, or both transparent)"});
  const SketchText& a = s.texts[0];
  EXPECT_EQ(a.text, "Hello big world");
  const double c = std::cos(std::numbers::pi / 6), sn = std::sin(std::numbers::pi / 6);
  // (5, 8) scaled by 2, rotated by 30 degrees, moved by (10, 20).
  const Vec2 at(10 + 2 * (5 * c - 8 * sn), 20 + 2 * (5 * sn + 8 * c));
  EXPECT_LT((a.position - at).norm(), kExact);
  EXPECT_NEAR(a.angle, std::numbers::pi / 6, kExact);
  EXPECT_NEAR(a.fontSize, 2 * 12 * 96.0 / 72.0, kExact);  // 12 pt = 16 px, scaled by 2
  EXPECT_EQ(a.fontFamily, "DejaVu Serif");
  EXPECT_TRUE(a.bold);
  EXPECT_FALSE(a.italic);
  EXPECT_EQ(a.anchor, "middle");
  EXPECT_EQ(a.paint.fill, "#336699");
  EXPECT_EQ(a.origin.describe(), "text 't' (line 3)");
  const SketchText& b = s.texts[1];
  EXPECT_EQ(b.text, "second");
  EXPECT_NEAR(b.fontSize, 16.0, kExact);  // 0.5 em of 16 px, scaled by 2
  EXPECT_EQ(b.paint.fill, "#ff0000");
  EXPECT_LT((b.position - Vec2(10 + 2 * (5 * c - 20 * sn), 20 + 2 * (5 * sn + 20 * c))).norm(),
            kExact);
  EXPECT_EQ(b.order, a.order);  // lines of one text element
  const SketchText& p = s.texts[2];
  EXPECT_EQ(p.text, "plain words");
  EXPECT_LT((p.position - Vec2(1, 2)).norm(), kExact);
  EXPECT_EQ(p.fontSize, 16.0);  // the default
  EXPECT_EQ(p.fontFamily, "sans-serif");
  EXPECT_FALSE(p.bold);
  EXPECT_TRUE(p.italic);
  EXPECT_EQ(p.paint.fill, "#000000");
  EXPECT_EQ(p.anchor, "start");
}

// ---- 8. page colour -----------------------------------------------------------------------

TEST(SvgPage, NamedviewPageColour) {
  EXPECT_EQ(svg(R"svg(<sodipodi:namedview pagecolor="#FFFBE6"/>)svg").pageColor, "#fffbe6");
  EXPECT_FALSE(svg("").pageColor.has_value());
  EXPECT_NE(svgError(R"svg(<sodipodi:namedview pagecolor="paper"/>)svg").find("pagecolor"),
            std::string::npos);
}

// ---- 10. robustness -----------------------------------------------------------------------

TEST(SvgRobustness, MovetoFirstAndAbsurdNumbersAreErrors) {
  EXPECT_NE(svgError(R"svg(<path id="p" d="L 1 1"/>)svg")
                .find("path 'p' (line 1) attribute d: path data must start with a moveto"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<path d="M 0 0 L 1e16 0" stroke="red"/>)svg")
                .find("path 'path1' (line 1) attribute d: a point lies beyond 1e15 px"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<g transform="scale(1e300)"><g transform="scale(1e300)">
                        <path d="M 0 0 L 1 1" stroke="red"/></g></g>)svg")
                .find("not finite"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<path d="M 0 0 L 1 1" stroke="red" stroke-width="1e16"/>)svg")
                .find("stroke-width"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<text font-size="1e16">a</text>)svg").find("font-size"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<rect width="1e999" height="1"/>)svg")
                .find("rect 'rect1' (line 1) attribute width"),
            std::string::npos);
  EXPECT_NE(svgError(R"svg(<text x="1e400">a</text>)svg").find("out of range"), std::string::npos);
}

TEST(SvgShapes, RoundedRectanglesAndPercentages) {
  const Sketch s = svg(R"svg(<rect x="10" y="20" width="40" height="20" rx="5" stroke="red"/>
                          <rect x="0" y="0" width="10" height="4" ry="9" stroke="red"/>
                          <circle cx="50%" cy="50%" r="10%" stroke="red"/>)svg",
                       R"svg(viewBox="0 0 200 100")svg");
  const SketchStroke& r = s.strokes.at(0);
  EXPECT_TRUE(r.closed);
  EXPECT_LT((r.points.front() - r.points.back()).norm(), kExact);
  // Every point lies on the outline: on a straight side, or on a corner's circle of radius 5.
  for (const Vec2& p : r.points) {
    const Vec2 c(std::clamp(p.x(), 15.0, 45.0), std::clamp(p.y(), 25.0, 35.0));
    EXPECT_NEAR((p - c).norm(), 5.0, kExact) << p.transpose();
  }
  // rx takes ry's value, both clamped to half the sides: an ellipse quarter 5 x 2 per corner.
  for (const Vec2& p : s.strokes.at(1).points) {
    const Vec2 c(std::clamp(p.x(), 5.0, 5.0), std::clamp(p.y(), 2.0, 2.0));
    const Vec2 d = p - c;
    EXPECT_NEAR(std::hypot(d.x() / 5.0, d.y() / 2.0), 1.0, kExact);
  }
  // Percentages of the viewBox: centre (100, 50), r = 10% of sqrt((200^2 + 100^2) / 2).
  const double radius = 0.1 * std::sqrt((200.0 * 200 + 100.0 * 100) / 2);
  for (const Vec2& p : s.strokes.at(2).points)
    EXPECT_NEAR((p - Vec2(100, 50)).norm(), radius, kExact);
}

// ---- an Inkscape-like file ----------------------------------------------------------------

// As Inkscape 1.x saves it: a mm page, layers (one hidden), a filled ellipse without a stroke,
// a <use> clone, a gradient kept in a second gradient, a text with line tspans.
constexpr const char* kInkscapeFile = R"svg(<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<svg width="210mm" height="297mm" viewBox="0 0 210 297" version="1.1" id="svg1"
   xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
   xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
   xmlns:xlink="http://www.w3.org/1999/xlink"
   xmlns="http://www.w3.org/2000/svg">
  <sodipodi:namedview id="namedview1" pagecolor="#fffbe6" inkscape:document-units="mm"/>
  <defs id="defs1">
    <linearGradient id="lg1"><stop offset="0" style="stop-color:#ff0000;stop-opacity:1"/><stop offset="1" style="stop-color:#0000ff;stop-opacity:1"/></linearGradient>
    <linearGradient id="lg2" xlink:href="#lg1" x1="0" x2="1"/>
  </defs>
  <g inkscape:label="Layer 1" inkscape:groupmode="layer" id="layer1">
    <ellipse style="fill:#ff8800;fill-opacity:0.5;stroke:none" id="body" cx="105" cy="150" rx="40" ry="20"/>
    <path style="fill:none;stroke:#000000;stroke-width:0.5;stroke-linecap:round" d="M 105,170 V 250" id="stem"/>
    <use xlink:href="#body" x="0" y="60" id="clone1" style="opacity:0.5"/>
    <rect style="fill:url(#lg2)" x="10" y="10" width="20" height="10" id="box"/>
    <text xml:space="preserve" style="font-size:10.5833px;font-family:'DejaVu Sans';fill:#333333" x="20" y="280" id="label"><tspan sodipodi:role="line" id="t1" x="20" y="280">Hello</tspan><tspan sodipodi:role="line" id="t2" x="20" y="293.2">world</tspan></text>
  </g>
  <g inkscape:label="Hidden" inkscape:groupmode="layer" id="layer2" style="display:none">
    <path style="fill:none;stroke:#ff0000;stroke-width:1" d="M 0,0 L 10,10" id="ghost"/>
  </g>
</svg>
)svg";

TEST(SvgInkscape, ALayeredMillimetreDrawing) {
  const Sketch s = parseSvg(kInkscapeFile, "drawing.svg");
  // librsvg renders this file at 794 x 1123 px and draws the ellipse's right edge at
  // x = 548 px (rsvg-convert, checked by hand): the same page and scale.
  EXPECT_NEAR(s.width, 793.7007874015748, kExact);
  EXPECT_NEAR(s.height, 1122.5196850393702, kExact);
  EXPECT_NEAR(s.pixelsPerUnit, kMmToPx, kExact);
  EXPECT_EQ(s.pageColor, "#fffbe6");
  ASSERT_EQ(s.strokes.size(), 4u);
  const SketchStroke& body = s.strokes[0];
  EXPECT_EQ(body.name, "body");
  EXPECT_TRUE(body.closed);
  EXPECT_EQ(body.paint.fill, "#ff8800");
  EXPECT_NEAR(body.paint.fillOpacity, 0.5, kExact);
  EXPECT_FALSE(body.color.has_value());  // no stroke
  EXPECT_EQ(body.origin.layer, "Layer 1");
  EXPECT_EQ(body.origin.line, 13);
  for (const Vec2& p : body.points) {  // on the ellipse, in page px
    const Vec2 d = p / kMmToPx - Vec2(105, 150);
    EXPECT_NEAR(std::hypot(d.x() / 40, d.y() / 20), 1.0, kExact);
  }
  const SketchStroke& stem = s.strokes[1];
  EXPECT_EQ(stem.color, "#000000");
  EXPECT_NEAR(*stem.width, 0.5 * kMmToPx, kExact);
  EXPECT_EQ(stem.paint.cap, LineCap::Round);
  EXPECT_LT((stem.points[1] - Vec2(105, 250) * kMmToPx).norm(), kExact);
  const SketchStroke& clone = s.strokes[2];
  EXPECT_EQ(clone.name, "clone1");
  EXPECT_EQ(clone.origin.describe(), "use 'clone1' (line 15)");
  EXPECT_NEAR(clone.paint.opacity, 0.5, kExact);  // librsvg: alpha 64 = 255 x 0.5 x 0.5
  EXPECT_NEAR(clone.paint.fillOpacity, 0.5, kExact);
  EXPECT_LT((clone.points[0] - (body.points[0] + Vec2(0, 60 * kMmToPx))).norm(), kExact);
  EXPECT_EQ(s.strokes[3].paint.fill, "#800080");  // red and blue stops averaged
  ASSERT_EQ(s.texts.size(), 2u);
  EXPECT_EQ(s.texts[0].text, "Hello");
  EXPECT_EQ(s.texts[1].text, "world");
  EXPECT_LT((s.texts[1].position - Vec2(20, 293.2) * kMmToPx).norm(), kExact);
  EXPECT_NEAR(s.texts[0].fontSize, 10.5833 * kMmToPx, kExact);  // 40 px
  EXPECT_EQ(s.texts[0].fontFamily, "DejaVu Sans");
  EXPECT_EQ(s.texts[0].paint.fill, "#333333");
  EXPECT_EQ(s.texts[0].order, 4);
  EXPECT_EQ(s.hidden, std::vector<std::string>{
                          "path 'ghost' (line 20): display:none (hidden layer 'Hidden')"});
}

// ---- 9. JSON sketches ---------------------------------------------------------------------

TEST(SketchJsonLook, FillOpacityRoleAndPageColour) {
  const auto doc = JsonView::parseString(R"svg({"width": 10, "height": 10, "page_color": "#FFFFFF",
      "strokes": [{"points": [[0, 0], [1, 1]], "fill": "#aabbcc", "opacity": 0.5, "role": "static"},
                  {"points": [[0, 0], [1, 1]]}]})svg",
                                         "s.json");
  const Sketch s = parseSketchJson(doc.root());
  EXPECT_EQ(s.pageColor, "#ffffff");
  EXPECT_EQ(s.strokes[0].paint.fill, "#aabbcc");
  EXPECT_EQ(s.strokes[0].paint.opacity, 0.5);
  EXPECT_EQ(s.strokes[0].role, "static");
  EXPECT_FALSE(s.strokes[1].paint.fill.has_value());
  EXPECT_FALSE(s.strokes[1].role.has_value());
  EXPECT_EQ(s.strokes[1].paint.opacity, 1.0);
  const auto back = JsonView::parseString(sketchToJson(s));
  const Sketch t = parseSketchJson(back.root());
  EXPECT_EQ(t.pageColor, "#ffffff");
  EXPECT_EQ(t.strokes[0].paint.fill, "#aabbcc");
  EXPECT_EQ(t.strokes[0].paint.opacity, 0.5);
  EXPECT_EQ(t.strokes[0].role, "static");
  auto error = [](const std::string& text) {
    try {
      parseSketchJson(JsonView::parseString(text, "bad.json").root());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"svg({"strokes": [{"points": [], "role": "flaot"}]})svg")
                .find("bad.json: $.strokes[0].role: \"flaot\": expected rod, attached"),
            std::string::npos);
  EXPECT_NE(
      error(R"svg({"strokes": [{"points": [], "fill": "red"}]})svg").find("$.strokes[0].fill"),
      std::string::npos);
  EXPECT_NE(error(R"svg({"strokes": [{"points": [], "opacity": 2}]})svg").find("between 0 and 1"),
            std::string::npos);
  EXPECT_NE(error(R"svg({"page_color": 3, "strokes": []})svg").find("$.page_color"),
            std::string::npos);
}

// ---- the bundled drawings -----------------------------------------------------------------

struct ExpectedStroke {
  const char* name;
  std::size_t points;
  bool closed;
  Vec2 mean;
};

// Copies of samples/**/*.svg as of the old reader (tests/fitting/data/svg), with what it
// read from them: names, point counts and the mean of the points (printed with 15 digits).
TEST(SvgSamples, TheBundledDrawingsReadAsBefore) {
  constexpr double kMeanTol = 1e-9;  // 15 printed digits of numbers below 1000
  const std::pair<const char*, std::vector<ExpectedStroke>> expected[] = {
      {"cat.svg",
       {
           {"body", 41, false, {325.956097560976, 380}},
           {"head", 41, false, {168.807317073171, 300.787804878049}},
           {"tail", 41, false, {471.831707317073, 226.578048780488}},
       }},
      {"flowers.svg",
       {
           {"stem0", 61, false, {373.03606557377, 521.181967213115}},
           {"stem1", 61, false, {570.665573770492, 486.563934426229}},
           {"stem2", 61, false, {981.409836065574, 521.324590163935}},
       }},
      {"grass.svg",
       {
           {"blade0", 31, false, {20.3451612903226, 276.745161290323}},
           {"blade1", 31, false, {101.274193548387, 275.967741935484}},
           {"blade2", 31, false, {118.954838709677, 243.361290322581}},
           {"blade3", 31, false, {97.9806451612903, 260.496774193548}},
           {"blade4", 31, false, {184.087096774194, 319.877419354839}},
           {"blade5", 31, false, {229.977419354839, 259.567741935484}},
           {"blade6", 31, false, {304.896774193548, 259.645161290323}},
           {"blade7", 31, false, {319.606451612903, 277.432258064516}},
           {"blade8", 31, false, {326.838709677419, 311.174193548387}},
           {"blade9", 31, false, {387.554838709677, 253.854838709677}},
           {"blade10", 31, false, {433.032258064516, 278.293548387097}},
           {"blade11", 31, false, {446.68064516129, 318.245161290323}},
           {"blade12", 31, false, {544.725806451613, 269.854838709677}},
           {"blade13", 31, false, {551.812903225807, 275.967741935484}},
           {"blade14", 31, false, {590.061290322581, 324.177419354839}},
           {"blade15", 31, false, {603.609677419355, 316.948387096774}},
           {"blade16", 31, false, {604.816129032258, 255.516129032258}},
           {"blade17", 31, false, {697.606451612903, 277.977419354839}},
           {"blade18", 31, false, {669.954838709677, 250.054838709677}},
           {"blade19", 31, false, {787.687096774193, 249.151612903226}},
           {"blade20", 31, false, {797.648387096774, 318.103225806452}},
           {"blade21", 31, false, {832.4, 289.796774193548}},
           {"blade22", 31, false, {861.435483870968, 269.21935483871}},
           {"blade23", 31, false, {938.425806451613, 278.267741935484}},
       }},
      {"sketch_cat.svg",
       {
           {"body", 69, true, {368.622081320451, 405.630837359098}},
           {"head", 51, false, {383.977646321687, 256.012181188265}},
           {"tail", 70, false, {601.70482807515, 405.883289613612}},
           {"whisker-1", 2, false, {327.5, 266}},
           {"whisker-2", 2, false, {327.5, 281}},
           {"front-leg", 14, false, {354.384615384615, 464.615384615385}},
       }},
      {"sketch_flower.svg",
       {
           {"stem", 49, false, {293.312866015972, 461.077551020408}},
           {"leaf-left", 23, false, {229.881422924901, 514.703557312253}},
           {"leaf-right", 34, false, {342.045098039216, 383.55816993464}},
           {"heart", 39, true, {310.717948717949, 190}},
           {"petal-1", 27, false, {310, 140.769230769231}},
           {"petal-2", 27, false, {356.821243879146, 174.786855661541}},
           {"petal-3", 27, false, {338.93712011286, 229.828528953844}},
           {"petal-4", 27, false, {281.06287988714, 229.828528953844}},
           {"petal-5", 27, false, {263.178756120854, 174.786855661541}},
           {"pot", 5, true, {288, 776}},
       }},
      {"sketch_grass.svg",
       {
           {"blade-1", 13, false, {176.111111111111, 360.416666666667}},
           {"blade-2", 23, false, {243.352272727273, 334.772727272727}},
           {"blade-3", 22, false, {338.333333333333, 325.714285714286}},
           {"blade-4", 15, false, {321.190476190476, 309.285714285714}},
           {"blade-5", 38, false, {477.67889420521, 351.602671451356}},
           {"blade-6", 21, false, {446.1875, 324.75}},
           {"blade-7", 21, false, {560.041565510377, 366.223276685811}},
           {"blade-8", 6, false, {549.166666666667, 363.666666666667}},
           {"ground", 2, false, {400, 482}},
       }},
      {"sketch_hair.svg",
       {
           {"head", 40, false, {300, 125.555767818425}},
           {"strand-1", 75, false, {205.237280701754, 518.329761904762}},
           {"strand-2", 51, false, {255.405260332797, 414.510119667835}},
           {"strand-3", 53, false, {349.611180992313, 418.633962264151}},
           {"strand-4", 52, false, {420.129985754986, 452.740607193732}},
       }},
      {"sketch_statuette.svg",
       {
           {"plinth", 5, true, {280, 724}},
           {"standing-leg", 24, false, {301.334738756614, 554.490740740741}},
           {"raised-leg", 27, false, {397.544985072218, 486.676753005729}},
           {"torso", 14, false, {303.653846153846, 345}},
           {"head", 39, true, {298.564102564103, 240}},
           {"arm-left", 19, false, {250.833333333333, 244.444444444444}},
           {"arm-right", 23, false, {375.203667272625, 243.611298010386}},
       }},
      {"statuette.svg",
       {
           {"as-drawn", 51, false, {389.4, 401.756862745098}},
           {"inverse-statics", 51, false, {589.4, 401.756862745098}},
       }},
  };
  const std::filesystem::path dir =
      std::filesystem::path(SUPERCLOTHOID_SOURCE_DIR) / "tests" / "fitting" / "data" / "svg";
  for (const auto& [file, strokes] : expected) {
    const Sketch s = readSketch(dir / file);
    ASSERT_EQ(s.strokes.size(), strokes.size()) << file;
    for (std::size_t i = 0; i < strokes.size(); ++i) {
      const SketchStroke& k = s.strokes[i];
      EXPECT_EQ(k.name, strokes[i].name) << file;
      EXPECT_EQ(k.points.size(), strokes[i].points) << file << " " << k.name;
      EXPECT_EQ(k.closed, strokes[i].closed) << file << " " << k.name;
      Vec2 mean(0, 0);
      for (const Vec2& p : k.points) mean += p / static_cast<double>(k.points.size());
      EXPECT_LT((mean - strokes[i].mean).norm(), kMeanTol) << file << " " << k.name;
    }
    EXPECT_TRUE(s.hidden.empty()) << file;
  }
  // Today's bundled drawings read without an error.
  const std::filesystem::path samples = std::filesystem::path(SUPERCLOTHOID_SOURCE_DIR) / "samples";
  int read = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(samples))
    if (entry.path().extension() == ".svg") {
      EXPECT_NO_THROW(readSketch(entry.path())) << entry.path();
      ++read;
    }
  EXPECT_GE(read, 5);
}

}  // namespace
}  // namespace sc
