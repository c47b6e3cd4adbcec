// SVG snapshots of a scene: the box outline, every disc filled in its colour, and
// optionally the finite edges of a triangulation and its convex hull. The viewBox is in
// scene units (metres) with the y axis pointing up (a flip transform), so coordinates in
// the file are the scene's own. Triangulation data comes in as plain index pairs. For
// snapshots of a shaken box the walls can be drawn where they are at that time (the box
// at rest then stays as a faint dashed outline), with a caption band above the box.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kinetri/scene/scene.hpp"

namespace kinetri::io {

using IndexPair = std::pair<std::uint32_t, std::uint32_t>;

/// Where the four walls are: left and right as x, bottom and top as y.
struct WallPositions {
  double left = 0, right = 0, bottom = 0, top = 0;
};

struct SvgOptions {
  std::vector<IndexPair> edges;  // finite triangulation edges (disc indices)
  std::vector<IndexPair> hull;   // hull edges, drawn highlighted
  double pixels = 800;           // size of the longer side in the width/height attributes
  std::string title;             // <title>; the scene name when empty
  std::string caption;           // text in a band above the box (e.g. the time); none when empty
  std::optional<WallPositions> walls;  // the walls displaced; the box at rest drawn dashed
  double reach = 0;  // how far walls can move: extra margin, so a series shares one viewBox
};

std::string render_svg(const scene::Scene& scene, const SvgOptions& options = {});

/// XML escaping of text and attribute values.
std::string svg_escape(const std::string& text);

/// A <text> element with its baseline's start at (x, y) in the current user units, `size`
/// units high; `attributes` go into the tag as they are (id, fill, ...). It is written as a
/// scaled font of size 100: renderers that round font sizes to whole units (librsvg via
/// Pango) garble a font 0.03 units high, which is what a caption in a metre box is.
std::string svg_text(double x, double y, double size, const std::string& text, const std::string& attributes = "");

/// The XML prolog, an <svg> element px_w x px_h pixels over the viewBox (x, y, w, h), its
/// <title>, and a white rectangle over the whole viewBox: how every picture kinetri draws begins.
std::string svg_open(double px_w, double px_h, double x, double y, double w, double h, const std::string& title);

/// A filled <circle> without stroke.
std::string svg_circle(double cx, double cy, double r, std::uint32_t rgb);

/// render_svg written with atomic_write. Returns an error message or empty.
[[nodiscard]] std::string write_svg(const std::string& file, const scene::Scene& scene,
                                    const SvgOptions& options = {});

}  // namespace kinetri::io
