// kinetri streams: the time-averaged velocity field of a run's frames (DIR/frames.jsonl,
// written by `kinetri run --snapshots`) as arrows over a grid, so that convection rolls
// can be seen; writes DIR/streams.svg and prints a short summary.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "kinetri/cli/commands.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/io/frames.hpp"

namespace kinetri::cli {

namespace {

struct StreamsOptions {
  std::string dir;
  std::string grid = "16";
  double from = -std::numeric_limits<double>::infinity();
  std::string out;
  std::string weight = "mass";
  std::uint64_t min_samples = 10;
  bool no_discs = false;
};

// "NX" or "NXxNY", each in [1, 1000]; NY from the box's aspect ratio when not given.
bool parse_grid(const std::string& g, std::uint32_t& nx, std::uint32_t& ny) {
  const auto number = [](const std::string& s, std::uint32_t& v) {
    if (s.empty() || s.size() > 4 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    v = static_cast<std::uint32_t>(std::stoul(s));
    return v >= 1 && v <= 1000;
  };
  const auto x = g.find('x');
  if (x == std::string::npos) {
    ny = 0;
    return number(g, nx);
  }
  return number(g.substr(0, x), nx) && number(g.substr(x + 1), ny);
}

int streams(const StreamsOptions& opt) {
  namespace fs = std::filesystem;
  io::FieldOptions fo;
  if (!parse_grid(opt.grid, fo.nx, fo.ny)) {
    std::cerr << "kinetri streams: --grid: expected NX or NXxNY with counts from 1 to 1000 (got '" << opt.grid
              << "')\n";
    return kExitBadInput;
  }
  if (opt.weight != "mass" && opt.weight != "count") {
    std::cerr << "kinetri streams: --weight: expected mass or count (got '" << opt.weight << "')\n";
    return kExitBadInput;
  }
  if (std::isnan(opt.from)) {
    std::cerr << "kinetri streams: --from must be a number\n";
    return kExitBadInput;
  }
  std::error_code ec;
  if (!fs::is_directory(opt.dir, ec)) {
    std::cerr << opt.dir << ": " << (fs::exists(opt.dir, ec) ? "not a directory" : "no such directory")
              << " (give the --out directory of a `kinetri run --snapshots K` run)\n";
    return kExitBadInput;
  }
  const fs::path file = fs::path(opt.dir) / "frames.jsonl";
  auto frames = io::read_frames(file);
  if (!frames) {
    std::cerr << frames.error().format();
    if (frames.error().message == "no such file") std::cerr << " (written by `kinetri run --snapshots K`)";
    std::cerr << "\n";
    return kExitBadInput;
  }
  const io::FramesFile& ff = frames.value();
  if (!ff.warning.empty()) std::cerr << file.string() << ": warning: " << ff.warning << "\n";
  if (ff.frames.empty()) {
    std::cerr << file.string() << ": no frames (only the header" << (ff.warning.empty() ? "" : " and a cut record")
              << ")\n";
    return kExitBadInput;
  }
  if (fo.ny == 0) fo.ny = std::max<std::uint32_t>(1, static_cast<std::uint32_t>(std::lround(fo.nx * ff.header.height / ff.header.width)));
  fo.ny = std::min<std::uint32_t>(fo.ny, 1000);
  fo.from = opt.from;
  fo.weight = opt.weight == "mass" ? io::Weight::mass : io::Weight::count;
  fo.min_samples = opt.min_samples;
  const io::VelocityField v = io::average_velocity(ff, fo);
  if (v.frames == 0) {
    std::cerr << file.string() << ": no frame at t >= " << opt.from << " (the last is at t = " << ff.frames.back().t
              << " s)\n";
    return kExitBadInput;
  }
  const fs::path out = opt.out.empty() ? fs::path(opt.dir) / "streams.svg" : fs::path(opt.out);
  const std::string title = ff.header.scene + ": time-averaged velocity";
  if (const std::string e = io::atomic_write(out, io::render_streams_svg(v, opt.no_discs ? nullptr : &ff.frames.back(), title));
      !e.empty()) {
    std::cerr << "kinetri streams: cannot write " << out.string() << ": " << e << "\n";
    return kExitBadInput;
  }
  std::cout << "kinetri streams " << file.string() << " (" << ff.header.scene << ", " << ff.header.discs << " discs)\n"
            << "  frames   " << v.frames << " of " << ff.frames.size() << ", t = " << v.t_first << " to " << v.t_last
            << " s\n"
            << "  grid     " << fo.nx << " x " << fo.ny << " cells of " << v.cell_width() << " x " << v.cell_height()
            << " m, " << opt.weight << "-weighted\n"
            << "  samples  " << v.samples << " (a disc centre in a frame); " << v.filled << " cells with >= "
            << fo.min_samples << " samples drawn, " << (v.cells.size() - v.filled) << " left empty\n"
            << "  max mean speed " << v.max_speed << " m/s in cell (" << v.max_i << ", " << v.max_j
            << ") (column, row from the bottom left)\n"
            << "  wrote " << out.string() << "\n";
  return kExitOk;
}

}  // namespace

void add_streams(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<StreamsOptions>();
  auto* cmd = app.add_subcommand("streams", "Draw the time-averaged velocity field of a run's frames (DIR/streams.svg)");
  cmd->add_option("dir", opt->dir, "Output directory of `kinetri run --snapshots K` (holds frames.jsonl)")->required();
  cmd->add_option("--grid", opt->grid, "Cells: NX or NXxNY (default 16; NY from the box's aspect ratio)");
  cmd->add_option("--from", opt->from, "Average only frames with t >= T0 (skip the transient)");
  cmd->add_option("--out", opt->out, "SVG file to write (default DIR/streams.svg)");
  cmd->add_option("--weight", opt->weight, "Per-cell mean: mass (default, the barycentric velocity) or count");
  cmd->add_option("--min-samples", opt->min_samples, "Cells with fewer samples stay empty (default 10)");
  cmd->add_flag("--no-discs", opt->no_discs, "Leave out the faint discs of the last frame");
  cmd->callback([opt, &exit_code] { exit_code = streams(*opt); });
}

}  // namespace kinetri::cli
