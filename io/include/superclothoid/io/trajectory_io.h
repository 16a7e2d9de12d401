#pragma once
// The trajectory file (docs/FORMATS.md, "Trajectory"): JSON <-> Trajectory, the one place
// where trajectories are read and written.

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/physics/scene.h"
#include "superclothoid/render/trajectory.h"

namespace sc::io {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;

// Throws InputError (file + JSON path) for malformed input; `baseDir` resolves the
// background picture and the photo's files (render.photo), which must exist; the photo is
// decoded here.
Trajectory parseTrajectory(const JsonView& root, const std::filesystem::path& baseDir);
Trajectory readTrajectoryFile(const std::filesystem::path& file);

// The file of a recorded run: the trajectory, and the run's statistics and notes. The photo's
// files (scene.photo, when it came from files) are written relative to `fileDir`, the folder
// the file goes to (absolute paths when `fileDir` is empty).
nlohmann::json trajectoryToJson(const Trajectory& trajectory, const SimulationRecord& run,
                                const std::filesystem::path& fileDir = {});

// The photo a scene or trajectory names, its pictures read and decoded (PNG or JPEG), its
// relative files resolved against `baseDir`. Throws InputError naming `source` and `where`
// (the JSON path of the hint) when a file is missing or cannot be decoded, or when the clean
// plate's size differs from the photo's.
std::shared_ptr<const PhotoLayer> loadPhoto(const PhotoHint& hint,
                                            const std::filesystem::path& baseDir,
                                            const std::string& source, const std::string& where);
// The hint naming a photo's files relative to `fileDir` (absolute when empty, or when the
// two have no common root). Precondition: layer.photoFile is set.
PhotoHint photoHintOf(const PhotoLayer& layer, const std::filesystem::path& fileDir);
// `file` as a file in `fileDir` names it: relative when possible, else absolute.
std::string pathFrom(const std::filesystem::path& file, const std::filesystem::path& fileDir);

// {"solves", "contact_solves", "max_contacts", "newton_iterations", ...}
nlohmann::json contactStatsToJson(const ContactStatsSink& stats);

}  // namespace sc::io
