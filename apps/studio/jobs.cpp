#include <algorithm>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>
#include <stdlib.h>

#include "server.h"
#include "superclothoid/geometry/input_error.h"
#include "superclothoid/geometry/json_view.h"
#include "superclothoid/io/scene_io.h"
#include "superclothoid/pipeline/animate.h"
#include "superclothoid/render/sequence.h"
#include "zip.h"

// The native jobs. Kept apart from the HTTP code: httplib.h includes <resolv.h>, whose `_res`
// macro breaks Eigen's headers (a parameter of that name) in the same translation unit.
namespace sc::app::studio {

JobReply errorReply(int status, const std::string& message) {
  return {status, "application/json", nlohmann::json{{"ok", false}, {"error", message}}.dump(), ""};
}

bool ffmpegInstalled() { return render::ffmpegAvailable(); }

namespace {

// A fresh folder under the system's temporary folder, removed with its contents at the end
// of the job.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "superclothoid-studio-XXXXXX");
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

JobReply importSvg(const std::string& svg, bool gust) {
  try {
    TempDir dir;
    const std::filesystem::path file = dir.path() / "drawing.svg";
    geometry::writeFileAtomically(file, svg);
    pipeline::AnimateOptions options;  // animate's defaults: the default gust, 1 px tolerance
    options.input = file;
    options.gust = gust;
    std::vector<std::string> notes;
    std::vector<pipeline::StageReport> stages;
    const physics::SceneDef scene = pipeline::assembleScene(options, notes, stages);
    nlohmann::json reply{{"ok", true}, {"scene", io::sceneToJson(scene)}, {"notes", notes}};
    return {200, "application/json", reply.dump(), ""};
  } catch (const geometry::InputError& e) {
    // The message names the temporary file; the user dropped "the drawing".
    std::string message = e.what();
    if (const auto at = message.find("drawing.svg"); at != std::string::npos)
      message = "drawing.svg" + message.substr(at + std::string("drawing.svg").size());
    return errorReply(400, message);
  } catch (const std::exception& e) {
    return errorReply(500, std::string("error: ") + e.what());
  }
}

JobReply renderScene(const std::string& sceneJson, const std::string& format,
                     const StudioOptions& options) {
  if (format != "mp4" && format != "zip")
    return errorReply(400, "format: expected mp4 or zip, got \"" + format + "\"");
  if (format == "mp4" && !render::ffmpegAvailable())
    return errorReply(503, "ffmpeg is not installed: no MP4 can be made (ask for the frames)");
  try {
    TempDir dir;
    const std::filesystem::path file = dir.path() / "scene.json";
    geometry::writeFileAtomically(file, sceneJson);
    pipeline::AnimateOptions animate;
    animate.input = file;
    animate.outputDir = dir.path() / "out";
    animate.video = format == "mp4";
    animate.frames = format == "zip";
    animate.timeLimit = options.renderTimeLimit;
    animate.limits.frames = static_cast<std::size_t>(options.renderMaxFrames);
    const pipeline::AnimateResult result = pipeline::runAnimate(animate);
    if (!result.complete) return errorReply(422, "the run is incomplete: " + result.stopped);
    if (format == "mp4") return {200, "video/mp4", readFile(result.video), "animation.mp4"};
    std::vector<ZipEntry> entries;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(animate.outputDir))
      if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
      if (f.extension() == ".png" || f.filename() == "scene.json")
        entries.push_back({"frames/" + f.filename().string(), readFile(f)});
    return {200, "application/zip", zipStored(entries), "frames.zip"};
  } catch (const geometry::InputError& e) {
    std::string message = e.what();
    if (const auto at = message.find("scene.json"); at != std::string::npos)
      message = message.substr(at);
    return errorReply(400, message);
  } catch (const std::exception& e) {
    return errorReply(500, std::string("error: ") + e.what());
  }
}

}  // namespace sc::app::studio
