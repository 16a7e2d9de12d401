// `superclothoid studio [--port P]`: the studio, a page to draw strokes and watch them move as
// elastic rods in real time on the WebAssembly engine (docs/DESIGN.md 15), served on
// 127.0.0.1 with the native jobs (SVG import, render to frames / MP4).
#include <iostream>
#include <memory>

#include "command.h"
#include "studio/server.h"
#include "support/checks.h"

namespace sc::app {
namespace {

const CommandRegistration kStudio{
    "studio", "Serve the studio: draw in a browser and watch the drawing move", 70,
    [](CLI::App& sub) -> CommandRun {
      auto o = std::make_shared<studio::StudioOptions>();
      o->assets = SUPERCLOTHOID_STUDIO_ASSETS;
      o->engine = SUPERCLOTHOID_STUDIO_ENGINE;
      sub.add_option("--port,-p", o->port, "Port (0: any free one)")
          ->capture_default_str()
          ->check(CLI::Range(0, 65535));
      sub.add_option("--host", o->host, "Address to listen on")->capture_default_str();
      sub.add_option("--assets", o->assets, "Folder of the page (studio/web)")
          ->capture_default_str();
      sub.add_option("--engine", o->engine, "Folder of engine.js and engine.wasm")
          ->capture_default_str();
      sub.add_option("--render-time-limit", o->renderTimeLimit,
                     "Wall-clock seconds of simulation a render job may take")
          ->capture_default_str()
          ->check(positive());
      sub.add_option("--render-max-frames", o->renderMaxFrames, "Frames a render job may make")
          ->capture_default_str()
          ->check(CLI::Range(1, 100000));
      return [o] {
        return studio::serve(*o, [](const std::string& url) {
          std::cout << "studio: " << url << " (Ctrl-C stops it)" << std::endl;
        });
      };
    }};

}  // namespace
}  // namespace sc::app
