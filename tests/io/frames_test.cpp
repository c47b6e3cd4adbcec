// The frames file: records round-trip bit for bit, a file cut anywhere inside its last
// record reads back with that record dropped and a warning, corrupt complete records are
// errors naming the line, and the time-averaged velocity field of a known flow (solid
// body rotation) comes out as that flow, with the weighting and empty-cell rules.
#include "kinetri/io/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace kinetri::io {
namespace {

namespace fs = std::filesystem;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("kinetri-frames-" + std::to_string(::getpid()) + "-" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << s;
}

FramesHeader header(std::uint64_t discs) { return {"test \"scene\"", 2.0, 1.0, discs}; }

// Values that a decimal format with too few digits would not bring back.
Frame awkward_frame(double t) {
  Frame f;
  f.t = t;
  f.walls = {0.1 / 3, 2 + 1e-17, -std::numeric_limits<double>::denorm_min(), 1 - 1e-16};
  f.discs = {{1.0 / 3, 0.7, -0.0, 1e-300, 12.5, 0.01, 2.6e-3, 0xc03030},
             {std::nextafter(1.0, 2.0), 0.25, 3.14159265358979, -2.718281828459045, 0, 0.05, 1e10, 0x000000},
             {1.9, 0.9, 123456789.125, -1e-5, -7, 0.02, 0.125, 0xffffff}};
  return f;
}

void expect_same(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.walls.left, b.walls.left);
  EXPECT_EQ(a.walls.right, b.walls.right);
  EXPECT_EQ(a.walls.bottom, b.walls.bottom);
  EXPECT_EQ(a.walls.top, b.walls.top);
  ASSERT_EQ(a.discs.size(), b.discs.size());
  for (std::size_t i = 0; i < a.discs.size(); ++i) {
    const FrameDisc &p = a.discs[i], &q = b.discs[i];
    EXPECT_EQ(p.x, q.x);
    EXPECT_EQ(p.y, q.y);
    EXPECT_EQ(p.vx, q.vx);
    EXPECT_EQ(p.vy, q.vy);
    EXPECT_EQ(p.w, q.w);
    EXPECT_EQ(p.r, q.r);
    EXPECT_EQ(p.m, q.m);
    EXPECT_EQ(p.colour, q.colour);
    EXPECT_EQ(std::signbit(p.vx), std::signbit(q.vx));  // -0 stays -0
  }
}

// A file of three frames; returns the byte offsets where each line ends (after its '\n').
std::vector<std::size_t> write_three(const fs::path& file) {
  FramesWriter w;
  EXPECT_EQ(w.open(file, header(3)), "");
  for (double t : {0.0, 0.5, 1.0}) EXPECT_EQ(w.append(awkward_frame(t)), "");
  EXPECT_EQ(w.close(), "");
  const std::string s = slurp(file);
  std::vector<std::size_t> ends;
  for (std::size_t p = s.find('\n'); p != std::string::npos; p = s.find('\n', p + 1)) ends.push_back(p + 1);
  return ends;
}

TEST(Frames, RoundTripBitForBit) {
  const fs::path file = temp("roundtrip.jsonl");
  const auto ends = write_three(file);
  ASSERT_EQ(ends.size(), 4u);  // header + 3 frames, each a line
  auto r = read_frames(file);
  ASSERT_TRUE(r.ok()) << r.error().format();
  const FramesFile& ff = r.value();
  EXPECT_EQ(ff.warning, "");
  EXPECT_EQ(ff.header.scene, "test \"scene\"");
  EXPECT_EQ(ff.header.width, 2.0);
  EXPECT_EQ(ff.header.height, 1.0);
  EXPECT_EQ(ff.header.discs, 3u);
  ASSERT_EQ(ff.frames.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) expect_same(ff.frames[k], awkward_frame(0.5 * k));
  // Records are self-contained lines: the frame record is exactly frame_record.
  EXPECT_EQ(slurp(file).substr(ends[0], ends[1] - ends[0]), frame_record(awkward_frame(0)));
  fs::remove(file);
}

TEST(Frames, TruncatedFileKeepsEveryCompleteRecord) {
  const fs::path file = temp("cut.jsonl");
  const auto ends = write_three(file);
  const std::string whole = slurp(file);
  // Cut anywhere inside the last record (including just before its '\n'): the first two
  // frames are back, the third is dropped with a warning.
  for (std::size_t cut : {ends[2] + 1, ends[2] + 17, (ends[2] + ends[3]) / 2, ends[3] - 1}) {
    spit(file, whole.substr(0, cut));
    auto r = read_frames(file);
    ASSERT_TRUE(r.ok()) << "cut at " << cut << ": " << r.error().format();
    EXPECT_EQ(r.value().frames.size(), 2u) << "cut at " << cut;
    EXPECT_NE(r.value().warning.find("incomplete last record"), std::string::npos) << r.value().warning;
    EXPECT_NE(r.value().warning.find("line 4"), std::string::npos) << r.value().warning;
    expect_same(r.value().frames[1], awkward_frame(0.5));
  }
  // Cut exactly at a record's end: nothing lost, nothing to say.
  spit(file, whole.substr(0, ends[2]));
  auto r = read_frames(file);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().frames.size(), 2u);
  EXPECT_EQ(r.value().warning, "");
  // Only the header: a valid file without frames.
  spit(file, whole.substr(0, ends[0]));
  r = read_frames(file);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().frames.size(), 0u);
  // Inside the header: nothing can be read.
  spit(file, whole.substr(0, ends[0] - 3));
  r = read_frames(file);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().format().find("no complete header record"), std::string::npos) << r.error().format();
  EXPECT_NE(r.error().format().find(file.string()), std::string::npos);
  fs::remove(file);
}

