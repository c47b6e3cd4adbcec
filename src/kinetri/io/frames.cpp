#include "kinetri/io/frames.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

namespace kinetri::io {
namespace {

using json = nlohmann::json;
using scene::SceneError;

const char* const kFields[] = {"x", "y", "vx", "vy", "w", "r", "m", "colour"};
constexpr std::size_t kNumberFields = 7;  // every field but the colour

// Shortest decimal that reads back to the same double (a frames file round-trips);
// JSON has no NaN or infinity, so those become null, which the reader refuses.
void put(std::string& s, double v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  if (v == 0 && std::signbit(v)) {  // "-0" would read back as the integer 0
    s += "-0.0";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void put_colour(std::string& s, std::uint32_t rgb) {
  static const char* hex = "0123456789abcdef";
  s += "\"#";
  for (int shift = 20; shift >= 0; shift -= 4) s += hex[(rgb >> shift) & 0xf];
  s += '"';
}

std::optional<std::uint32_t> parse_colour(const json& j) {
  if (!j.is_string()) return std::nullopt;
  const std::string& c = j.get_ref<const std::string&>();
  if (c.size() != 7 || c[0] != '#') return std::nullopt;
  std::uint32_t v = 0;
  const auto r = std::from_chars(c.data() + 1, c.data() + 7, v, 16);
  if (r.ec != std::errc() || r.ptr != c.data() + 7) return std::nullopt;
  return v;
}

std::optional<double> finite_number(const json& j) {
  if (!j.is_number()) return std::nullopt;
  const double v = j.get<double>();
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

std::string line_path(std::size_t line, const std::string& inside = "") {
  return "line " + std::to_string(line) + (inside.empty() ? "" : ": " + inside);
}

// The JSON of one line, or an error naming the line.
std::optional<json> parse_line(const std::string& name, std::size_t line, const std::string& text, SceneError& err) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    std::string what = e.what();
    if (auto p = what.find(": "); p != std::string::npos) what = what.substr(p + 2);
    err = SceneError{name, line_path(line), "invalid JSON: " + what};
    return std::nullopt;
  }
}

std::optional<FramesHeader> parse_header(const std::string& name, const json& j, SceneError& err) {
  auto fail = [&](const std::string& path, const std::string& msg) {
    err = SceneError{name, line_path(1, path), msg};
    return std::nullopt;
  };
  if (!j.is_object()) return fail("", "the header must be a JSON object (is this a kinetri frames file?)");
  if (!j.contains("kinetri_frames")) return fail("", "missing 'kinetri_frames' (not a kinetri frames file)");
  if (j["kinetri_frames"] != kFramesVersion)
    return fail("kinetri_frames", "unsupported version " + j["kinetri_frames"].dump() + " (this build reads " +
                                      std::to_string(kFramesVersion) + ")");
  FramesHeader h;
  if (!j.contains("scene") || !j["scene"].is_string()) return fail("scene", "missing or not a string");
  h.scene = j["scene"].get<std::string>();
  if (!j.contains("box") || !j["box"].is_object()) return fail("box", "missing or not an object");
  const auto w = j["box"].contains("width") ? finite_number(j["box"]["width"]) : std::nullopt;
  const auto hh = j["box"].contains("height") ? finite_number(j["box"]["height"]) : std::nullopt;
  if (!w || !(*w > 0)) return fail("box.width", "must be a positive finite number");
  if (!hh || !(*hh > 0)) return fail("box.height", "must be a positive finite number");
  h.width = *w;
  h.height = *hh;
  if (!j.contains("discs") || !j["discs"].is_number_unsigned()) return fail("discs", "missing or not a count");
  h.discs = j["discs"].get<std::uint64_t>();
  json fields = json::array();
  for (const char* f : kFields) fields.push_back(f);
  if (!j.contains("fields") || j["fields"] != fields)
    return fail("fields", "must be " + fields.dump() + " (the order of each disc's values)");
  return h;
}

std::optional<Frame> parse_frame(const std::string& name, std::size_t line, const json& j, const FramesHeader& h,
                                 SceneError& err) {
  auto fail = [&](const std::string& path, const std::string& msg) {
    err = SceneError{name, line_path(line, path), msg};
    return std::nullopt;
  };
  if (!j.is_object()) return fail("", "a frame must be a JSON object");
  Frame f;
  const auto t = j.contains("t") ? finite_number(j["t"]) : std::nullopt;
  if (!t) return fail("t", "missing or not a finite number");
  f.t = *t;
  if (!j.contains("walls") || !j["walls"].is_array() || j["walls"].size() != 4)
    return fail("walls", "must be [left, right, bottom, top]");
  double wall[4];
  for (std::size_t k = 0; k < 4; ++k) {
    const auto v = finite_number(j["walls"][k]);
    if (!v) return fail("walls[" + std::to_string(k) + "]", "not a finite number");
    wall[k] = *v;
  }
  f.walls = {wall[0], wall[1], wall[2], wall[3]};
  if (!j.contains("discs") || !j["discs"].is_array()) return fail("discs", "missing or not an array");
  const json& discs = j["discs"];
  if (discs.size() != h.discs)
    return fail("discs", "has " + std::to_string(discs.size()) + " discs, the header says " + std::to_string(h.discs));
  f.discs.reserve(discs.size());
  for (std::size_t i = 0; i < discs.size(); ++i) {
    const json& d = discs[i];
    const std::string at = "discs[" + std::to_string(i) + "]";
    if (!d.is_array() || d.size() != std::size(kFields))
      return fail(at, "must be [x, y, vx, vy, w, r, m, colour]");
    double v[kNumberFields];
    for (std::size_t k = 0; k < kNumberFields; ++k) {
      const auto x = finite_number(d[k]);
      if (!x) return fail(at + "[" + std::to_string(k) + "]", std::string(kFields[k]) + " is not a finite number");
      v[k] = *x;
    }
    const auto colour = parse_colour(d[kNumberFields]);
    if (!colour) return fail(at + "[7]", "colour must be a string \"#rrggbb\"");
    f.discs.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], *colour});
  }
  return f;
}

}  // namespace

