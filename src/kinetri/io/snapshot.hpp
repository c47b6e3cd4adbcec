// Snapshots of a run (like the seed paper's figure 5): each frame drawn as an SVG with
// the discs in their colours, the walls where their oscillation has put them and the
// simulated time; appended to the frames file; and, when ffmpeg is on PATH, rasterized
// into DIR/animation.mp4. SnapshotWriter owns that series; it sees only doubles (the
// CLI converts the engine's state into a Frame), so nothing here depends on T.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinetri/io/frames.hpp"
#include "kinetri/io/raster.hpp"
#include "kinetri/io/svg.hpp"
#include "kinetri/kinetic/engine_config.hpp"

namespace kinetri::io {

/// Where each wall of `config` is at time t: at rest on its line, plus its normal
/// oscillation A sin(2 pi f t + phase) along +x (left, right) or +y (bottom, top).
WallPositions wall_positions(const kinetic::EngineConfig& config, double t);

/// The largest normal amplitude of the walls: how far outside the box at rest they go.
double wall_reach(const kinetic::EngineConfig& config);

/// "t = 1.25 s" with enough digits to tell the snapshots of a series apart.
std::string time_caption(double t, double spacing);

struct FrameStyle {
  double width = 1, height = 1;  // the box at rest
  double reach = 0;              // wall_reach: every frame of a series gets the same view
  std::string title, caption;
  std::vector<IndexPair> edges, hull;  // triangulation edges to draw (disc indices), may be empty
};

std::string render_frame_svg(const Frame& frame, const FrameStyle& style);

/// The animation frame: the same picture as the SVG (walls, discs, edges, caption in the
/// built-in font), `pixels` on the longer side, both sides even.
Raster render_frame_raster(const Frame& frame, const FrameStyle& style, std::uint32_t pixels);

/// A failure to write snapshot output (the run stops; the CLI exits 2).
struct SnapshotError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SnapshotOptions {
  std::filesystem::path dir;   // the run's output directory
  std::uint32_t count = 2;     // >= 2: snapshots at until * k / (count - 1)
  double until = 0;
  bool triangulation = false;  // draw the triangulation's edges
  double fps = 25;             // of the animation
  std::uint32_t video_pixels = 720;
  std::string ffmpeg = "ffmpeg";  // looked up on PATH unless it contains a '/'
};

/// Writes DIR/snapshots/frame-NNNNN.svg, DIR/frames.jsonl and DIR/animation.mp4.
class SnapshotWriter {
 public:
  SnapshotWriter(SnapshotOptions options, const kinetic::EngineConfig& config, std::string scene_name);
  ~SnapshotWriter();

  /// Simulated time of snapshot k (0 and until exactly at both ends).
  double time(std::uint32_t k) const;
  std::uint32_t count() const { return options_.count; }
  std::uint32_t written() const { return written_; }

  /// Creates the directories, removes the frames of an earlier run (frame-*.svg,
  /// animation.mp4), writes the frames header and starts ffmpeg if there is one. Throws
  /// SnapshotError.
  void open();
  /// The frame's SVG, its frames record and its animation frame. Throws SnapshotError.
  void write(const Frame& frame, const std::vector<IndexPair>& edges, const std::vector<IndexPair>& hull);
  /// Closes the frames file and finishes the animation. Throws SnapshotError (frames);
  /// an animation that fails is reported in notes(), since it is optional.
  void finish();
  /// One line each for the user: what was written, and why the animation was skipped.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  SnapshotOptions options_;
  kinetic::EngineConfig config_;
  std::string scene_;
  std::uint64_t discs_;
  std::string ffmpeg_;  // its path; empty when the animation is skipped
  FrameStyle style_;
  FramesWriter frames_;
  std::unique_ptr<VideoEncoder> video_;
  std::uint32_t written_ = 0;
  std::vector<std::string> notes_;
};

}  // namespace kinetri::io