TEST(Frames, CorruptRecordsAreErrorsNamingFileAndLine) {
  const fs::path file = temp("corrupt.jsonl");
  const auto ends = write_three(file);
  const std::string whole = slurp(file);
  const std::string head = whole.substr(0, ends[1]);  // header + frame 0
  struct Case {
    std::string line, where, what;
  };
  const std::vector<Case> cases = {
      {"{\"t\":1,\"walls\":[0,2,0,1],\"discs\":[[1,2,3", "line 3", "invalid JSON"},
      {"garbage", "line 3", "invalid JSON"},
      {"{\"t\":1,\"walls\":[0,2,0,1],\"discs\":[]}", "line 3: discs", "has 0 discs, the header says 3"},
      {"{\"walls\":[0,2,0,1],\"discs\":[]}", "line 3: t", "missing"},
      {"{\"t\":0.25,\"walls\":[0,2,0,1],\"discs\":[]}", "line 3: t", "time goes backwards"},
      {"{\"t\":1,\"walls\":[0,2,0],\"discs\":[]}", "line 3: walls", "[left, right, bottom, top]"},
  };
  for (const Case& c : cases) {
    std::string line = c.line;
    if (c.what.find("backwards") != std::string::npos) {
      // A complete frame 2 at an earlier time than frame 1 (t = 0.5).
      line = frame_record(awkward_frame(0.25));
      line.pop_back();
      spit(file, whole.substr(0, ends[2]) + line + "\n");
      auto r = read_frames(file);
      ASSERT_FALSE(r.ok());
      EXPECT_NE(r.error().format().find(file.string() + ": line 4: t: time goes backwards"), std::string::npos)
          << r.error().format();
      continue;
    }
    spit(file, head + line + "\n" + whole.substr(ends[2]));
    auto r = read_frames(file);
    ASSERT_FALSE(r.ok()) << c.line;
    const std::string msg = r.error().format();
    EXPECT_NE(msg.find(file.string() + ": " + c.where), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
  }
  // A number the writer never produces: null (a NaN written by a broken run), and a bad colour.
  std::string f0 = frame_record(awkward_frame(0.75));
  std::string bad = f0;
  bad.replace(bad.find("12.5"), 4, "null");
  spit(file, head + bad + whole.substr(ends[2]));
  auto r = read_frames(file);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().format().find("line 3: discs[0][4]: w is not a finite number"), std::string::npos)
      << r.error().format();
  bad = f0;
  bad.replace(bad.find("#c03030"), 7, "red");
  spit(file, head + bad + whole.substr(ends[2]));
  r = read_frames(file);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().format().find("line 3: discs[0][7]: colour"), std::string::npos) << r.error().format();
  // Not a frames file at all, an empty file, a missing file.
  spit(file, "{\"kinetri_scene\":1}\n");
  r = read_frames(file);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().format().find("line 1"), std::string::npos);
  EXPECT_NE(r.error().format().find("not a kinetri frames file"), std::string::npos) << r.error().format();
  spit(file, "");
  r = read_frames(file);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().format().find("empty file"), std::string::npos);
  fs::remove(file);
  r = read_frames(file);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().format(), file.string() + ": no such file");
}

TEST(Frames, WriterNamesAFileItCannotCreate) {
  FramesWriter w;
  const std::string e = w.open("/nonexistent-dir-kinetri/frames.jsonl", header(0));
  EXPECT_NE(e.find("/nonexistent-dir-kinetri/frames.jsonl"), std::string::npos) << e;
  EXPECT_NE(w.append(Frame{}), "");
}

// --- the velocity field ---

// Solid-body rotation at angular velocity omega about the box centre: v = omega x (p - c).
// Each cell gets samples placed symmetrically about its centre (over the frames), so the
// cell's mean position is its centre and the mean velocity is omega x (centre - c).
FramesFile rotating(std::uint32_t nx, std::uint32_t ny, double W, double H, double omega, std::uint32_t frames) {
  FramesFile ff;
  ff.header = {"rotation", W, H, std::uint64_t(nx) * ny};
  const double cw = W / nx, ch = H / ny, cx = W / 2, cy = H / 2;
  const double ox[4] = {-0.25, 0.25, 0.25, -0.25}, oy[4] = {-0.25, -0.25, 0.25, 0.25};
  for (std::uint32_t k = 0; k < frames; ++k) {
    Frame f;
    f.t = 0.1 * k;
    f.walls = {0, W, 0, H};
    for (std::uint32_t j = 0; j < ny; ++j)
      for (std::uint32_t i = 0; i < nx; ++i) {
        const double x = (i + 0.5 + ox[k % 4]) * cw, y = (j + 0.5 + oy[k % 4]) * ch;
        f.discs.push_back({x, y, -omega * (y - cy), omega * (x - cx), omega, 0.1 * cw, 1.0 + i + j, 0x3060c0});
      }
    ff.frames.push_back(std::move(f));
  }
  return ff;
}