std::string header_record(const FramesHeader& h) {
  std::string s = "{\"kinetri_frames\":" + std::to_string(kFramesVersion) + ",\"scene\":" + json(h.scene).dump() +
                  ",\"box\":{\"width\":";
  put(s, h.width);
  s += ",\"height\":";
  put(s, h.height);
  s += "},\"discs\":" + std::to_string(h.discs) + ",\"fields\":[";
  for (std::size_t k = 0; k < std::size(kFields); ++k) s += std::string(k ? "," : "") + "\"" + kFields[k] + "\"";
  s += "]}\n";
  return s;
}

std::string frame_record(const Frame& f) {
  std::string s;
  s.reserve(64 + 140 * f.discs.size());
  s += "{\"t\":";
  put(s, f.t);
  s += ",\"walls\":[";
  put(s, f.walls.left);
  s += ',';
  put(s, f.walls.right);
  s += ',';
  put(s, f.walls.bottom);
  s += ',';
  put(s, f.walls.top);
  s += "],\"discs\":[";
  for (std::size_t i = 0; i < f.discs.size(); ++i) {
    const FrameDisc& d = f.discs[i];
    s += i ? ",[" : "[";
    for (double v : {d.x, d.y, d.vx, d.vy, d.w, d.r, d.m}) {
      put(s, v);
      s += ',';
    }
    put_colour(s, d.colour);
    s += ']';
  }
  s += "]}\n";
  return s;
}

FramesWriter::~FramesWriter() {
  if (f_) std::fclose(f_);
}

std::string FramesWriter::open(const std::filesystem::path& file, const FramesHeader& header) {
  if (f_) std::fclose(f_);
  name_ = file.string();
  f_ = std::fopen(name_.c_str(), "wb");
  if (!f_) return "cannot create " + name_;
  const std::string h = header_record(header);
  if (std::fwrite(h.data(), 1, h.size(), f_) != h.size() || std::fflush(f_) != 0) return "cannot write " + name_;
  return "";
}

std::string FramesWriter::append(const Frame& frame) {
  if (!f_) return "frames file not open";
  const std::string r = frame_record(frame);
  // One flush per record: what a killed run leaves ends at a record or inside the last one.
  if (std::fwrite(r.data(), 1, r.size(), f_) != r.size() || std::fflush(f_) != 0) return "cannot write " + name_;
  return "";
}

std::string FramesWriter::close() {
  if (!f_) return "";
  const int rc = std::fclose(f_);
  f_ = nullptr;
  return rc == 0 ? "" : "cannot close " + name_;
}

