// Frames: the state of every disc at chosen simulated times, the frames file that
// `kinetri run --snapshots` appends to (DIR/frames.jsonl, docs/pictures.md) and the
// time-averaged velocity field that `kinetri streams` draws. The file is JSON Lines: a
// header line, then one line per frame, each complete on its own; a record counts only
// with its '\n' terminator, so a run killed mid-write leaves a file whose complete
// records all read back (the reader drops an unterminated last line and says so).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "kinetri/io/svg.hpp"
#include "kinetri/scene/result.hpp"

namespace kinetri::io {

inline constexpr int kFramesVersion = 1;

struct FrameDisc {
  double x = 0, y = 0, vx = 0, vy = 0;
  double w = 0;  // angular velocity, rad/s (counterclockwise positive)
  double r = 0, m = 0;
  std::uint32_t colour = 0;  // 0xRRGGBB
};

struct Frame {
  double t = 0;
  WallPositions walls;  // where the (possibly oscillating) walls are at t
  std::vector<FrameDisc> discs;
};

struct FramesHeader {
  std::string scene;
  double width = 0, height = 0;  // the box at rest
  std::uint64_t discs = 0;       // every frame holds this many
};

/// The header line and a frame's line, each ending in '\n'. Doubles are written in the
/// shortest form that reads back to the same value.
std::string header_record(const FramesHeader& header);
std::string frame_record(const Frame& frame);

/// Appends records to a frames file, flushing each so that a killed run keeps them.
class FramesWriter {
 public:
  FramesWriter() = default;
  FramesWriter(const FramesWriter&) = delete;
  FramesWriter& operator=(const FramesWriter&) = delete;
  ~FramesWriter();
  /// Creates (or truncates) the file and writes the header. Returns an error or empty.
  [[nodiscard]] std::string open(const std::filesystem::path& file, const FramesHeader& header);
  [[nodiscard]] std::string append(const Frame& frame);
  [[nodiscard]] std::string close();

 private:
  std::FILE* f_ = nullptr;
  std::string name_;
};

struct FramesFile {
  FramesHeader header;
  std::vector<Frame> frames;
  std::string warning;  // non-empty when an incomplete last record was dropped
};

/// Reads a whole frames file. A missing or unreadable file, a bad header, or a
/// complete line that is not a valid frame (wrong disc count, non-finite number, time
/// going backwards, ...) is an error naming the file and line; an unterminated last line
/// is dropped with a warning.
scene::Result<FramesFile> read_frames(const std::filesystem::path& file);

// --- the time-averaged velocity field ---

enum class Weight { mass, count };

struct FieldOptions {
  std::uint32_t nx = 16, ny = 16;  // cells over the box at rest
  double from = 0;                 // frames with t >= from are averaged
  Weight weight = Weight::mass;
  std::uint64_t min_samples = 10;  // cells with fewer samples stay empty
};

struct FieldCell {
  std::uint64_t samples = 0;  // disc centres seen in the cell, over all frames used
  double weight = 0;          // their total weight (mass or count)
  double vx = 0, vy = 0;      // the weighted mean velocity (0 while empty)
  bool filled = false;        // samples >= min_samples
};

struct VelocityField {
  FieldOptions options;
  double width = 0, height = 0;
  std::vector<FieldCell> cells;  // cells[j * nx + i]: column i from the left, row j from the bottom
  std::uint64_t frames = 0, samples = 0;
  double t_first = 0, t_last = 0;  // of the frames used
  std::uint64_t filled = 0;
  double max_speed = 0;            // largest mean speed of a filled cell
  std::uint32_t max_i = 0, max_j = 0;

  const FieldCell& at(std::uint32_t i, std::uint32_t j) const { return cells[j * options.nx + i]; }
  double cell_width() const { return width / options.nx; }
  double cell_height() const { return height / options.ny; }
};

/// Averages disc velocities per grid cell over the frames with t >= options.from: each
/// disc centre in each frame is one sample of its cell (centres outside the box at rest,
/// beside a displaced wall, count in the nearest cell), weighted by mass or by 1. The
/// caller checks that some frame is used (frames == 0 otherwise).
VelocityField average_velocity(const FramesFile& file, const FieldOptions& options);

/// The stream plot: one arrow per filled cell from its centre's upstream to downstream
/// side, length proportional to the mean speed (the fastest cell's arrow is 0.9 of a
/// cell), the box outline, a legend with a reference arrow, and optionally the discs of
/// `last` faintly behind.
std::string render_streams_svg(const VelocityField& field, const Frame* last, const std::string& title);

}  // namespace kinetri::io
