// `kinetri run --snapshots` and `kinetri streams`: the snapshot series of a real run
// (times, discs, colours, the same events as without snapshots, an early stop, the
// animation or the line saying why it was skipped), the stream plot of a known rotating
// flow pointing the right way, and bad input refused with exit code 2 and the file named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "cli/run_command.hpp"
#include "kinetri/io/frames.hpp"
#include "kinetri/io/raster.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri {
namespace {

namespace fs = std::filesystem;
const fs::path kScenes = fs::path(KINETRI_SOURCE_DIR) / "data" / "scenes";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kinetri-streams-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string event_hash(const fs::path& dir) {
  std::smatch m;
  const std::string s = testing::read_all(dir / "summary.json");
  return std::regex_search(s, m, std::regex("\"event_hash\": \"([0-9a-f]+)\"")) ? m[1].str() : "";
}

// Runs with PATH replaced (the kinetri binary is called by its full path).
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

TEST(RunSnapshots, SeriesOfADefaultRun) {
  const fs::path dir = temp_dir("run"), plain = temp_dir("plain");
  const fs::path scene = kScenes / "default.json";
  testing::CommandResult r;
  {
    const fs::path empty = temp_dir("empty-path");
    fs::create_directories(empty);
    ScopedPath path(empty.string());  // no ffmpeg here
    r = testing::run_kinetri("run " + q(scene) + " --until 0.2 --snapshots 5 --snapshot-triangulation --out " + q(dir));
    fs::remove_all(empty);
  }
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("wrote 5 of 5 snapshots"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("animation skipped: ffmpeg not found on PATH"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "animation.mp4"));
  for (int k = 0; k < 5; ++k) {
    const fs::path svg = dir / "snapshots" / ("frame-0000" + std::to_string(k) + ".svg");
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const std::string pic = testing::read_all(svg);
    EXPECT_NE(pic.find("id=\"edges\""), std::string::npos);
    EXPECT_NE(pic.find("id=\"walls\""), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir / "snapshots" / "frame-00005.svg"));
  const auto frames = io::read_frames(dir / "frames.jsonl");
  ASSERT_TRUE(frames.ok()) << frames.error().format();
  const auto sc = scene::read_scene(scene);
  ASSERT_TRUE(sc.ok());
  const auto& discs = sc.value().discs;
  const auto& ff = frames.value();
  EXPECT_EQ(ff.warning, "");
  EXPECT_EQ(ff.header.discs, discs.size());
  ASSERT_EQ(ff.frames.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(ff.frames[k].t, 0.05 * k);
    for (std::size_t i = 0; i < discs.size(); ++i) {
      EXPECT_EQ(ff.frames[k].discs[i].colour, discs[i].colour);
      EXPECT_EQ(ff.frames[k].discs[i].r, discs[i].r);
      EXPECT_EQ(ff.frames[k].discs[i].m, discs[i].mass);
    }
  }
  EXPECT_EQ(ff.frames[4].t, 0.2);
  // At t = 0 the scene itself.
  for (std::size_t i = 0; i < discs.size(); ++i) {
    EXPECT_EQ(ff.frames[0].discs[i].x, discs[i].x);
    EXPECT_EQ(ff.frames[0].discs[i].vy, discs[i].vy);
  }
  // Under gravity the discs have fallen by t = 0.2 s: the frames are the run's state.
  EXPECT_NE(ff.frames[4].discs[0].y, discs[0].y);
  EXPECT_LT(ff.frames[4].discs[0].vy, 0);
  // Stopping at the snapshot times changes no event.
  const auto r2 = testing::run_kinetri("run " + q(scene) + " --until 0.2 --quiet --out " + q(plain));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_NE(event_hash(dir), "");
  EXPECT_EQ(event_hash(dir), event_hash(plain));
  fs::remove_all(dir);
  fs::remove_all(plain);
}

TEST(RunSnapshots, EarlyStopKeepsTheSnapshotsSoFar) {
  const fs::path dir = temp_dir("early");
  const auto r = testing::run_kinetri("run " + q(kScenes / "default.json") +
                                      " --until 1 --max-events 400 --snapshots 11 --out " + q(dir));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto frames = io::read_frames(dir / "frames.jsonl");
  ASSERT_TRUE(frames.ok()) << frames.error().format();
  const std::size_t n = frames.value().frames.size();
  EXPECT_GE(n, 1u);
  EXPECT_LT(n, 11u);
  EXPECT_NE(r.out.find("wrote " + std::to_string(n) + " of 11 snapshots"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the run stopped before the rest"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "snapshots" / ("frame-0000" + std::to_string(n - 1) + ".svg")));
  EXPECT_FALSE(fs::exists(dir / "snapshots" / ("frame-0000" + std::to_string(n) + ".svg")));
  fs::remove_all(dir);
}

TEST(RunSnapshots, AnimationWhenFfmpegIsThere) {
  if (io::find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not on PATH: the animation is optional";
  const fs::path dir = temp_dir("anim");
  const auto r = testing::run_kinetri("run " + q(kScenes / "ring.json") + " --until 0.3 --snapshots 6 --fps 10 --out " + q(dir));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("animation.mp4 (6 frames at 10 fps)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "animation.mp4"));
  EXPECT_EQ(r.err, "");
  fs::remove_all(dir);
}

TEST(RunSnapshots, BadOptionsExit2) {
  const std::string scene = q(kScenes / "ring.json");
  const fs::path dir = temp_dir("badopt");
  for (const std::string args : {" --until 1 --snapshots 1", " --max-events 100 --snapshots 3",
                                  " --until 1 --snapshots 3 --fps 0", " --until 1 --snapshot-triangulation",
                                  " --until 1 --snapshots x"}) {
    const auto r = testing::run_kinetri("run " + scene + args + " --out " + q(dir));
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out << r.err;
    EXPECT_NE(r.err, "") << args;
  }
  const auto r = testing::run_kinetri("run " + scene + " --until 1 --snapshots 1 --out " + q(dir));
  EXPECT_NE(r.err.find("--snapshots K needs K >= 2"), std::string::npos) << r.err;
  // An output directory that cannot be made.
  const auto r2 = testing::run_kinetri("run " + scene + " --until 0.1 --snapshots 2 --out /proc/kinetri-no");
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.err.find("/proc/kinetri-no"), std::string::npos) << r2.err;
  fs::remove_all(dir);
}

// --- streams ---

// Solid-body rotation about the box centre (counterclockwise for omega > 0), discs
// scattered over the box, `frames` frames.
void write_rotation(const fs::path& dir, double omega, int frames) {
  fs::create_directories(dir);
  io::FramesWriter w;
  const int n = 400;
  ASSERT_EQ(w.open(dir / "frames.jsonl", {"rotation", 1, 1, std::uint64_t(n)}), "");
  for (int k = 0; k < frames; ++k) {
    io::Frame f;
    f.t = 0.1 * k;
    f.walls = {0, 1, 0, 1};
    for (int i = 0; i < n; ++i) {
      // A deterministic scatter (golden-ratio sequences), different in every frame.
      const double x = std::fmod(0.5 + (i + 37 * k) * 0.6180339887498949, 1.0);
      const double y = std::fmod(0.25 + (i * 7 + k) * 0.4142135623730950, 1.0);
      f.discs.push_back({x, y, -omega * (y - 0.5), omega * (x - 0.5), 0, 0.01, 1, 0x3060c0});
    }
    ASSERT_EQ(w.append(f), "");
  }
  ASSERT_EQ(w.close(), "");
}

struct Arrow {
  double x1, y1, x2, y2;
};

std::vector<Arrow> arrows(const std::string& svg) {
  std::vector<Arrow> out;
  const auto a = svg.find("<g id=\"arrows\""), b = svg.find("</g>", a);
  if (a == std::string::npos) return out;
  const std::string group = svg.substr(a, b - a);
  const std::regex line("<line x1=\"([-0-9.e]+)\" y1=\"([-0-9.e]+)\" x2=\"([-0-9.e]+)\" y2=\"([-0-9.e]+)\"/>");
  for (auto it = std::sregex_iterator(group.begin(), group.end(), line); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4])});
  return out;
}

TEST(Streams, RotatingFlowGivesCounterclockwiseArrows) {
  const fs::path dir = temp_dir("rotation");
  write_rotation(dir, 2.0, 30);
  const auto r = testing::run_kinetri("streams " + q(dir) + " --grid 8 --weight count");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("frames   30 of 30"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("grid     8 x 8 cells"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("samples  12000"), std::string::npos) << r.out;
  // The fastest mean is in a corner cell, about omega * distance of its samples' mean.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("max mean speed ([0-9.e+-]+) m/s"))) << r.out;
  const double vmax = std::stod(m[1]);
  EXPECT_GT(vmax, 2.0 * 0.35);  // a corner cell's centre is 0.53 from the middle
  EXPECT_LT(vmax, 2.0 * 0.71);  // nothing is farther than the corner
  const std::string svg = testing::read_all(dir / "streams.svg");
  const auto as = arrows(svg);
  ASSERT_EQ(as.size(), 64u) << svg.substr(0, 2000);
  std::size_t longest = 0;
  for (std::size_t k = 0; k < as.size(); ++k) {
    const Arrow& a = as[k];
    const double mx = (a.x1 + a.x2) / 2 - 0.5, my = (a.y1 + a.y2) / 2 - 0.5;
    const double dx = a.x2 - a.x1, dy = a.y2 - a.y1, len = std::hypot(dx, dy), rad = std::hypot(mx, my);
    // Tangential and counterclockwise: the arrow turns the radius vector to the left.
    EXPECT_GT(mx * dy - my * dx, 0.9 * len * rad) << k;
    // Longer arrows farther out (speed omega * r), scaled so the longest is 0.9 of a cell.
    EXPECT_NEAR(len / rad, 0.9 * 0.125 / vmax * 2.0, 0.3 * 0.9 * 0.125 / vmax * 2.0) << k;
    if (len > std::hypot(as[longest].x2 - as[longest].x1, as[longest].y2 - as[longest].y1)) longest = k;
  }
  EXPECT_NEAR(std::hypot(as[longest].x2 - as[longest].x1, as[longest].y2 - as[longest].y1), 0.9 * 0.125, 1e-5);
  // Reversed rotation: every arrow turns the other way.
  write_rotation(dir, -2.0, 30);
  const auto r2 = testing::run_kinetri("streams " + q(dir) + " --grid 8 --out " + q(dir / "cw.svg"));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  for (const Arrow& a : arrows(testing::read_all(dir / "cw.svg")))
    EXPECT_LT(((a.x1 + a.x2) / 2 - 0.5) * (a.y2 - a.y1) - ((a.y1 + a.y2) / 2 - 0.5) * (a.x2 - a.x1), 0);
  fs::remove_all(dir);
}

TEST(Streams, FromGridAndMinSamples) {
  const fs::path dir = temp_dir("options");
  write_rotation(dir, 1.0, 10);
  auto r = testing::run_kinetri("streams " + q(dir) + " --grid 4x2 --from 0.55 --min-samples 1000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames   4 of 10, t = 0.6 to 0.9 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("grid     4 x 2 cells"), std::string::npos) << r.out;
  // 1600 samples over 8 cells: none reaches 1000, every cell is empty and said so.
  EXPECT_NE(r.out.find("0 cells with >= 1000 samples drawn, 8 left empty"), std::string::npos) << r.out;
  EXPECT_EQ(arrows(testing::read_all(dir / "streams.svg")).size(), 0u);
  fs::remove_all(dir);
}

TEST(Streams, TruncatedFramesFileIsUsedWithAWarning) {
  const fs::path dir = temp_dir("cut");
  write_rotation(dir, 1.0, 5);
  const fs::path file = dir / "frames.jsonl";
  fs::resize_file(file, fs::file_size(file) - 100);  // a writer killed inside the last record
  const auto r = testing::run_kinetri("streams " + q(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(file.string() + ": warning: ignored an incomplete last record (line 6"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("frames   4 of 4"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(Streams, OfARealRun) {
  const fs::path dir = temp_dir("real");
  const auto r = testing::run_kinetri("run " + q(kScenes / "default.json") + " --until 0.3 --snapshots 7 --quiet --out " + q(dir));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto s = testing::run_kinetri("streams " + q(dir) + " --grid 10 --no-discs");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(s.out.find("(default, 203 discs)"), std::string::npos) << s.out;
  const std::string svg = testing::read_all(dir / "streams.svg");
  EXPECT_GT(arrows(svg).size(), 10u);
  EXPECT_EQ(svg.find("<circle"), std::string::npos);  // --no-discs
  fs::remove_all(dir);
}

TEST(Streams, BadInputExit2NamingTheFile) {
  const fs::path dir = temp_dir("bad");
  struct Case {
    std::string args, message;
  };
  // A missing directory; a directory without frames; a file given instead of a directory.
  auto r = testing::run_kinetri("streams " + q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir.string() + ": no such directory"), std::string::npos) << r.err;
  fs::create_directories(dir);
  r = testing::run_kinetri("streams " + q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "frames.jsonl").string() + ": no such file"), std::string::npos) << r.err;
  std::ofstream(dir / "plain.txt") << "x";
  r = testing::run_kinetri("streams " + q(dir / "plain.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a directory"), std::string::npos) << r.err;
  // Only a header: no frames.
  {
    io::FramesWriter w;
    ASSERT_EQ(w.open(dir / "frames.jsonl", {"empty", 1, 1, 0}), "");
  }
  r = testing::run_kinetri("streams " + q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "frames.jsonl").string() + ": no frames"), std::string::npos) << r.err;
  // A corrupt record in the middle.
  write_rotation(dir, 1.0, 3);
  std::string text = testing::read_all(dir / "frames.jsonl");
  text.replace(text.find("\n{\"t\":0.1") + 10, 5, "#####");
  std::ofstream(dir / "frames.jsonl", std::ios::trunc) << text;
  r = testing::run_kinetri("streams " + q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "frames.jsonl").string() + ": line 3: invalid JSON"), std::string::npos) << r.err;
  // Not a frames file.
  std::ofstream(dir / "frames.jsonl", std::ios::trunc) << "{\"kinetri_scene\": 1}\n";
  r = testing::run_kinetri("streams " + q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a kinetri frames file"), std::string::npos) << r.err;
  // Bad options on a good file.
  write_rotation(dir, 1.0, 3);
  for (const Case& c : std::vector<Case>{{" --grid 0", "--grid"},
                                         {" --grid 4x", "--grid"},
                                         {" --grid 3y4", "--grid"},
                                         {" --grid 100000", "--grid"},
                                         {" --weight volume", "--weight"},
                                         {" --from 5", "no frame at t >= 5 (the last is at t = 0.2 s)"},
                                         {" --out /proc/kinetri-no/s.svg", "/proc/kinetri-no/s.svg"}}) {
    r = testing::run_kinetri("streams " + q(dir) + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kinetri
