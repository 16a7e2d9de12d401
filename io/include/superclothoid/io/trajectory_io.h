#pragma once
// The trajectory file (docs/FORMATS.md, "Trajectory"): JSON <-> Trajectory, the one place
// where trajectories are read and written.

#include <filesystem>

#include <nlohmann/json.hpp>

#include "superclothoid/geometry/json_view.h"
#include "superclothoid/physics/scene.h"
#include "superclothoid/render/trajectory.h"

namespace sc::io {
using namespace sc::geometry;
using namespace sc::physics;
using namespace sc::render;

// Throws InputError (file + JSON path) for malformed input; `baseDir` resolves the
// background picture, which must exist.
Trajectory parseTrajectory(const JsonView& root, const std::filesystem::path& baseDir);
Trajectory readTrajectoryFile(const std::filesystem::path& file);

// The file of a recorded run: the trajectory, and the run's statistics and notes.
nlohmann::json trajectoryToJson(const Trajectory& trajectory, const SimulationRecord& run);

// {"solves", "contact_solves", "max_contacts", "newton_iterations", ...}
nlohmann::json contactStatsToJson(const ContactStatsSink& stats);

}  // namespace sc::io
