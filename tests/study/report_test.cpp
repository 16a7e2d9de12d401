// The report writer: the template engine's rules, RESULTS.md rendered from results with
// known numbers (the lines a reader sees), the model-front file, and loud failures.
#include "superclothoid/study/report.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "superclothoid/study/model_front.h"
#include "superclothoid/study/template.h"

namespace sc::study {
using namespace sc::geometry;
using namespace sc::fitting;
using namespace sc::physics;
using namespace sc::study;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ----- the template engine --------------------------------------------------------------

TEST(Template, FillsValuesListsAndFlags) {
  TemplateValues v;
  v.set("title", "T").setFlag("on", true).setFlag("off", false).setList("none");
  v.addItem("rows").set("n", "1");
  v.addItem("rows").set("n", "2");
  EXPECT_EQ(renderTemplate("{{title}}:{{#rows}} {{n}}{{/rows}}", v), "T: 1 2");
  EXPECT_EQ(renderTemplate("{{#on}}yes{{/on}}{{#off}}no{{/off}}{{^off}}!{{/off}}", v), "yes!");
  EXPECT_EQ(renderTemplate("[{{#none}}x{{/none}}{{^none}}empty{{/none}}]", v), "[empty]");
  // An item's names hide the outer ones; the outer ones stay visible.
  EXPECT_EQ(renderTemplate("{{#rows}}{{title}}{{n}} {{/rows}}", v), "T1 T2 ");
}

TEST(Template, TagsAloneOnTheirLineTakeTheLine) {
  TemplateValues v;
  v.addItem("rows").set("n", "1");
  v.addItem("rows").set("n", "2");
  const std::string text =
      "{{! a comment }}\n"
      "head\n"
      "{{#rows}}\n"
      "- {{n}}\n"
      "  {{/rows}}  \n"
      "tail\n";
  EXPECT_EQ(renderTemplate(text, v), "head\n- 1\n- 2\ntail\n");
  // Not alone: the line stays.
  EXPECT_EQ(renderTemplate("a {{#rows}}{{n}}{{/rows}}\nb\n", v), "a 12\nb\n");
}

TEST(Template, FailsLoudlyNamingTheLine) {
  TemplateValues v;
  v.set("known", "k").addItem("rows");
  auto message = [&](const std::string& text) -> std::string {
    try {
      renderTemplate(text, v, "t.md");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  EXPECT_EQ(message("one\n{{known}} {{unknown}}\n"), "t.md:2: unknown name {{unknown}}");
  EXPECT_EQ(message("{{#rows}}x\n"), "t.md:1: {{#rows}} is never closed");
  EXPECT_EQ(message("{{#rows}}{{/known}}"), "t.md:1: {{/known}} closes {{#rows}} of line 1");
  EXPECT_EQ(message("{{/rows}}"), "t.md:1: {{/rows}} closes no section");
  EXPECT_EQ(message("{{rows}}"), "t.md:1: {{rows}} is a list, not a value");
  EXPECT_EQ(message("{{a b}}"), "t.md:1: malformed tag {{a b}}");
  EXPECT_EQ(message("{{known"), "t.md:1: '{{' without '}}'");
  // A name used only where nothing is rendered is not looked up.
  EXPECT_EQ(message("{{#none}}{{unknown}}{{/none}}"), "t.md:1: unknown name {{none}}");
}

// ----- RESULTS.md from known numbers ------------------------------------------------------

SwingPoint swingPoint(SwingVariant v, RodModel m, int n, double error, double cpuPerSimS,
                      long long steps) {
  SwingPoint p;
  p.variant = v;
  p.model = m;
  p.elements = n;
  p.dt = 5e-4;
  p.error = error;
  p.medianCpu = 2.0 * cpuPerSimS;  // the scenario simulates 2 s
  p.steps = steps;
  return p;
}

StudyResults knownResults() {
  StudyResults r;
  r.run = {"superclothoid compare -o out", false, 2, 12.4, 20.6};

  SwingStudy& s = r.swing;
  s.options.elements = {2, 4, 8};
  s.checks = {{SwingVariant::Undamped, "check-N", 48, 5e-4, 1.55e-8},
              {SwingVariant::Undamped, "check-dt", 64, 2.5e-4, 1.68e-3}};
  using M = RodModel;
  const auto U = SwingVariant::Undamped, D = SwingVariant::Damped;
  for (SwingVariant v : {U, D}) {
    const double f = v == U ? 1.0 : 0.6;  // damped errors are 60%
    s.points.push_back(swingPoint(v, M::SuperClothoid, 2, f * 8.77e-3, 4.5e-3, 4000));
    s.points.push_back(swingPoint(v, M::SuperClothoid, 4, f * 5.25e-4, 5.67e-3, 4000));
    s.points.push_back(swingPoint(v, M::SuperClothoid, 8, f * 3.15e-5, 10.7e-3, 4000));
    s.points.push_back(swingPoint(v, M::SuperCircle, 2, f * 0.117, 3.22e-3, 4000));
    s.points.push_back(swingPoint(v, M::SuperCircle, 4, f * 3.23e-2, 4.78e-3, 4000));
    s.points.push_back(swingPoint(v, M::SuperCircle, 8, f * 8.01e-3, 8.62e-3, 4000));
    s.points.push_back(swingPoint(v, M::RigidChain, 2, f * 0.214, 2.7e-3, 4000));
    s.points.push_back(swingPoint(v, M::RigidChain, 4, f * 6.54e-2, 4.1e-3, 4000));
    s.points.push_back(swingPoint(v, M::RigidChain, 8, f * 1.59e-2, 7.52e-3, 4000));
  }

  StaticsStudy& st = r.statics;
  st.options.elements = {1, 2};
  st.reference.converged = true;
  st.reference.tip = Vec2(0.26254, -0.28013);
  st.check.error = 3.26e-9;
  for (M m : {M::SuperClothoid, M::SuperCircle, M::RigidChain})
    for (int n : {1, 2}) {
      if (m == M::RigidChain && n == 1) continue;
      StaticsPoint p;
      p.model = m;
      p.elements = n;
      p.converged = !(m == M::SuperCircle && n == 1);
      p.error = p.converged ? 0.0167 / n : kNaN;
      st.points.push_back(p);
    }

  StabilityStudy& sb = r.stability;
  sb.options.motions = {StabilityMotion::Unroll};
  sb.options.models = {M::SuperClothoid};
  sb.options.steps = {5e-2, 1e-3};  // unsorted on purpose: tables sort them
  sb.options.gravityNumbers = {10.0, 0.1};
  sb.options.elements = 8;
  for (bool adaptive : {false, true})
    for (double dt : {5e-2, 1e-3})
      for (double gn : {10.0, 0.1}) {
        StabilityResult res;
        res.setup.motion = StabilityMotion::Unroll;
        res.setup.model = M::SuperClothoid;
        res.setup.adaptive = adaptive;
        res.setup.dt = dt;
        res.setup.gravityNumber = gn;
        res.bendingStiffness = 0.02 * 9.81 * 0.064 / gn;
        res.outcome = dt < 1e-2  ? StabilityClass::Stable
                      : gn > 1.0 ? StabilityClass::Dissipated
                      : adaptive ? StabilityClass::TooSlow
                                 : StabilityClass::Diverged;
        sb.results.push_back(res);
      }

  FitStudy& fs = r.fits;
  fs.options.tolerances = {1.0};
  fs.options.includeBundled = true;
  fs.options.sketchDir = "samples/sketches";
  fs.bundledStrokes = 1;
  fs.skipped = {"bad.svg: no path"};
  fs.strokes = {{"synthetic", "euler-spiral"}, {"cat.svg", "tail"}};
  const int segments[2][3] = {{1, 4, 12}, {3, 4, 10}};
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t k = 0; k < 3; ++k) {
      FitCount f;
      f.corpus = fs.strokes[i].corpus;
      f.stroke = fs.strokes[i].name;
      f.strokeIndex = i;
      f.model = fitModels()[k];
      f.segments = segments[i][k];
      f.status = i == 1 && k == 0 ? FitStatus::ToleranceNotMet : FitStatus::Ok;
      fs.fits.push_back(f);
    }

  Fig1Study& g = r.fig1;
  g.stroke.corpus = "cat.svg";
  g.stroke.name = "tail";
  g.arcs.rodModel = M::SuperCircle;
  g.arcs.segments = 4;
  g.arcs.fitRms = 0.871;
  g.arcs.maxJump = {12.0, 13.0};
  g.clothoids.rodModel = M::SuperClothoid;
  g.clothoids.segments = 3;
  g.clothoids.fitRms = 0.824;
  g.clothoids.maxJump = {8e-8};
  g.clothoids.ok = false;
  g.clothoids.message = "NaN";
  return r;
}

bool hasLine(const std::string& text, const std::string& line) {
  return ("\n" + text).find("\n" + line + "\n") != std::string::npos;
}

TEST(ResultsReport, ShowsTheKnownNumbersInTheirLines) {
  const std::string md = renderResults(knownResults());
  for (const char* line : {
           "# Comparison study: super-clothoid, super-circle, rigid chain",
           "Generated by `superclothoid compare -o out` in 12 s wall time (21 s CPU over 2 "
           "threads). Every number below is measured by that run; the CSV files beside this "
           "page hold every point.",
           "| undamped | check-N | 48 | 5.0e-04 | 1.55e-06% |",
           "| undamped | check-dt | 64 | 2.5e-04 | 0.168% |",
           "| super-clothoid | 2 | 0.877% | 0.526% | 4.5 ms |",
           "| rigid-chain | 8 | 1.59% | 0.954% | 7.52 ms |",
           "| super-clothoid | undamped | 2 | 4.5 ms | 4 | 5.67 ms |",
           "| super-circle | undamped | 8 | 8.62 ms | not reached (N <= 8) | n/a |",
           "| rigid-chain | undamped | not reached (N <= 8) | n/a | not reached (N <= 8) | n/a |",
           "| rigid-chain | damped | 8 | 7.52 ms | not reached (N <= 8) | n/a |",
           "- 1%: super-circle N=8 costs 1.92x the super-clothoid N=2.",
           "Per-step cost at equal N = 8: super-clothoid 0.00535 ms, super-circle 0.00431 ms, "
           "rigid chain 0.00376 ms per step (the paper's 300x came from hand-coded "
           "super-circle integrals; ours share one quadrature-based implementation, so the "
           "models cost about the same per coordinate).",
           "| model | N=1 | N=2 | ",
           "|---|---|---|",
           "| super-clothoid | 1.67% | 0.835% | ",
           "| super-circle | no conv. | 0.835% | ",
           "| rigid-chain | - | 0.835% | ",
           "| model | stepping | unroll |",
           "| super-clothoid | fixed | 0.001 |",
           "| model | stepping | 0.001 | 0.05 |",
           "| super-clothoid | fixed | 2/0/0 | 0/1/1 |",
           "| super-clothoid | adaptive | 2/0/0 | 0/1/0+1 |",
           "![unroll super-clothoid](stability_unroll_super-clothoid_adaptive.png)",
           "| synthetic: euler-spiral | 1 | 1 | 4 | 12 |",
           "| cat.svg: tail | 1 | 3 (tol. not met) | 4 | 10 |",
           "- 1 px: clothoids 4, arcs 8, polylines 22 (arcs/clothoids = 2.00, polylines/clothoids "
           "= 5.50); fits that missed the tolerance at the segment cap (counted at the cap): "
           "clothoids 1, arcs 0, polylines 0.",
           "- super-circle (N = 4): largest jump 1.30e+01, mean over frames of the per-frame "
           "largest 1.25e+01.",
           "- super-clothoid (N = 3): largest jump 8.00e-08, mean over frames of the per-frame "
           "largest 8.00e-08 (run stopped: NaN).",
           "- target 5%: super-clothoid N=2 (0.877%, 4.5 ms CPU per simulated s)",
           "- target 0.1%: super-clothoid N=4 (0.0525%, 5.67 ms CPU per simulated s)",
       })
    EXPECT_TRUE(hasLine(md, line)) << line;
  // The 0.1% cost ratio needs a super-circle within 0.1%: there is none.
  EXPECT_EQ(md.find("- 0.1%:"), std::string::npos);
  EXPECT_NE(md.find("(" + std::to_string(2) +
                    " strokes: the synthetic corpus and the bundled "
                    "sketches under samples/sketches (1 strokes found))"),
            std::string::npos);
  EXPECT_NE(md.find("Sketches that could not be read: `bad.svg: no path`;"), std::string::npos);
  EXPECT_NE(md.find("The `cat.svg: tail` stroke fitted at 1 px RMS with arcs (4 segments, RMS "
                    "0.87 px) and with clothoids (3 segments, RMS 0.82 px)"),
            std::string::npos);
  EXPECT_EQ(md.find("{{"), std::string::npos);
  EXPECT_EQ(md.find("quick grid"), std::string::npos);
  EXPECT_EQ(md.back(), '\n');
}

TEST(ResultsReport, MarksAQuickRun) {
  StudyResults r = knownResults();
  r.run.quick = true;
  EXPECT_NE(renderResults(r).find("` (**quick grid**: not the published numbers) in 12 s"),
            std::string::npos);
}

TEST(ResultsReport, AnUnknownPlaceholderFailsNamingIt) {
  const std::string text = std::string(resultsTemplate()) + "{{swing.nonsense}}\n";
  try {
    renderResults(knownResults(), text);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("RESULTS.md.in:"), std::string::npos) << what;
    EXPECT_NE(what.find("unknown name {{swing.nonsense}}"), std::string::npos) << what;
  }
}

// ----- model_choice.json ------------------------------------------------------------------

TEST(ModelFront, KeepsTheUndampedPointsThatRan) {
  StudyResults r = knownResults();
  r.swing.points[1].error = kNaN;  // a failed undamped run
  const FrontFile front = modelFront(r.swing, "superclothoid compare -o \"x\"");
  ASSERT_EQ(front.front.size(), 8u);  // 9 undamped points, one failed
  const nlohmann::json j = nlohmann::json::parse(modelFrontJson(front));
  EXPECT_EQ(j.at("generated_by"), "superclothoid compare -o \"x\"");
  EXPECT_EQ(j.at("time_step_s").get<double>(), 5e-4);
  EXPECT_EQ(j.at("scenario").at("reference_elements"), 64);
  ASSERT_EQ(j.at("front").size(), 8u);
  const nlohmann::json& first = j.at("front").at(0);
  EXPECT_EQ(first.at("model"), "super-clothoid");
  EXPECT_EQ(first.at("elements"), 2);
  // Six significant digits, as the table always carried.
  EXPECT_EQ(first.at("rms_error_over_L").get<double>(), 0.00877);
  EXPECT_EQ(first.at("cpu_per_simulated_s").get<double>(), 0.0045);
  EXPECT_EQ(j.at("front").at(7).at("model"), "rigid-chain");
}

}  // namespace
}  // namespace sc::study
