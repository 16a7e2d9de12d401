// The native studio engine on the command line: the reference the node tests compare the
// WebAssembly build against (tests/studio/engine_*.js) and the native side of the benchmark
// (tests/studio/engine_bench.js). The same calls as the JavaScript API, output as JSON.
//
//   engine_probe fit POINTS.json [OPTIONS.json]      fitStroke's JSON
//   engine_probe scene SKETCH.json [OPTIONS.json]    sceneFromSketch's JSON
//   engine_probe run SCENE.json SECONDS STEP SPE     advance by STEP until SECONDS; the
//                                                    centrelines (SPE samples per element)
//   engine_probe bench SCENE.json SECONDS            steps per (CPU and wall) second, advanced
//                                                    frame by frame (1/30 s) for SECONDS
//   engine_probe fitbench POINTS.json REPEATS        ms (CPU and wall) per fitStroke (clothoid, 1 px)
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "engine.h"

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int usage() {
  std::cerr << "usage: engine_probe fit POINTS.json [OPTIONS.json] | scene SKETCH.json "
               "[OPTIONS.json] | run SCENE.json SECONDS STEP "
               "SPE | bench SCENE.json SECONDS | fitbench POINTS.json REPEATS\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using sc::studio::Simulation;
  if (argc < 3) return usage();
  const std::string command = argv[1];
  try {
    if (command == "fit") {
      const std::string options = argc > 3 ? readFile(argv[3]) : std::string("{}");
      std::cout << sc::studio::fitStrokeJson(readFile(argv[2]), options) << "\n";
      return 0;
    }
    if (command == "scene") {
      const std::string options = argc > 3 ? readFile(argv[3]) : std::string("{}");
      std::cout << sc::studio::sceneFromSketchJson(readFile(argv[2]), options) << "\n";
      return 0;
    }
    if (command == "fitbench" && argc == 4) {
      const std::string points = readFile(argv[2]);
      const int repeats = std::stoi(argv[3]);
      const auto start = std::chrono::steady_clock::now();
      const std::clock_t cpuStart = std::clock();
      for (int k = 0; k < repeats; ++k) sc::studio::fitStrokeJson(points, "{}");
      const double cpu = 1e3 * double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      std::cout << nlohmann::json{{"msPerFit", ms / repeats},
                                  {"cpuMsPerFit", cpu / repeats},
                                  {"repeats", repeats}}
                       .dump()
                << "\n";
      return 0;
    }
    if (command == "run" && argc == 6) {
      Simulation sim;
      nlohmann::json out;
      std::string error = sim.load(readFile(argv[2]));
      const double seconds = std::stod(argv[3]), step = std::stod(argv[4]);
      const int spe = std::stoi(argv[5]);
      // The same loop as the node test: k steps of STEP, the last one shortened.
      for (int k = 1; error.empty() && sim.time() < seconds - 1e-12; ++k)
        error = sim.advance(std::min(step, seconds - sim.time()));
      out["error"] = error;
      out["time"] = sim.time();
      out["steps"] = sim.steps();
      out["centrelines"] = nlohmann::json::array();
      for (int i = 0; i < sim.rodCount(); ++i) out["centrelines"].push_back(sim.centreline(i, spe));
      std::cout << out.dump() << "\n";
      return 0;
    }
    if (command == "bench" && argc == 4) {
      Simulation sim;
      const std::string error = sim.load(readFile(argv[2]));
      if (!error.empty()) throw std::runtime_error(error);
      // Frame by frame (1/30 s), as the page and the node benchmark advance it.
      const double seconds = std::stod(argv[3]);
      const auto start = std::chrono::steady_clock::now();
      const std::clock_t cpuStart = std::clock();
      for (int k = 0; k < static_cast<int>(std::lround(30.0 * seconds)); ++k)
        if (const std::string why = sim.advance(1.0 / 30.0); !why.empty())
          throw std::runtime_error(why);
      const double cpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cout << nlohmann::json{{"steps", sim.steps()},
                                  {"seconds", s},
                                  {"cpuSeconds", cpu},
                                  {"stepsPerSecond", sim.steps() / s},
                                  {"stepsPerCpuSecond", sim.steps() / cpu},
                                  {"time", sim.time()}}
                       .dump()
                << "\n";
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "engine_probe: " << e.what() << "\n";
    return 1;
  }
  return usage();
}