TEST(VelocityField, SolidBodyRotationComesOutAsItself) {
  const double W = 2, H = 1, omega = 1.5;
  const std::uint32_t nx = 8, ny = 4;
  const FramesFile ff = rotating(nx, ny, W, H, omega, 40);
  for (Weight weight : {Weight::mass, Weight::count}) {
    FieldOptions o;
    o.nx = nx;
    o.ny = ny;
    o.weight = weight;
    o.min_samples = 10;
    const VelocityField v = average_velocity(ff, o);
    EXPECT_EQ(v.frames, 40u);
    EXPECT_EQ(v.samples, 40u * nx * ny);
    EXPECT_EQ(v.filled, nx * ny);
    EXPECT_EQ(v.t_first, 0.0);
    EXPECT_DOUBLE_EQ(v.t_last, 3.9);
    double max_speed = 0;
    for (std::uint32_t j = 0; j < ny; ++j)
      for (std::uint32_t i = 0; i < nx; ++i) {
        const FieldCell& c = v.at(i, j);
        const double x = (i + 0.5) * W / nx - W / 2, y = (j + 0.5) * H / ny - H / 2;
        EXPECT_EQ(c.samples, 40u);
        EXPECT_TRUE(c.filled);
        EXPECT_NEAR(c.vx, -omega * y, 1e-12) << i << "," << j;
        EXPECT_NEAR(c.vy, omega * x, 1e-12) << i << "," << j;
        // Counterclockwise: the velocity turns the position vector to the left.
        EXPECT_GT(x * c.vy - y * c.vx, 0) << i << "," << j;
        max_speed = std::max(max_speed, omega * std::hypot(x, y));
      }
    EXPECT_NEAR(v.max_speed, max_speed, 1e-12);
    // The fastest cells are the corners; the first found (row-major from the bottom left) is (0, 0).
    EXPECT_EQ(v.max_i, 0u);
    EXPECT_EQ(v.max_j, 0u);
  }
}

TEST(VelocityField, WeightingEmptyCellsFromAndClamping) {
  FramesFile ff;
  ff.header = {"two", 1, 1, 3};
  for (int k = 0; k < 4; ++k) {
    Frame f;
    f.t = k;
    f.walls = {0, 1, 0, 1};
    // Cell (0, 0): a heavy slow disc and a light fast one; cell (1, 1): one disc, reaching
    // past the right wall (a displaced wall lets a centre leave the box at rest).
    f.discs = {{0.2, 0.2, 1, 0, 0, 0.01, 3, 0}, {0.3, 0.1, -1, 2, 0, 0.01, 1, 0}, {1.004, 0.9, 0, -k * 1.0, 0, 0.01, 1, 0}};
    ff.frames.push_back(f);
  }
  FieldOptions o;
  o.nx = o.ny = 2;
  o.min_samples = 4;
  VelocityField v = average_velocity(ff, o);
  EXPECT_NEAR(v.at(0, 0).vx, (3 * 1 + 1 * -1) / 4.0, 1e-15);  // mass-weighted
  EXPECT_NEAR(v.at(0, 0).vy, (1 * 2) / 4.0, 1e-15);
  EXPECT_EQ(v.at(0, 0).samples, 8u);
  EXPECT_TRUE(v.at(1, 1).filled);  // 4 samples: exactly min_samples
  EXPECT_NEAR(v.at(1, 1).vy, -(0 + 1 + 2 + 3) / 4.0, 1e-15);
  EXPECT_FALSE(v.at(1, 0).filled);
  EXPECT_EQ(v.at(1, 0).samples, 0u);
  EXPECT_EQ(v.filled, 2u);
  o.weight = Weight::count;
  v = average_velocity(ff, o);
  EXPECT_NEAR(v.at(0, 0).vx, 0.0, 1e-15);
  EXPECT_NEAR(v.at(0, 0).vy, 1.0, 1e-15);
  // From t = 2: two frames, so the lone disc's cell has 2 samples and stays empty.
  o.from = 2;
  v = average_velocity(ff, o);
  EXPECT_EQ(v.frames, 2u);
  EXPECT_EQ(v.t_first, 2.0);
  EXPECT_EQ(v.at(1, 1).samples, 2u);
  EXPECT_FALSE(v.at(1, 1).filled);
  EXPECT_EQ(v.at(1, 1).vx, 0.0);
  EXPECT_TRUE(v.at(0, 0).filled);
  o.from = 3.5;
  EXPECT_EQ(average_velocity(ff, o).frames, 0u);
}

}  // namespace
}  // namespace kinetri::io
