// Rendering speed: 1280 x 720 frames with 20 rods (exact clothoid curves, 9 px wide, half of
// them tapered), Cairo and OpenGL (OSMesa llvmpipe), one frame in memory and whole
// sequences written to disk as PNG on all cores. See docs/performance/render.md.
//
//   build-render/apps/bench/bench_render --benchmark_counters_tabular=true
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <zlib.h>

#include "superclothoid/render/frame_renderer.h"
#include "superclothoid/render/sequence.h"

namespace {

using namespace sc::geometry;
using namespace sc::render;

constexpr int kRods = 20;
constexpr int kFrames = 60;

Trajectory makeScene() {
  Trajectory tr;
  tr.source = "<bench>";
  tr.scene.width = 1280;
  tr.scene.height = 720;
  tr.scene.groundY = 0.04;
  tr.scene.fps = 30;
  tr.scene.duration = (kFrames - 1) / 30.0;
  for (int r = 0; r < kRods; ++r) {
    RodStyle s;
    s.name = "rod" + std::to_string(r);
    s.width = 9.0;
    if (r % 2) s.tipWidth = 1.5;
    tr.scene.rods.push_back(s);
  }
  for (int f = 0; f < kFrames; ++f) {
    TrajectoryFrame frame;
    frame.t = f / 30.0;
    for (int r = 0; r < kRods; ++r) {
      const double phase = 0.7 * r + 2.0 * frame.t;
      const double amp = 6.0 + (r % 5);
      const AngleBasisCurve c(CurveModel::Clothoid, {0.05 + 0.06 * r, 0.04}, M_PI / 2,
                              {0.1, 0.1, 0.1, 0.1},
                              {0.0, 0.25 * amp * std::sin(phase), 0.5 * amp * std::sin(phase),
                               0.75 * amp * std::sin(phase), amp * std::sin(phase)});
      RodState rod;
      rod.name = "rod" + std::to_string(r);
      rod.points = c.sample(33);
      rod.curve = c;
      frame.rods.push_back(rod);
    }
    tr.frames.push_back(frame);
  }
  return tr;
}

const Trajectory& scene() {
  static const Trajectory tr = makeScene();
  return tr;
}

void BM_BuildDrawing(benchmark::State& state) {
  const Trajectory& tr = scene();
  RenderOptions options;
  const CanvasMapping m = canvasMapping(tr, options);
  int i = 0;
  for (auto _ : state) {
    FrameDrawing d = buildFrameDrawing(tr, tr.frames[i++ % kFrames], m, options, nullptr);
    benchmark::DoNotOptimize(d);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BuildDrawing)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameInMemory(benchmark::State& state) {
  const Trajectory& tr = scene();
  RenderOptions options;
  const CanvasMapping m = canvasMapping(tr, options);
  auto renderer = makeRenderer(state.range(0) ? RenderBackend::Gl : RenderBackend::Cairo);
  const FrameDrawing d = buildFrameDrawing(tr, tr.frames[7], m, options, nullptr);
  renderer->render(d);  // warm up: GL compiles its shaders on first use
  for (auto _ : state) {
    Image img = renderer->render(d);
    benchmark::DoNotOptimize(img);
  }
  state.SetLabel(state.range(0) ? "gl" : "cairo");
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameInMemory)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

void BM_PngEncode(benchmark::State& state) {
  const Trajectory& tr = scene();
  RenderOptions options;
  const FrameDrawing d =
      buildFrameDrawing(tr, tr.frames[7], canvasMapping(tr, options), options, nullptr);
  const Image img = CairoRenderer().render(d);
  const auto file = std::filesystem::temp_directory_path() /
                    ("sc_bench_png_" + std::to_string(::getpid()) + ".png");
  for (auto _ : state) writePng(file, img, static_cast<int>(state.range(0)));
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(file));
  std::filesystem::remove(file);
}
BENCHMARK(BM_PngEncode)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime();

// The PNG of one opaque frame in memory (encodePng, as the frames are written: RGB, Up
// filter), by compression: 1 run-length, 0 and 2..9 libdeflate's levels.
void BM_PngEncodeInMemory(benchmark::State& state) {
  const Trajectory& tr = scene();
  RenderOptions options;
  const FrameDrawing d =
      buildFrameDrawing(tr, tr.frames[7], canvasMapping(tr, options), options, nullptr);
  const Image img = CairoRenderer().render(d);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto png =
        encodePng(img.rgba.data(), 4 * static_cast<std::ptrdiff_t>(img.width), img.width,
                  img.height, {0, 1, 2}, -1, static_cast<int>(state.range(0)));
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_PngEncodeInMemory)
    ->Arg(1)
    ->Arg(0)
    ->Arg(2)
    ->Arg(6)
    ->Arg(9)
    ->Unit(benchmark::kMillisecond);

// The same frame as the PNG writer before png_encode.cpp compressed it (libpng: SUB filter,
// zlib Z_RLE at level 1; the filtering done here, the container left out): the reference.
void BM_PngZlibRle(benchmark::State& state) {
  const Trajectory& tr = scene();
  RenderOptions options;
  const FrameDrawing d =
      buildFrameDrawing(tr, tr.frames[7], canvasMapping(tr, options), options, nullptr);
  const Image img = CairoRenderer().render(d);
  const std::size_t row = static_cast<std::size_t>(img.width) * 3 + 1;
  std::vector<std::uint8_t> filtered(row * img.height), out;
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (int y = 0; y < img.height; ++y) {
      std::uint8_t* f = filtered.data() + row * y;
      f[0] = 1;  // Sub
      for (int x = 0; x < img.width; ++x)
        for (int c = 0; c < 3; ++c)
          f[1 + 3 * x + c] =
              static_cast<std::uint8_t>(img.pixel(x, y)[c] - (x > 0 ? img.pixel(x - 1, y)[c] : 0));
    }
    z_stream z{};
    deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_RLE);
    out.resize(deflateBound(&z, filtered.size()));
    z.next_in = filtered.data();
    z.avail_in = static_cast<uInt>(filtered.size());
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    deflate(&z, Z_FINISH);
    bytes = z.total_out;
    deflateEnd(&z);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_PngZlibRle)->Unit(benchmark::kMillisecond);

// Whole sequences to disk: frames per second of wall time, all cores.
void BM_SequenceToDisk(benchmark::State& state) {
  const Trajectory& tr = scene();
  RenderOptions options;
  options.backend = state.range(0) ? RenderBackend::Gl : RenderBackend::Cairo;
  options.threads = static_cast<int>(state.range(1));
  const auto dir =
      std::filesystem::temp_directory_path() / ("sc_bench_seq_" + std::to_string(::getpid()));
  for (auto _ : state) {
    const SequenceResult r = renderSequence(tr, options, dir);
    benchmark::DoNotOptimize(r);
  }
  std::filesystem::remove_all(dir);
  state.SetLabel(std::string(state.range(0) ? "gl" : "cairo") + ", threads " +
                 std::to_string(options.threads));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations() * kFrames),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SequenceToDisk)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
