// SVG snapshots of a scene: the box outline, every disc filled in its colour, and
// optionally the finite edges of a triangulation and its convex hull. The viewBox is in
// scene units (metres) with the y axis pointing up (a flip transform), so coordinates in
// the file are the scene's own. Triangulation data comes in as plain index pairs.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kinetri/scene/scene.hpp"

namespace kinetri::io {

using IndexPair = std::pair<std::uint32_t, std::uint32_t>;

struct SvgOptions {
  std::vector<IndexPair> edges;  // finite triangulation edges (disc indices)
  std::vector<IndexPair> hull;   // hull edges, drawn highlighted
  double pixels = 800;           // size of the longer side in the width/height attributes
  std::string title;             // <title>; the scene name when empty
};

std::string render_svg(const scene::Scene& scene, const SvgOptions& options = {});

/// render_svg written with atomic_write. Returns an error message or empty.
[[nodiscard]] std::string write_svg(const std::string& file, const scene::Scene& scene,
                                    const SvgOptions& options = {});

}  // namespace kinetri::io
