// Reading scene files (format version 1, docs/scene-format.md). The whole file is checked
// before a Scene is returned: JSON syntax, types, ranges, unknown keys, materials, impact
// laws and wall oscillations, then the generators run, then every disc is checked exactly
// for containment (in the box at t = 0) and overlap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "kinetri/scene/result.hpp"
#include "kinetri/scene/scene.hpp"

namespace kinetri::scene {

inline constexpr int kSceneFormatVersion = 1;
inline constexpr std::uint64_t kMaxDiscs = 10'000'000;
inline constexpr double kMaxAspect = 1e12;
inline constexpr std::size_t kMaxMaterials = 256;  // laws are a materials^2 table

/// Reads and validates a scene file; errors name the file as given. A seed override
/// (`kinetri run --seed S`) replaces the scene's seed and every generator's own seed:
/// generator k then draws from mix(S, k), a new realization of the same recipe.
Result<Scene> read_scene(const std::filesystem::path& file,
                         std::optional<std::uint64_t> seed_override = std::nullopt);

/// The same from text already in memory; `file` is only used in messages. `max_discs`
/// (at most kMaxDiscs) lowers the disc limit: the fuzz target's, so that one input cannot
/// ask for minutes and gigabytes of generated discs (docs/fuzzing.md, fuzz_scene).
Result<Scene> parse_scene(std::string_view text, const std::string& file,
                          std::optional<std::uint64_t> seed_override = std::nullopt,
                          std::uint64_t max_discs = kMaxDiscs);

/// Checks containment of scene.discs in the box at t = 0, that the largest disc fits
/// between oscillating opposite walls at their closest, and pairwise overlap, all exactly
/// (grid accelerated). Returns the first problem, with the JSON paths of the discs involved.
Result<bool> validate_discs(const Scene& scene, const std::string& file);

}  // namespace kinetri::scene
