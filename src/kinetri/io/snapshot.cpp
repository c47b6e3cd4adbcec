#include "kinetri/io/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

namespace kinetri::io {
namespace {

double displacement(const kinetic::Oscillation& o, double t) {
  return o.active() ? o.amplitude * std::sin(2 * std::numbers::pi * o.frequency * t + o.phase) : 0.0;
}

std::string frame_name(std::uint32_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame-%05u.svg", k);
  return buf;
}

// The picture's layout, shared by the SVG and the raster: the box at rest with a margin
// that the walls never leave, and a caption band above it (metres).
struct Layout {
  double margin, band, vw, vh;
  Layout(const FrameStyle& s) {
    const double L = std::max(s.width, s.height);
    margin = 0.02 * L + std::max(0.0, s.reach);
    band = s.caption.empty() ? 0 : 0.06 * L;
    vw = s.width + 2 * margin;
    vh = s.height + 2 * margin + band;
  }
};

// Written to FILE.tmp and renamed, so a viewer never sees half a picture; unlike
// atomic_write not synced to disk, which would cost a disk flush per snapshot (about 13 ms
// each here) for pictures that the next run rewrites anyway.
std::string write_picture(const std::filesystem::path& file, const std::string& content) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot create " + tmp.string();
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) return "cannot write " + tmp.string();
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) return "cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message();
  return "";
}

}  // namespace

WallPositions wall_positions(const kinetic::EngineConfig& c, double t) {
  return {displacement(c.walls[0].normal, t), c.width + displacement(c.walls[1].normal, t),
          displacement(c.walls[2].normal, t), c.height + displacement(c.walls[3].normal, t)};
}

double wall_reach(const kinetic::EngineConfig& c) {
  double reach = 0;
  for (const kinetic::WallInit& w : c.walls)
    if (w.normal.active()) reach = std::max(reach, std::fabs(w.normal.amplitude));
  return reach;
}

std::string time_caption(double t, double spacing) {
  // Enough decimals that consecutive snapshots differ in their caption.
  const int decimals = spacing > 0 ? std::clamp(int(std::ceil(-std::log10(spacing))) + 1, 0, 12) : 3;
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.*f s", decimals, t);
  return buf;
}

std::string render_frame_svg(const Frame& f, const FrameStyle& style) {
  scene::Scene sc;
  sc.name = style.title;
  sc.width = style.width;
  sc.height = style.height;
  sc.discs.reserve(f.discs.size());
  for (const FrameDisc& d : f.discs) {
    scene::SceneDisc sd;
    sd.x = d.x;
    sd.y = d.y;
    sd.r = d.r;
    sd.colour = d.colour;
    sc.discs.push_back(sd);
  }
  SvgOptions o;
  o.edges = style.edges;
  o.hull = style.hull;
  o.title = style.title + (style.caption.empty() ? "" : ", " + style.caption);
  o.caption = style.caption;
  o.walls = f.walls;
  o.reach = style.reach;
  return render_svg(sc, o);
}

Raster render_frame_raster(const Frame& f, const FrameStyle& style, std::uint32_t pixels) {
  const Layout lay(style);
  const double scale = pixels / std::max(lay.vw, lay.vh);  // pixels per metre
  const auto even = [](double v) { return std::max<std::uint32_t>(2, 2 * std::uint32_t(std::ceil(v / 2))); };
  Raster img(even(lay.vw * scale), even(lay.vh * scale));
  const double top = lay.band + lay.margin + style.height;  // scene y = top - pixel y / scale
  const auto px = [&](double x) { return (x + lay.margin) * scale; };
  const auto py = [&](double y) { return (top - y) * scale; };
  const double L = std::max(style.width, style.height);
  double rmin = L;
  for (const FrameDisc& d : f.discs) rmin = std::min(rmin, d.r);
  const double box_w = L / 400 * scale;
  if (style.reach > 0) img.stroke_rect(px(0), py(style.height), px(style.width), py(0), 0.5 * box_w, 0x909090);
  for (const FrameDisc& d : f.discs) img.fill_disc(px(d.x), py(d.y), d.r * scale, d.colour);
  const double edge_w = std::min(L / 800, 0.2 * rmin) * scale;
  for (const auto& [list, colour, width, alpha] :
       {std::tuple{&style.edges, 0x202020u, edge_w, 0.6}, std::tuple{&style.hull, 0xd04000u, 2 * edge_w, 1.0}})
    for (const auto& [a, b] : *list) {
      if (a >= f.discs.size() || b >= f.discs.size()) continue;
      img.line(px(f.discs[a].x), py(f.discs[a].y), px(f.discs[b].x), py(f.discs[b].y), width, colour, alpha);
    }
  img.stroke_rect(px(f.walls.left), py(f.walls.top), px(f.walls.right), py(f.walls.bottom), 1.5 * box_w, 0x000000);
  if (!style.caption.empty()) {
    const std::int32_t s = std::max<std::int32_t>(1, std::int32_t(std::lround(0.6 * lay.band * scale / 7)));
    img.text(std::int32_t(std::lround(lay.margin * scale)), std::int32_t(std::lround(0.25 * lay.band * scale)),
             style.caption, s, 0x000000);
  }
  return img;
}