scene::Result<FramesFile> read_frames(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return SceneError{name, "", "no such file"};
  if (std::filesystem::is_directory(file, ec)) return SceneError{name, "", "is a directory, not a frames file"};
  std::ifstream in(file, std::ios::binary);
  if (!in) return SceneError{name, "", "cannot open for reading"};
  FramesFile out;
  SceneError err;
  std::string text;
  std::size_t line = 0;
  bool have_header = false;
  while (std::getline(in, text)) {
    ++line;
    // getline stops at end of file without a '\n' only on an unterminated last line:
    // a record cut short by a killed writer. Drop it and say so.
    if (in.eof()) {
      out.warning = "ignored an incomplete last record (line " + std::to_string(line) + ", " +
                    std::to_string(text.size()) + " bytes without its line end: the writer was stopped mid-record)";
      break;
    }
    const auto j = parse_line(name, line, text, err);
    if (!j) return err;
    if (!have_header) {
      const auto h = parse_header(name, *j, err);
      if (!h) return err;
      out.header = *h;
      have_header = true;
      continue;
    }
    auto f = parse_frame(name, line, *j, out.header, err);
    if (!f) return err;
    if (!out.frames.empty() && f->t < out.frames.back().t)
      return SceneError{name, line_path(line, "t"),
                        "time goes backwards (" + json(f->t).dump() + " after " + json(out.frames.back().t).dump() + ")"};
    out.frames.push_back(std::move(*f));
  }
  if (in.bad()) return SceneError{name, "", "read error"};
  if (!have_header)
    return SceneError{name, "", line == 0 ? "empty file (no header record)" : "no complete header record"};
  return out;
}

// --- the velocity field ---

VelocityField average_velocity(const FramesFile& file, const FieldOptions& o) {
  VelocityField v;
  v.options = o;
  v.width = file.header.width;
  v.height = file.header.height;
  v.cells.assign(std::size_t(o.nx) * o.ny, {});
  std::vector<double> px(v.cells.size(), 0), py(v.cells.size(), 0);  // weighted momentum sums
  for (const Frame& f : file.frames) {
    if (!(f.t >= o.from)) continue;
    if (v.frames == 0) v.t_first = f.t;
    v.t_last = f.t;
    ++v.frames;
    for (const FrameDisc& d : f.discs) {
      const auto cell = [](double x, double size, std::uint32_t n) {
        const double k = std::floor(x / size * n);
        return static_cast<std::uint32_t>(std::clamp(k, 0.0, double(n - 1)));
      };
      const std::size_t c = std::size_t(cell(d.y, v.height, o.ny)) * o.nx + cell(d.x, v.width, o.nx);
      const double w = o.weight == Weight::mass ? d.m : 1.0;
      ++v.cells[c].samples;
      v.cells[c].weight += w;
      px[c] += w * d.vx;
      py[c] += w * d.vy;
      ++v.samples;
    }
  }
  for (std::size_t c = 0; c < v.cells.size(); ++c) {
    FieldCell& cell = v.cells[c];
    cell.filled = cell.samples >= std::max<std::uint64_t>(1, o.min_samples) && cell.weight > 0;
    if (!cell.filled) continue;
    cell.vx = px[c] / cell.weight;
    cell.vy = py[c] / cell.weight;
    ++v.filled;
    const double speed = std::hypot(cell.vx, cell.vy);
    if (speed > v.max_speed) {
      v.max_speed = speed;
      v.max_i = static_cast<std::uint32_t>(c % o.nx);
      v.max_j = static_cast<std::uint32_t>(c / o.nx);
    }
  }
  return v;
}

namespace {

void num(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  s += buf;
}

// The largest 1, 2 or 5 times a power of ten that is <= v (v > 0): the legend's speed.
double nice_below(double v) {
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}

// An arrow from (x0, y0) to (x1, y1): a shaft and a triangular head, in the current frame.
void arrow(std::string& shafts, std::string& heads, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (!(len > 0)) return;
  const double ux = dx / len, uy = dy / len, h = 0.35 * len, hw = 0.22 * len;
  const double bx = x1 - h * ux, by = y1 - h * uy;  // where the head starts
  shafts += "<line x1=\"";
  num(shafts, x0);
  shafts += "\" y1=\"";
  num(shafts, y0);
  shafts += "\" x2=\"";
  num(shafts, x1);
  shafts += "\" y2=\"";
  num(shafts, y1);
  shafts += "\"/>\n";
  heads += "<polygon points=\"";
  for (const auto& [px, py] : {std::pair{x1, y1}, std::pair{bx - hw * uy, by + hw * ux}, std::pair{bx + hw * uy, by - hw * ux}}) {
    num(heads, px);
    heads += ",";
    num(heads, py);
    heads += " ";
  }
  heads.back() = '"';
  heads += "/>\n";
}

}  // namespace

