#pragma once
// The studio's native server (docs/DESIGN.md 15): serves the page (studio/web/) and the
// WebAssembly engine, and runs the native jobs the browser cannot: an SVG import with the
// same rules as `animate` and a render of a scene to PNG frames or an MP4 by the real
// pipeline.
#include <filesystem>
#include <functional>
#include <string>

namespace sc::app::studio {

struct StudioOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                // 0: any free port
  std::filesystem::path assets;   // the page: studio/web/
  std::filesystem::path engine;   // engine.js + engine.wasm
  double renderTimeLimit = 60.0;  // s of wall-clock simulation per render job
  int renderMaxFrames = 900;      // frames per render job
};

// The answer to one native job: an HTTP status, a content type, a body and, for a
// download, its file name.
struct JobReply {
  int status = 200;
  std::string contentType = "application/json";
  std::string body;
  std::string filename;  // non-empty: sent as an attachment
};

// POST /api/import: an SVG document -> {"ok": true, "scene": ..., "notes": [...]}, the scene
// `animate` assembles from that drawing (pipeline::assembleScene), or {"ok": false, "error"}.
// `gust` false: without animate's default gust (?gust=0: the page adds its own).
JobReply importSvg(const std::string& svg, bool gust = true);

// POST /api/render?format=mp4|zip: a scene JSON -> animation.mp4, or frames.zip (the PNG
// frames and scene.json), made by pipeline::runAnimate within the options' bounds.
JobReply renderScene(const std::string& sceneJson, const std::string& format,
                     const StudioOptions& options);

// {"ok": false, "error": message} with that status.
JobReply errorReply(int status, const std::string& message);
bool ffmpegInstalled();

// Serves until SIGINT or SIGTERM. `ready` receives the URL once the port is bound. Returns
// the exit code: 0 after a signal, 2 when the port cannot be bound (one line on stderr).
int serve(const StudioOptions& options, const std::function<void(const std::string&)>& ready);

}  // namespace sc::app::studio