SnapshotWriter::SnapshotWriter(SnapshotOptions options, const kinetic::EngineConfig& config, std::string scene_name)
    : options_(std::move(options)), scene_(std::move(scene_name)), discs_(config.discs.size()) {
  // Only the box and the walls are needed: no copy of the discs.
  config_.width = config.width;
  config_.height = config.height;
  std::copy(std::begin(config.walls), std::end(config.walls), std::begin(config_.walls));
  style_.width = config.width;
  style_.height = config.height;
  style_.reach = wall_reach(config);
  style_.title = scene_;
}

SnapshotWriter::~SnapshotWriter() = default;

double SnapshotWriter::time(std::uint32_t k) const {
  if (k + 1 >= options_.count) return options_.until;
  return options_.until * k / (options_.count - 1);
}

void SnapshotWriter::open() {
  namespace fs = std::filesystem;
  const fs::path snaps = options_.dir / "snapshots";
  std::error_code ec;
  fs::create_directories(snaps, ec);
  if (ec) throw SnapshotError("cannot create directory " + snaps.string() + ": " + ec.message());
  // A series is one run: frames left by an earlier, longer run would mix in.
  for (const auto& e : fs::directory_iterator(snaps, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("frame-", 0) == 0 && e.path().extension() == ".svg") fs::remove(e.path(), ec);
  }
  fs::remove(options_.dir / "animation.mp4", ec);
  FramesHeader h;
  h.scene = scene_;
  h.width = config_.width;
  h.height = config_.height;
  h.discs = discs_;
  if (const std::string e = frames_.open(options_.dir / "frames.jsonl", h); !e.empty()) throw SnapshotError(e);
  const std::string ffmpeg = options_.ffmpeg.find('/') != std::string::npos ? options_.ffmpeg : find_on_path(options_.ffmpeg);
  if (ffmpeg.empty()) {
    notes_.push_back("animation skipped: " + options_.ffmpeg + " not found on PATH (install ffmpeg to get " +
                     (options_.dir / "animation.mp4").string() + ")");
    return;
  }
  ffmpeg_ = ffmpeg;
}

void SnapshotWriter::write(const Frame& frame, const std::vector<IndexPair>& edges, const std::vector<IndexPair>& hull) {
  namespace fs = std::filesystem;
  if (frame.discs.size() != discs_)
    throw SnapshotError("a frame of " + std::to_string(frame.discs.size()) + " discs in a series of " +
                        std::to_string(discs_));
  const double spacing = options_.count > 1 ? options_.until / (options_.count - 1) : 0;
  style_.caption = time_caption(frame.t, spacing);
  style_.edges = options_.triangulation ? edges : std::vector<IndexPair>{};
  style_.hull = options_.triangulation ? hull : std::vector<IndexPair>{};
  const fs::path svg = options_.dir / "snapshots" / frame_name(written_);
  if (const std::string e = write_picture(svg, render_frame_svg(frame, style_)); !e.empty()) throw SnapshotError(e);
  if (const std::string e = frames_.append(frame); !e.empty()) throw SnapshotError(e);
  if (!ffmpeg_.empty()) {
    const Raster img = render_frame_raster(frame, style_, options_.video_pixels);
    if (!video_) {
      video_ = std::make_unique<VideoEncoder>();
      if (const std::string e = video_->start(ffmpeg_, options_.dir / "animation.mp4", img.width(), img.height(),
                                              options_.fps);
          !e.empty()) {
        notes_.push_back("animation failed: " + e);
        ffmpeg_.clear();
        video_.reset();
      }
    }
    if (video_) {
      if (const std::string e = video_->add(img); !e.empty()) {
        notes_.push_back("animation failed: " + e);
        ffmpeg_.clear();
        video_.reset();
      }
    }
  }
  ++written_;
}

void SnapshotWriter::finish() {
  const std::string frames_file = (options_.dir / "frames.jsonl").string();
  if (const std::string e = frames_.close(); !e.empty()) throw SnapshotError(e);
  std::string line = "wrote " + std::to_string(written_) + " of " + std::to_string(options_.count) + " snapshots (" +
                     (options_.dir / "snapshots" / "frame-NNNNN.svg").string() + ") and " + frames_file;
  if (written_ < options_.count) line += "; the run stopped before the rest";
  notes_.insert(notes_.begin(), line);
  if (video_) {
    const std::uint64_t n = video_->frames();
    if (const std::string e = video_->finish(); !e.empty()) {
      notes_.push_back("animation failed: " + e);
    } else {
      char fps[32];
      std::snprintf(fps, sizeof fps, "%g", options_.fps);
      notes_.push_back("wrote " + (options_.dir / "animation.mp4").string() + " (" + std::to_string(n) +
                       " frames at " + fps + " fps)");
    }
    video_.reset();
  }
}

}  // namespace kinetri::io
