// Snapshot pictures: the SVG is well-formed XML (checked by a small parser here), has one
// circle per disc with its colour and radius, walls where A sin(2 pi f t + phase) puts
// them, the time in its caption; the stream plot is well-formed too; the rasterizer
// covers pixels as a disc, a rectangle and text should; SnapshotWriter writes a series
// (and the animation when ffmpeg is on PATH).
#include "kinetri/io/snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

namespace kinetri::io {
namespace {

namespace fs = std::filesystem;

// --- a small XML parser: enough to say a file is well-formed and to find elements ---

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<std::string> ancestors;  // names of the enclosing elements, outermost first
  std::string parent_id;               // id of the nearest enclosing element that has one
  std::string text;                    // character data directly inside
};

bool name_char(char c, bool first) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':' ||
         (!first && (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.'));
}

// Entities must be one of the five predefined ones or a character reference.
bool entities_ok(const std::string& s) {
  for (std::size_t p = s.find('&'); p != std::string::npos; p = s.find('&', p + 1)) {
    const std::size_t e = s.find(';', p);
    if (e == std::string::npos) return false;
    const std::string ent = s.substr(p + 1, e - p - 1);
    if (ent != "amp" && ent != "lt" && ent != "gt" && ent != "quot" && ent != "apos" && ent.rfind('#', 0) != 0)
      return false;
  }
  return true;
}

// Parses `xml`; returns an empty string and fills `out` if it is well-formed (one root,
// tags balanced and properly nested, attributes quoted and unique, no stray '<' or '&').
std::string parse_xml(const std::string& xml, std::vector<Element>& out) {
  std::vector<std::size_t> open;  // indices into out
  std::vector<std::string> ids;
  std::size_t p = 0, roots = 0;
  if (xml.rfind("<?xml", 0) == 0) {
    p = xml.find("?>");
    if (p == std::string::npos) return "unterminated XML declaration";
    p += 2;
  }
  while (p < xml.size()) {
    const std::size_t lt = xml.find('<', p);
    const std::string text = xml.substr(p, (lt == std::string::npos ? xml.size() : lt) - p);
    if (text.find('>') != std::string::npos || !entities_ok(text)) return "bad character data: " + text;
    if (!open.empty()) out[open.back()].text += text;
    else if (text.find_first_not_of(" \n\t\r") != std::string::npos) return "text outside the root: " + text;
    if (lt == std::string::npos) break;
    if (xml.compare(lt, 4, "<!--") == 0) {
      const std::size_t e = xml.find("-->", lt);
      if (e == std::string::npos) return "unterminated comment";
      p = e + 3;
      continue;
    }
    const std::size_t gt = xml.find('>', lt);
    if (gt == std::string::npos) return "unterminated tag";
    std::string tag = xml.substr(lt + 1, gt - lt - 1);
    p = gt + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || out[open.back()].name != name) return "mismatched closing tag </" + name + ">";
      open.pop_back();
      ids.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    std::size_t k = 0;
    if (tag.empty() || !name_char(tag[0], true)) return "bad tag <" + tag + ">";
    while (k < tag.size() && name_char(tag[k], false)) ++k;
    Element el;
    el.name = tag.substr(0, k);
    for (std::size_t o : open) el.ancestors.push_back(out[o].name);
    for (auto it = ids.rbegin(); it != ids.rend(); ++it)
      if (!it->empty()) {
        el.parent_id = *it;
        break;
      }
    while (true) {
      while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
      if (k == tag.size()) break;
      const std::size_t a = k;
      if (!name_char(tag[k], true)) return "bad attribute in <" + tag + ">";
      while (k < tag.size() && name_char(tag[k], false)) ++k;
      const std::string an = tag.substr(a, k - a);
      if (k + 1 >= tag.size() || tag[k] != '=' || tag[k + 1] != '"') return "attribute " + an + " not =\"quoted\"";
      const std::size_t e = tag.find('"', k + 2);
      if (e == std::string::npos) return "unterminated attribute " + an;
      const std::string val = tag.substr(k + 2, e - k - 2);
      if (val.find('<') != std::string::npos || !entities_ok(val)) return "bad attribute value " + val;
      if (!el.attrs.emplace(an, val).second) return "duplicate attribute " + an;
      k = e + 1;
      if (k < tag.size() && !std::isspace(static_cast<unsigned char>(tag[k]))) return "no space after attribute " + an;
    }
    if (open.empty()) ++roots;
    if (roots > 1) return "more than one root element";
    out.push_back(el);
    if (!self_closing) {
      open.push_back(out.size() - 1);
      ids.push_back(el.attrs.count("id") ? el.attrs.at("id") : "");
    }
  }
  if (!open.empty()) return "unclosed <" + out[open.back()].name + ">";
  if (roots != 1) return "no root element";
  return "";
}

std::vector<const Element*> find(const std::vector<Element>& els, const std::string& name, const std::string& parent_id = "") {
  std::vector<const Element*> r;
  for (const Element& e : els)
    if (e.name == name && (parent_id.empty() || e.parent_id == parent_id)) r.push_back(&e);
  return r;
}

double num(const Element& e, const std::string& attr) { return std::stod(e.attrs.at(attr)); }

TEST(XmlCheck, RejectsWhatIsNotWellFormed) {
  std::vector<Element> els;
  EXPECT_EQ(parse_xml("<a x=\"1\"><b/>t &amp; u</a>", els), "");
  for (const char* bad : {"<a><b></a></b>", "<a>", "<a x=1/>", "<a x=\"1\" x=\"2\"/>", "<a/><b/>", "<a>&nbsp;</a>",
                          "<a>x < y</a>", "text"}) {
    els.clear();
    EXPECT_NE(parse_xml(bad, els), "") << bad;
  }
}

// --- the snapshot SVG ---

kinetic::EngineConfig shaken_box() {
  kinetic::EngineConfig c;
  c.width = 2;
  c.height = 1;
  c.walls[0].normal = {0.01, 5, 0};    // left
  c.walls[1].normal = {0.01, 5, 0};    // right: the box shaken sideways as a whole
  c.walls[2].normal = {0.03, 10, 0.5};  // bottom
  c.walls[3].normal = {-0.02, 2, 1.0};  // top, on its own
  c.walls[0].tangential = {0.05, 3, 0};  // moves no wall line
  return c;
}

Frame three_disc_frame(const kinetic::EngineConfig& c, double t) {
  Frame f;
  f.t = t;
  f.walls = wall_positions(c, t);
  f.discs = {{0.5, 0.3, 1, 0, 0, 0.1, 1, 0xc03030}, {1.5, 0.5, 0, 1, 0, 0.25, 6, 0x3060c0},
             {1.0, 0.8, 0, 0, 0, 0.05, 0.25, 0xe0c020}};
  return f;
}

TEST(Snapshot, WallPositionsFollowTheNormalOscillations) {
  const kinetic::EngineConfig c = shaken_box();
  for (double t : {0.0, 0.013, 0.1, 0.77}) {
    const WallPositions w = wall_positions(c, t);
    const double two_pi = 2 * std::numbers::pi;
    EXPECT_DOUBLE_EQ(w.left, 0.01 * std::sin(two_pi * 5 * t));
    EXPECT_DOUBLE_EQ(w.right, 2 + 0.01 * std::sin(two_pi * 5 * t));
    EXPECT_DOUBLE_EQ(w.bottom, 0.03 * std::sin(two_pi * 10 * t + 0.5));
    EXPECT_DOUBLE_EQ(w.top, 1 - 0.02 * std::sin(two_pi * 2 * t + 1.0));
  }
  EXPECT_EQ(wall_reach(c), 0.03);
  // Static walls stay on the box at rest.
  kinetic::EngineConfig still;
  still.width = 3;
  still.height = 2;
  const WallPositions w = wall_positions(still, 0.4);
  EXPECT_EQ(w.left, 0.0);
  EXPECT_EQ(w.right, 3.0);
  EXPECT_EQ(w.bottom, 0.0);
  EXPECT_EQ(w.top, 2.0);
  EXPECT_EQ(wall_reach(still), 0.0);
}

TEST(Snapshot, SvgIsWellFormedWithEveryDiscAndTheDisplacedWalls) {
  const kinetic::EngineConfig c = shaken_box();
  const double t = 0.013;
  const Frame f = three_disc_frame(c, t);
  FrameStyle st;
  st.width = 2;
  st.height = 1;
  st.reach = wall_reach(c);
  st.title = "shaken <box>";
  st.caption = time_caption(t, 0.001);
  st.edges = {{0, 1}, {1, 2}};
  st.hull = {{0, 2}};
  const std::string svg = render_frame_svg(f, st);
  std::vector<Element> els;
  ASSERT_EQ(parse_xml(svg, els), "") << svg;
  ASSERT_EQ(els[0].name, "svg");
  const auto circles = find(els, "circle", "discs");
  ASSERT_EQ(circles.size(), f.discs.size());
  for (std::size_t i = 0; i < circles.size(); ++i) {
    EXPECT_DOUBLE_EQ(num(*circles[i], "cx"), f.discs[i].x);
    EXPECT_DOUBLE_EQ(num(*circles[i], "cy"), f.discs[i].y);
    EXPECT_DOUBLE_EQ(num(*circles[i], "r"), f.discs[i].r);
  }
  EXPECT_EQ(circles[0]->attrs.at("fill"), "#c03030");
  EXPECT_EQ(circles[1]->attrs.at("fill"), "#3060c0");
  EXPECT_EQ(circles[2]->attrs.at("fill"), "#e0c020");
  // The big disc is drawn big: its radius is in scene units like the box.
  EXPECT_GT(num(*circles[1], "r"), 2 * num(*circles[0], "r"));
  // The walls, displaced; the box at rest stays as a reference.
  std::vector<const Element*> walls, box;
  for (const Element* r : find(els, "rect")) {
    if (r->attrs.count("id") && r->attrs.at("id") == "walls") walls.push_back(r);
    if (r->attrs.count("id") && r->attrs.at("id") == "box") box.push_back(r);
  }
  ASSERT_EQ(walls.size(), 1u);
  ASSERT_EQ(box.size(), 1u);
  const WallPositions w = wall_positions(c, t);
  EXPECT_NEAR(num(*walls[0], "x"), w.left, 1e-10);
  EXPECT_NEAR(num(*walls[0], "y"), w.bottom, 1e-10);
  EXPECT_NEAR(num(*walls[0], "width"), w.right - w.left, 1e-10);
  EXPECT_NEAR(num(*walls[0], "height"), w.top - w.bottom, 1e-10);
  EXPECT_GT(std::fabs(w.bottom), 0.01);  // the test means something: the floor has moved
  EXPECT_EQ(num(*box[0], "x"), 0.0);
  EXPECT_EQ(num(*box[0], "width"), 2.0);
  // Both are inside the y-up group, which maps scene (x, y) to (x, H - y).
  EXPECT_EQ(walls[0]->ancestors.back(), "g");
  bool flipped = false;
  for (const Element* g : find(els, "g"))
    if (g->attrs.count("transform") && g->attrs.at("transform") == "matrix(1 0 0 -1 0 1)") flipped = true;
  EXPECT_TRUE(flipped);
  // The view leaves room for the walls' whole swing: it starts below -reach.
  std::istringstream vb(els[0].attrs.at("viewBox"));
  double x0, y0, vw, vh;
  vb >> x0 >> y0 >> vw >> vh;
  EXPECT_LT(x0, -st.reach);
  EXPECT_GT(x0 + vw, 2 + st.reach);
  // Caption with the time, triangulation edges and hull.
  bool caption = false;
  for (const Element* e : find(els, "text"))
    if (e->attrs.count("id") && e->attrs.at("id") == "caption") caption = e->text == "t = 0.0130 s";
  EXPECT_TRUE(caption) << svg;
  EXPECT_EQ(find(els, "line", "edges").size(), 2u);
  EXPECT_EQ(find(els, "line", "hull").size(), 1u);
  EXPECT_NE(find(els, "title")[0]->text.find("shaken &lt;box&gt;"), std::string::npos);
}

TEST(Snapshot, TimeCaptionTellsNeighboursApart) {
  EXPECT_EQ(time_caption(0.05, 0.05), "t = 0.050 s");
  EXPECT_EQ(time_caption(2, 0.25), "t = 2.00 s");
  EXPECT_EQ(time_caption(10, 5), "t = 10.0 s");
  for (double spacing : {0.3, 0.07, 1e-4, 2.5}) {
    EXPECT_NE(time_caption(spacing, spacing), time_caption(2 * spacing, spacing));
    EXPECT_NE(time_caption(7 * spacing, spacing), time_caption(8 * spacing, spacing));
  }
}

TEST(Snapshot, StreamPlotIsWellFormed) {
  FramesFile ff;
  ff.header = {"s & t", 1, 1, 2};
  ff.frames.push_back({0, {0, 1, 0, 1}, {{0.25, 0.25, 1, 0, 0, 0.01, 1, 0xc03030}, {0.75, 0.75, 0, -1, 0, 0.01, 1, 0}}});
  FieldOptions o;
  o.nx = o.ny = 2;
  o.min_samples = 1;
  const VelocityField v = average_velocity(ff, o);
  const std::string svg = render_streams_svg(v, &ff.frames.back(), "s & t");
  std::vector<Element> els;
  ASSERT_EQ(parse_xml(svg, els), "") << svg;
  const auto shafts = find(els, "line", "arrows");
  ASSERT_EQ(shafts.size(), 2u);
  // Cell (0, 0) moves right: its arrow's tip is right of its tail, at the same height.
  EXPECT_GT(num(*shafts[0], "x2"), num(*shafts[0], "x1"));
  EXPECT_DOUBLE_EQ(num(*shafts[0], "y2"), num(*shafts[0], "y1"));
  // Cell (1, 1) moves down (scene y up).
  EXPECT_LT(num(*shafts[1], "y2"), num(*shafts[1], "y1"));
  EXPECT_EQ(find(els, "polygon", "heads").size(), 2u);
  EXPECT_EQ(find(els, "circle", "discs").size(), 2u);
  // The legend names the scale and the rule.
  std::string legend;
  for (const Element* e : find(els, "text")) legend += e->text + "\n";
  EXPECT_NE(legend.find("= 1 m/s"), std::string::npos) << legend;
  EXPECT_NE(legend.find("&gt;= 1 samples"), std::string::npos) << legend;
  EXPECT_NE(legend.find("mass-weighted"), std::string::npos) << legend;
  // Without the last frame: no discs.
  els.clear();
  ASSERT_EQ(parse_xml(render_streams_svg(v, nullptr, "x"), els), "");
  EXPECT_EQ(find(els, "circle").size(), 0u);
}

// --- the rasterizer ---

std::uint32_t channel(std::uint32_t rgb, int k) { return (rgb >> (16 - 8 * k)) & 0xff; }

TEST(Raster, DiscRectangleLineAndTextCoverage) {
  Raster img(40, 30, 0xffffff);
  img.fill_disc(10, 10, 5, 0xc03030);
  EXPECT_EQ(img.pixel(10, 10), 0xc03030u);   // inside
  EXPECT_EQ(img.pixel(13, 9), 0xc03030u);    // its centre 3.54 from the disc's: covered
  EXPECT_NE(img.pixel(14, 9), 0xc03030u);    // 4.53: 0.97 covered, blended with white
  EXPECT_GT(channel(img.pixel(14, 9), 1), 0x30u);
  EXPECT_EQ(img.pixel(10, 17), 0xffffffu);   // outside
  // A pixel whose centre is on the rim is half covered.
  Raster half(20, 20, 0xffffff);
  half.fill_disc(5.5, 10.5, 5, 0x000000);  // pixel (10, 10) has its centre at distance 5
  EXPECT_NEAR(double(channel(half.pixel(10, 10), 0)), 127.5, 1.0);
  // A rectangle covering half of a pixel column blends it 50/50.
  Raster rect(10, 10, 0xffffff);
  rect.fill_rect(2, 2, 5.5, 6, 0x0000ff);
  EXPECT_EQ(rect.pixel(3, 3), 0x0000ffu);
  EXPECT_NEAR(double(channel(rect.pixel(5, 3), 0)), 127.5, 1.0);
  EXPECT_EQ(rect.pixel(6, 3), 0xffffffu);
  EXPECT_EQ(rect.pixel(3, 6), 0xffffffu);
  // A horizontal line two pixels wide on row boundaries: rows 4 and 5 full, 3 and 6 blank.
  Raster ln(20, 10, 0xffffff);
  ln.line(2, 5, 18, 5, 2, 0x000000);
  EXPECT_EQ(ln.pixel(10, 4), 0x000000u);
  EXPECT_EQ(ln.pixel(10, 5), 0x000000u);
  EXPECT_EQ(ln.pixel(10, 3), 0xffffffu);
  EXPECT_EQ(ln.pixel(10, 6), 0xffffffu);
  // Text: "1" has its vertical stroke in the middle column of the glyph.
  Raster tx(20, 10, 0xffffff);
  tx.text(1, 1, "1", 1, 0x000000);
  EXPECT_EQ(tx.pixel(1 + 2, 1 + 3), 0x000000u);
  EXPECT_EQ(tx.pixel(1 + 0, 1 + 3), 0xffffffu);
  EXPECT_EQ(Raster::text_width("t = 1", 2), 60);
  // Drawing off the image is clipped, not a crash.
  img.fill_disc(-100, 5, 3, 0);
  img.line(-5, -5, 100, 100, 1, 0);
  const std::string ppm = img.ppm();
  EXPECT_EQ(ppm.rfind("P6\n40 30\n255\n", 0), 0u);
  EXPECT_EQ(ppm.size(), std::string("P6\n40 30\n255\n").size() + 40 * 30 * 3);
}

TEST(Raster, FrameRasterMatchesTheSvgLayout) {
  const kinetic::EngineConfig c = shaken_box();
  const Frame f = three_disc_frame(c, 0.013);
  FrameStyle st;
  st.width = 2;
  st.height = 1;
  st.reach = wall_reach(c);
  st.caption = "t = 0.013 s";
  const Raster img = render_frame_raster(f, st, 400);
  EXPECT_EQ(img.width() % 2, 0u);
  EXPECT_EQ(img.height() % 2, 0u);
  EXPECT_GE(img.width(), 398u);
  // Each disc's centre pixel has its colour: the same map as the SVG (margin + reach,
  // caption band on top).
  const double L = 2, margin = 0.02 * L + st.reach, band = 0.06 * L;
  const double scale = 400 / std::max(st.width + 2 * margin, st.height + 2 * margin + band);
  for (const FrameDisc& d : f.discs) {
    const auto i = static_cast<std::uint32_t>((d.x + margin) * scale);
    const auto j = static_cast<std::uint32_t>((band + margin + st.height - d.y) * scale);
    EXPECT_EQ(img.pixel(i, j), d.colour) << d.x << "," << d.y;
  }
  // The displaced floor is dark, the box's own floor line (0.03 m higher) is not black.
  const WallPositions w = f.walls;
  const auto floor_row = static_cast<std::uint32_t>((band + margin + st.height - w.bottom) * scale);
  EXPECT_LT(channel(img.pixel(img.width() / 3, floor_row), 0), 100u);
}

// --- the writer ---

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("kinetri-snap-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}

void write_series(const SnapshotOptions& o, const kinetic::EngineConfig& c, SnapshotWriter& w) {
  w.open();
  for (std::uint32_t k = 0; k < o.count; ++k) w.write(three_disc_frame(c, w.time(k)), {{0, 1}}, {});
  w.finish();
}

TEST(SnapshotWriter, WritesTheSeriesAndSaysWhyTheAnimationWasSkipped) {
  kinetic::EngineConfig c = shaken_box();
  c.discs.resize(3);
  SnapshotOptions o;
  o.dir = temp_dir("series");
  o.count = 5;
  o.until = 0.2;
  o.ffmpeg = "kinetri-test-no-such-program";
  // A frame left by an earlier, longer run in the same directory.
  fs::create_directories(o.dir / "snapshots");
  std::ofstream(o.dir / "snapshots" / "frame-00009.svg") << "old";
  std::ofstream(o.dir / "animation.mp4") << "old";
  SnapshotWriter w(o, c, "series");
  EXPECT_EQ(w.time(0), 0.0);
  EXPECT_EQ(w.time(4), 0.2);
  EXPECT_DOUBLE_EQ(w.time(2), 0.1);
  write_series(o, c, w);
  EXPECT_EQ(w.written(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(fs::exists(o.dir / "snapshots" / ("frame-0000" + std::to_string(k) + ".svg")));
  EXPECT_FALSE(fs::exists(o.dir / "snapshots" / "frame-00009.svg"));
  EXPECT_FALSE(fs::exists(o.dir / "animation.mp4"));
  auto r = read_frames(o.dir / "frames.jsonl");
  ASSERT_TRUE(r.ok()) << r.error().format();
  ASSERT_EQ(r.value().frames.size(), 5u);
  EXPECT_EQ(r.value().header.scene, "series");
  EXPECT_EQ(r.value().frames[4].t, 0.2);
  EXPECT_EQ(r.value().frames[4].walls.bottom, wall_positions(c, 0.2).bottom);
  ASSERT_EQ(w.notes().size(), 2u);
  EXPECT_NE(w.notes()[0].find("wrote 5 of 5 snapshots"), std::string::npos) << w.notes()[0];
  EXPECT_NE(w.notes()[1].find("animation skipped: kinetri-test-no-such-program not found on PATH"), std::string::npos)
      << w.notes()[1];
  // A frame with a different number of discs is refused.
  SnapshotWriter w2(o, c, "series");
  w2.open();
  Frame f = three_disc_frame(c, 0);
  f.discs.pop_back();
  EXPECT_THROW(w2.write(f, {}, {}), SnapshotError);
  fs::remove_all(o.dir);
}

TEST(SnapshotWriter, UnwritableDirectoryIsAnError) {
  kinetic::EngineConfig c;
  SnapshotOptions o;
  o.dir = "/proc/kinetri-cannot-write-here";
  SnapshotWriter w(o, c, "x");
  try {
    w.open();
    FAIL() << "no error";
  } catch (const SnapshotError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/kinetri-cannot-write-here"), std::string::npos) << e.what();
  }
}

TEST(SnapshotWriter, AnimationWithFfmpeg) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not on PATH: the animation is optional";
  kinetic::EngineConfig c = shaken_box();
  c.discs.resize(3);
  SnapshotOptions o;
  o.dir = temp_dir("video");
  o.count = 7;
  o.until = 0.3;
  o.video_pixels = 200;
  SnapshotWriter w(o, c, "video");
  write_series(o, c, w);
  ASSERT_EQ(w.notes().size(), 2u);
  EXPECT_NE(w.notes()[1].find("animation.mp4 (7 frames at 25 fps)"), std::string::npos) << w.notes()[1];
  ASSERT_TRUE(fs::exists(o.dir / "animation.mp4"));
  EXPECT_FALSE(fs::exists(o.dir / "animation.mp4.tmp"));
  EXPECT_GT(fs::file_size(o.dir / "animation.mp4"), 100u);
  if (!find_on_path("ffprobe").empty()) {
    // Count the frames in the file itself.
    const fs::path count = o.dir / "count.txt";
    const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                            "-of csv=p=0 '" + (o.dir / "animation.mp4").string() + "' > '" + count.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(count);
    int frames = 0;
    in >> frames;
    EXPECT_EQ(frames, 7);
  }
  fs::remove_all(o.dir);
}

TEST(SnapshotWriter, FailingFfmpegIsReportedNotFatal) {
  kinetic::EngineConfig c;
  c.discs.resize(3);
  SnapshotOptions o;
  o.dir = temp_dir("badffmpeg");
  o.count = 3;
  o.until = 1;
  o.ffmpeg = "/bin/false";  // starts, reads nothing, exits 1
  SnapshotWriter w(o, c, "x");
  write_series(o, c, w);
  EXPECT_EQ(w.written(), 3u);
  bool failed = false;
  for (const std::string& n : w.notes()) failed |= n.find("animation failed") != std::string::npos;
  EXPECT_TRUE(failed);
  EXPECT_FALSE(fs::exists(o.dir / "animation.mp4"));
  EXPECT_FALSE(fs::exists(o.dir / "animation.mp4.tmp"));
  fs::remove_all(o.dir);
}

}  // namespace
}  // namespace kinetri::io
