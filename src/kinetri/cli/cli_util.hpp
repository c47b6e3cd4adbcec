// Helpers shared by subcommands: loading a scene with the standard error report, and the
// conversion of scene discs to the predicates' Disc<double> (exact: both are doubles).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kinetri/geometry/predicates.hpp"
#include "kinetri/scene/scene.hpp"

namespace kinetri::cli {

/// Reads and validates a scene; on failure prints "FILE: PATH: MESSAGE" to stderr and
/// returns nullopt (the caller exits with kExitBadInput).
std::optional<scene::Scene> load_scene_or_report(const std::string& file);

std::vector<geometry::Disc<double>> predicate_discs(const scene::Scene& s);

}  // namespace kinetri::cli