std::string render_streams_svg(const VelocityField& v, const Frame* last, const std::string& title) {
  const double W = v.width, H = v.height, L = std::max(W, H);
  const double margin = 0.02 * L, top = 0.06 * L, bottom = 0.15 * L, font = 0.028 * L;
  const double vw = W + 2 * margin, vh = H + 2 * margin + top + bottom, vl = std::max(vw, vh);
  const double cw = v.cell_width(), ch = v.cell_height(), cmin = std::min(cw, ch);
  // The fastest cell's arrow spans 0.9 of a cell, so neighbouring arrows never touch.
  const double scale = v.max_speed > 0 ? 0.9 * cmin / v.max_speed : 0;  // metres of arrow per m/s
  std::string s;
  s += svg_open(std::round(800 * vw / vl), std::round(800 * vh / vl), -margin, -margin - top, vw, vh, title);
  s += svg_text(0, -margin - 0.3 * top, 0.6 * top, title, "id=\"title\"");
  // Scene coordinates, y up, as in the snapshots.
  s += "<g transform=\"matrix(1 0 0 -1 0 ";
  num(s, H);
  s += ")\">\n";
  if (last) {
    s += "<g id=\"discs\" stroke=\"none\" opacity=\"0.22\">\n";
    for (const FrameDisc& d : last->discs) s += svg_circle(d.x, d.y, d.r, d.colour);
    s += "</g>\n";
  }
  s += "<g id=\"grid\" stroke=\"#c8c8c8\" stroke-width=\"";
  num(s, L / 1600);
  s += "\">\n";
  for (std::uint32_t i = 1; i < v.options.nx; ++i) {
    s += "<line x1=\"";
    num(s, i * cw);
    s += "\" y1=\"0\" x2=\"";
    num(s, i * cw);
    s += "\" y2=\"";
    num(s, H);
    s += "\"/>\n";
  }
  for (std::uint32_t j = 1; j < v.options.ny; ++j) {
    s += "<line x1=\"0\" y1=\"";
    num(s, j * ch);
    s += "\" x2=\"";
    num(s, W);
    s += "\" y2=\"";
    num(s, j * ch);
    s += "\"/>\n";
  }
  s += "</g>\n";
  std::string shafts, heads;
  for (std::uint32_t j = 0; j < v.options.ny; ++j)
    for (std::uint32_t i = 0; i < v.options.nx; ++i) {
      const FieldCell& c = v.at(i, j);
      if (!c.filled) continue;
      const double x = (i + 0.5) * cw, y = (j + 0.5) * ch;
      const double ax = 0.5 * scale * c.vx, ay = 0.5 * scale * c.vy;
      arrow(shafts, heads, x - ax, y - ay, x + ax, y + ay);
    }
  s += "<g id=\"arrows\" stroke=\"#10306a\" stroke-linecap=\"round\" stroke-width=\"";
  num(s, 0.05 * cmin);
  s += "\">\n" + shafts + "</g>\n<g id=\"heads\" fill=\"#10306a\" stroke=\"none\">\n" + heads + "</g>\n";
  s += "<rect id=\"box\" x=\"0\" y=\"0\" width=\"";
  num(s, W);
  s += "\" height=\"";
  num(s, H);
  s += "\" fill=\"none\" stroke=\"black\" stroke-width=\"";
  num(s, L / 400);
  s += "\"/>\n</g>\n";
  // The legend under the box (SVG y grows downwards here): a reference arrow and the
  // averaging rule.
  const double y1 = H + margin + 0.3 * bottom, y2 = H + margin + 0.6 * bottom, y3 = H + margin + 0.85 * bottom;
  std::string legend;
  if (v.max_speed > 0) {
    const double ref = nice_below(v.max_speed), len = ref * scale;
    std::string sh, hd;
    arrow(sh, hd, 0, y1 - 0.3 * font, len, y1 - 0.3 * font);
    s += "<g id=\"legend-arrow\" stroke=\"#10306a\" stroke-linecap=\"round\" stroke-width=\"";
    num(s, 0.05 * cmin);
    s += "\">\n" + sh + "</g>\n<g fill=\"#10306a\" stroke=\"none\">\n" + hd + "</g>\n";
    legend = std::string("= ");
    num(legend, ref);
    legend += " m/s (max mean speed ";
    num(legend, v.max_speed);
    legend += " m/s)";
    s += svg_text(len + 0.5 * font, y1, font, legend, "id=\"legend-scale\"");
  } else {
    s += svg_text(0, y1, font,
                  v.filled ? "no motion: every filled cell has mean velocity 0" : "no arrows: no cell has enough samples",
                  "id=\"legend-scale\"");
  }
  const std::string rule = std::string(v.options.weight == Weight::mass ? "mass" : "count") +
                           "-weighted mean velocity per cell; drawn: the " + std::to_string(v.filled) + " of " +
                           std::to_string(v.cells.size()) + " cells with >= " + std::to_string(v.options.min_samples) +
                           " samples";
  std::string span = std::to_string(v.frames) + " frames from t = ";
  num(span, v.t_first);
  span += " to ";
  num(span, v.t_last);
  span += " s; a sample is one disc centre in one frame";
  s += svg_text(0, y2, 0.8 * font, rule, "id=\"legend-rule\"");
  s += svg_text(0, y3, 0.8 * font, span, "id=\"legend-span\"") + "</svg>\n";
  return s;
}

}  // namespace kinetri::io
