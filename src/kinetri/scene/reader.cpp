#include "kinetri/scene/reader.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinetri/number/types.hpp"
#include "kinetri/scene/exact_checks.hpp"
#include "kinetri/scene/generators.hpp"
#include "kinetri/scene/json_text.hpp"
#include "kinetri/scene/portable_random.hpp"

namespace kinetri::scene {

std::string origin_path(const DiscOrigin& o) {
  if (o.generator < 0) return "discs[" + std::to_string(o.index) + "]";
  return "generators[" + std::to_string(o.generator) + "][" + std::to_string(o.index) + "]";
}

std::string colour_hex(std::uint32_t rgb) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%06x", rgb & 0xffffffu);
  return buf;
}

namespace {

using nlohmann::json;

using json_text::edit_distance;
using json_text::line_col;
using json_text::printable;
using json_text::show;
using json_text::type_name;

std::string num(double v) { return json_text::shortest(v); }

std::string plural(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

struct Named {
  const char* name;
  std::uint32_t rgb;
};
constexpr Named kColours[] = {
    {"black", 0x000000}, {"white", 0xffffff}, {"grey", 0x808080}, {"gray", 0x808080},
    {"red", 0xc03030},   {"green", 0x30a040}, {"blue", 0x3060c0}, {"yellow", 0xe0c020},
    {"orange", 0xe08020}, {"purple", 0x8040a0}, {"brown", 0x8b5a2b}, {"cyan", 0x20a0c0},
};

// One reader per file: the first error is kept and every check after it is a no-op, so
// parsing code reads straight through without nested error plumbing.
class Reader {
 public:
  Reader(std::string file, std::optional<std::uint64_t> seed_override, std::uint64_t max_discs)
      : file_(std::move(file)), seed_override_(seed_override), max_discs_(max_discs) {}

  bool failed() const { return err_.has_value(); }
  std::string disc_limit() const { return max_discs_ == kMaxDiscs ? "10 million" : std::to_string(max_discs_); }
  SceneError error() const { return *err_; }

  bool fail(const std::string& path, const std::string& msg) {
    if (!err_) err_ = SceneError{file_, path, msg};
    return false;
  }

  bool check_keys(const json& obj, const std::string& path, std::initializer_list<const char*> keys) {
    // Not a structured binding: clang < 16 cannot capture one in the lambda below.
    for (const auto& item : obj.items()) {
      const std::string& k = item.key();
      if (std::find_if(keys.begin(), keys.end(), [&](const char* s) { return k == s; }) != keys.end())
        continue;
      std::string best;
      std::size_t best_d = 3;
      for (const char* s : keys) {
        const std::size_t d = edit_distance(k, s);
        if (d < best_d) best_d = d, best = s;
      }
      std::string msg = "unknown key '" + printable(k) + "'";
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      else {
        msg += "; known keys:";
        for (const char* s : keys) msg += std::string(" ") + s;
      }
      return fail(join(path, printable(k)), msg);
    }
    return true;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  bool is_object(const json& j, const std::string& path) {
    if (j.is_object()) return true;
    return fail(path, std::string("must be an object (got ") + type_name(j) + ")");
  }

  /// A finite real. Integers must be exactly representable as doubles.
  std::optional<double> real(const json& j, const std::string& path) {
    if (failed()) return std::nullopt;
    if (j.is_number_float()) {
      const double v = j.get<double>();
      if (!std::isfinite(v)) {
        fail(path, "must be a finite number (got " + num(v) + "; the literal overflows a double)");
        return std::nullopt;
      }
      return v;
    }
    if (j.is_number_integer() && !j.is_number_unsigned()) {
      const auto i = j.get<std::int64_t>();
      const double d = static_cast<double>(i);
      if (d >= 0x1p63 || static_cast<std::int64_t>(d) != i) {
        fail(path, "integer " + std::to_string(i) + " is not exactly representable as a double");
        return std::nullopt;
      }
      return d;
    }
    if (j.is_number_unsigned()) {
      const auto u = j.get<std::uint64_t>();
      const double d = static_cast<double>(u);
      if (d >= 0x1p64 || static_cast<std::uint64_t>(d) != u) {
        fail(path, "integer " + std::to_string(u) + " is not exactly representable as a double");
        return std::nullopt;
      }
      return d;
    }
    if (j.is_string()) {
      // JSON has no NaN or infinity; some writers emit them as strings.
      std::string t = j.get<std::string>();
      std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
      if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.erase(0, 1);
      if (t == "nan" || t == "inf" || t == "infinity") {
        fail(path, "must be a finite number (got the string " + show(j) + "; JSON has no NaN or infinity)");
        return std::nullopt;
      }
    }
    fail(path, std::string("must be a number (got ") + type_name(j) + ")");
    return std::nullopt;
  }

  /// A finite real in [lo, hi].
  std::optional<double> in_range(const json& j, const std::string& path, const char* what, double lo, double hi) {
    auto v = real(j, path);
    if (v && !(*v >= lo && *v <= hi)) {
      fail(path, std::string(what) + " must be in [" + num(lo) + ", " + num(hi) + "] (got " + num(*v) + ")");
      return std::nullopt;
    }
    return v;
  }

  /// A finite real >= 0.
  std::optional<double> non_negative(const json& j, const std::string& path, const char* what) {
    auto v = real(j, path);
    if (v && !(*v >= 0)) {
      fail(path, std::string(what) + " must be >= 0 (got " + num(*v) + ")");
      return std::nullopt;
    }
    return v;
  }

  std::optional<double> positive(const json& j, const std::string& path, const char* what) {
    auto v = real(j, path);
    if (v && !(*v > 0)) {
      fail(path, std::string(what) + " must be positive and finite (got " + num(*v) + ")");
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::uint64_t> uint(const json& j, const std::string& path, std::uint64_t lo,
                                    std::uint64_t hi) {
    if (failed()) return std::nullopt;
    std::optional<std::uint64_t> v;
    if (j.is_number_unsigned()) v = j.get<std::uint64_t>();
    else if (j.is_number_integer()) {
      fail(path, "must be a non-negative integer (got " + show(j) + ")");
      return std::nullopt;
    } else {
      fail(path, std::string("must be an integer (got ") + type_name(j) +
                     (j.is_number_float() ? " " + show(j) : std::string()) + ")");
      return std::nullopt;
    }
    if (*v < lo || *v > hi) {
      fail(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " +
                     std::to_string(*v) + ")");
      return std::nullopt;
    }
    return v;
  }

  std::optional<std::string> string(const json& j, const std::string& path) {
    if (failed()) return std::nullopt;
    if (!j.is_string()) {
      fail(path, std::string("must be a string (got ") + type_name(j) + ")");
      return std::nullopt;
    }
    return j.get<std::string>();
  }

  /// An array of exactly n finite numbers.
  std::optional<std::vector<double>> reals(const json& j, const std::string& path, std::size_t n) {
    if (failed()) return std::nullopt;
    if (!j.is_array() || j.size() != n) {
      fail(path, "must be an array of " + std::to_string(n) + " numbers (got " +
                     (j.is_array() ? plural(j.size(), "element") : std::string(type_name(j))) + ")");
      return std::nullopt;
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      auto v = real(j[i], path + "[" + std::to_string(i) + "]");
      if (!v) return std::nullopt;
      out.push_back(*v);
    }
    return out;
  }

  std::optional<std::uint32_t> colour(const json& j, const std::string& path) {
    auto s = string(j, path);
    if (!s) return std::nullopt;
    if (s->size() == 7 && (*s)[0] == '#' &&
        std::all_of(s->begin() + 1, s->end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); }))
      return static_cast<std::uint32_t>(std::stoul(s->substr(1), nullptr, 16));
    for (const auto& c : kColours)
      if (*s == c.name) return c.rgb;
    std::string names;
    for (const auto& c : kColours) names += std::string(names.empty() ? "" : ", ") + c.name;
    fail(path, "colour must be #rrggbb or one of " + names + " (got " + show(j) + ")");
    return std::nullopt;
  }

  /// A radius: a positive number, or [rmin, rmax] with 0 < rmin <= rmax.
  bool radius_range(const json& j, const std::string& path, double& lo, double& hi) {
    if (j.is_array()) {
      auto v = reals(j, path, 2);
      if (!v) return false;
      if (!((*v)[0] > 0) || !((*v)[1] >= (*v)[0]))
        return fail(path, "radius range must satisfy 0 < rmin <= rmax (got [" + num((*v)[0]) + ", " +
                              num((*v)[1]) + "])");
      lo = (*v)[0];
      hi = (*v)[1];
      return true;
    }
    auto v = positive(j, path, "radius");
    if (!v) return false;
    lo = hi = *v;
    return true;
  }

  /// A reference to a material by name.
  std::optional<std::uint32_t> material_ref(const json& j, const std::string& path) {
    auto n = string(j, path);
    if (!n) return std::nullopt;
    if (auto i = scene_->material_index(*n)) return i;
    std::string best, names;
    std::size_t best_d = 3;
    for (const SceneMaterial& m : scene_->materials) {
      const std::size_t d = edit_distance(*n, m.name);
      if (d < best_d) best_d = d, best = m.name;
      names += (names.empty() ? "" : ", ") + m.name;
    }
    fail(path, "unknown material '" + printable(*n) + "'" +
                   (best.empty() ? "; materials: " + names + " (declare others in \"materials\")"
                                 : " (did you mean '" + best + "'?)"));
    return std::nullopt;
  }

  /// material, density | mass, colour | layers, v, speed, w (shared by discs and
  /// generators; the callers' key lists decide which of them may appear). A material gives
  /// the density and colour of discs that do not give their own.
  bool style(const json& obj, const std::string& path, DiscStyle& s, bool allow_speed) {
    if (obj.contains("material")) {
      auto m = material_ref(obj["material"], join(path, "material"));
      if (!m) return false;
      s.material = *m;
    }
    const SceneMaterial& mat = scene_->materials[s.material];
    s.density = mat.density;
    if (mat.colour) s.colour = *mat.colour;
    if (obj.contains("layers")) {
      const std::string lp = join(path, "layers");
      if (obj.contains("colour")) return fail(lp, "give colour or layers, not both");
      const json& L = obj["layers"];
      if (!is_object(L, lp) || !check_keys(L, lp, {"bands", "colours"})) return false;
      if (!L.contains("bands")) return fail(join(lp, "bands"), "missing required field (the number of bands)");
      if (!L.contains("colours"))
        return fail(join(lp, "colours"), "missing required field (colours, used in turn from the bottom band up)");
      auto b = uint(L["bands"], join(lp, "bands"), 1, 1'000'000);
      if (!b) return false;
      const json& cs = L["colours"];
      if (!cs.is_array() || cs.empty())
        return fail(join(lp, "colours"), std::string("must be a non-empty array of colours (got ") +
                                             (cs.is_array() ? "an empty array" : type_name(cs)) + ")");
      s.layers.bands = static_cast<std::uint32_t>(*b);
      for (std::size_t i = 0; i < cs.size(); ++i) {
        auto c = colour(cs[i], join(lp, "colours") + "[" + std::to_string(i) + "]");
        if (!c) return false;
        s.layers.colours.push_back(*c);
      }
    }
    if (obj.contains("density") && obj.contains("mass"))
      return fail(join(path, "mass"), "give density or mass, not both");
    if (obj.contains("density")) {
      auto v = positive(obj["density"], join(path, "density"), "density");
      if (!v) return false;
      s.density = *v;
    }
    if (obj.contains("mass")) {
      auto v = positive(obj["mass"], join(path, "mass"), "mass");
      if (!v) return false;
      s.mass = *v;
    }
    if (obj.contains("colour")) {
      auto c = colour(obj["colour"], join(path, "colour"));
      if (!c) return false;
      s.colour = *c;
    }
    if (obj.contains("v")) {
      auto v = reals(obj["v"], join(path, "v"), 2);
      if (!v) return false;
      s.vx = (*v)[0];
      s.vy = (*v)[1];
    }
    if (obj.contains("w")) {
      auto v = real(obj["w"], join(path, "w"));
      if (!v) return false;
      s.w = *v;
    }
    if (allow_speed && obj.contains("speed")) {
      if (obj.contains("v")) return fail(join(path, "speed"), "give v or speed, not both");
      auto v = real(obj["speed"], join(path, "speed"));
      if (!v) return false;
      if (*v < 0) return fail(join(path, "speed"), "speed must be >= 0 (got " + num(*v) + ")");
      s.speed = *v;
    }
    return true;
  }

  bool disc(const json& j, const std::string& path, SceneDisc& d) {
    if (!is_object(j, path)) return false;
    if (!check_keys(j, path, {"x", "y", "r", "material", "density", "mass", "colour", "v", "w"})) return false;
    for (const char* k : {"x", "y", "r"})
      if (!j.contains(k)) return fail(join(path, k), "missing required field");
    auto x = real(j["x"], join(path, "x"));
    auto y = real(j["y"], join(path, "y"));
    auto r = positive(j["r"], join(path, "r"), "radius");
    DiscStyle s;
    if (!x || !y || !r || !style(j, path, s, false)) return false;
    d.x = *x;
    d.y = *y;
    d.r = *r;
    d.mass = s.mass > 0 ? s.mass : s.density * std::numbers::pi * *r * *r;
    if (!(d.mass > 0) || !std::isfinite(d.mass))
      return fail(join(path, "density"), "mass density * pi * r^2 = " + num(d.mass) + " is not positive and finite");
    d.colour = s.colour;
    d.material = s.material;
    d.vx = s.vx;
    d.vy = s.vy;
    d.w = s.w;
    return true;
  }

  std::uint64_t seed_of(const json& g, const std::string& path, std::uint64_t scene_seed, std::size_t index) {
    if (g.contains("seed")) {
      auto v = uint(g["seed"], join(path, "seed"), 0, UINT64_MAX);
      if (seed_override_) return mix_seed(*seed_override_, index);  // --seed replaces the file's seeds
      return v ? *v : 0;
    }
    return mix_seed(scene_seed, index);  // distinct streams for generators without seeds
  }

  std::optional<Generator> generator(const json& g, const std::string& path, const Scene& sc, std::size_t index) {
    if (!is_object(g, path)) return std::nullopt;
    if (!g.contains("type")) {
      fail(join(path, "type"), "missing required field (random, poured, grid, ring or gas)");
      return std::nullopt;
    }
    auto type = string(g["type"], join(path, "type"));
    if (!type) return std::nullopt;
    auto need = [&](const char* k) {
      if (g.contains(k)) return true;
      return fail(join(path, k), std::string("missing required field for a ") + *type + " generator");
    };
    const std::uint64_t seed = seed_of(g, path, sc.seed, index);
    if (*type == "random" || *type == "poured") {
      const bool poured = *type == "poured";
      for (const char* k : {"v", "speed"})
        if (poured && g.contains(k)) {
          fail(join(path, k), "poured discs start at rest (they are dropped); use a random generator to give "
                              "discs a velocity");
          return std::nullopt;
        }
      if ((poured ? !check_keys(g, path, {"type", "count", "radius", "region", "seed", "material", "density",
                                          "mass", "colour", "layers", "w", "max_attempts"})
                  : !check_keys(g, path, {"type", "count", "radius", "region", "seed", "material", "density",
                                          "mass", "colour", "layers", "v", "speed", "w", "max_attempts"})) ||
          !need("count") || !need("radius"))
        return std::nullopt;
      RandomGen r;
      auto c = uint(g["count"], join(path, "count"), 0, max_discs_);
      if (!c) return std::nullopt;
      r.count = *c;
      if (!radius_range(g["radius"], join(path, "radius"), r.rmin, r.rmax)) return std::nullopt;
      const BoxAtZero box = sc.box_at_zero();
      r.x0 = box.x0, r.y0 = box.y0, r.x1 = box.x1, r.y1 = box.y1;
      if (g.contains("region")) {
        auto v = reals(g["region"], join(path, "region"), 4);
        if (!v) return std::nullopt;
        if (!((*v)[0] < (*v)[2] && (*v)[1] < (*v)[3])) {
          fail(join(path, "region"), "region [x0, y0, x1, y1] needs x0 < x1 and y0 < y1");
          return std::nullopt;
        }
        r.x0 = (*v)[0], r.y0 = (*v)[1], r.x1 = (*v)[2], r.y1 = (*v)[3];
      }
      r.max_attempts = std::max<std::uint64_t>(10000, 100 * r.count);
      if (g.contains("max_attempts")) {
        auto m = uint(g["max_attempts"], join(path, "max_attempts"), 1, std::uint64_t{1} << 40);
        if (!m) return std::nullopt;
        r.max_attempts = *m;
      }
      r.seed = seed;
      if (!style(g, path, r.style, !poured)) return std::nullopt;
      return r;
    }
    if (*type == "grid") {
      if (!check_keys(g, path, {"type", "rows", "cols", "origin", "spacing", "radius", "seed", "material",
                                "density", "mass", "colour", "layers", "v", "speed", "w"}) ||
          !need("rows") || !need("cols") || !need("origin") || !need("spacing") || !need("radius"))
        return std::nullopt;
      GridGen r;
      auto rows = uint(g["rows"], join(path, "rows"), 1, max_discs_);
      auto cols = uint(g["cols"], join(path, "cols"), 1, max_discs_);
      auto o = reals(g["origin"], join(path, "origin"), 2);
      if (!rows || !cols || !o) return std::nullopt;
      r.rows = *rows, r.cols = *cols, r.ox = (*o)[0], r.oy = (*o)[1];
      if (g["spacing"].is_array()) {
        auto s = reals(g["spacing"], join(path, "spacing"), 2);
        if (!s) return std::nullopt;
        r.dx = (*s)[0], r.dy = (*s)[1];
      } else {
        auto s = real(g["spacing"], join(path, "spacing"));
        if (!s) return std::nullopt;
        r.dx = r.dy = *s;
      }
      if (!(r.dx > 0 && r.dy > 0)) {
        fail(join(path, "spacing"), "spacing must be positive (got " + num(r.dx) + ", " + num(r.dy) + ")");
        return std::nullopt;
      }
      if (!radius_range(g["radius"], join(path, "radius"), r.rmin, r.rmax)) return std::nullopt;
      r.seed = seed;
      if (!style(g, path, r.style, true)) return std::nullopt;
      return r;
    }
    if (*type == "ring") {
      if (!check_keys(g, path, {"type", "count", "centre", "ring_radius", "radius", "phase", "seed",
                                "material", "density", "mass", "colour", "layers", "v", "speed", "w"}) ||
          !need("count") || !need("centre") || !need("ring_radius") || !need("radius"))
        return std::nullopt;
      RingGen r;
      auto c = uint(g["count"], join(path, "count"), 1, max_discs_);
      auto ce = reals(g["centre"], join(path, "centre"), 2);
      auto R = positive(g["ring_radius"], join(path, "ring_radius"), "ring_radius");
      auto rad = positive(g["radius"], join(path, "radius"), "radius");
      if (!c || !ce || !R || !rad) return std::nullopt;
      r.count = *c, r.cx = (*ce)[0], r.cy = (*ce)[1], r.ring_radius = *R, r.r = *rad;
      if (g.contains("phase")) {
        auto p = real(g["phase"], join(path, "phase"));
        if (!p) return std::nullopt;
        if (std::abs(*p) > 1e3) {
          fail(join(path, "phase"), "phase (radians) must be within [-1000, 1000] (got " + num(*p) + ")");
          return std::nullopt;
        }
        r.phase = *p;
      }
      r.seed = seed;
      if (!style(g, path, r.style, true)) return std::nullopt;
      return r;
    }
    if (*type == "gas") {
      if (!check_keys(g, path, {"type", "count", "packing_fraction", "radius", "kT", "speed", "seed",
                                "material", "density", "mass", "colour", "layers", "w"}) ||
          !need("count"))
        return std::nullopt;
      GasGen r;
      auto c = uint(g["count"], join(path, "count"), 1, max_discs_);
      if (!c) return std::nullopt;
      r.count = *c;
      const bool has_phi = g.contains("packing_fraction"), has_r = g.contains("radius");
      if (!has_phi && !has_r) {
        fail(join(path, "packing_fraction"), "a gas needs packing_fraction or radius");
        return std::nullopt;
      }
      if (has_phi) {
        auto p = real(g["packing_fraction"], join(path, "packing_fraction"));
        if (!p) return std::nullopt;
        if (!(*p > 0 && *p < 0.9069)) {
          fail(join(path, "packing_fraction"),
               "packing_fraction must be in (0, 0.9069), the hexagonal close packing (got " + num(*p) + ")");
          return std::nullopt;
        }
        r.packing_fraction = *p;
      }
      if (has_r) {
        if (has_phi && !g["radius"].is_array()) {
          fail(join(path, "radius"),
               "with packing_fraction, radius must be a range [rmin, rmax] (the size ratio); a single "
               "radius over-determines the gas");
          return std::nullopt;
        }
        if (!radius_range(g["radius"], join(path, "radius"), r.rmin, r.rmax)) return std::nullopt;
      } else {
        r.rmin = r.rmax = 1;  // scaled to the packing fraction
      }
      if (g.contains("kT") && g.contains("speed")) {
        fail(join(path, "speed"), "give kT or speed, not both");
        return std::nullopt;
      }
      for (const char* k : {"kT", "speed"}) {
        if (!g.contains(k)) continue;
        auto v = real(g[k], join(path, k));
        if (!v) return std::nullopt;
        if (*v < 0) {
          fail(join(path, k), std::string(k) + " must be >= 0 (got " + num(*v) + ")");
          return std::nullopt;
        }
        if (*v > 0 && r.count < 2) {
          fail(join(path, k), "one disc with zero total momentum cannot move; use count >= 2");
          return std::nullopt;
        }
        (std::string(k) == "kT" ? r.kT : r.speed) = *v;
      }
      r.seed = seed;
      if (!style(g, path, r.style, false)) return std::nullopt;
      return r;
    }
    fail(join(path, "type"), "unknown generator type '" + *type + "' (random, poured, grid, ring or gas)");
    return std::nullopt;
  }

  bool material_table(const json& j, Scene& sc) {
    if (!is_object(j, "materials")) return false;
    for (const auto& item : j.items()) {
      const std::string& name = item.key();
      const std::string path = join("materials", printable(name));
      if (name.empty()) return fail("materials", "a material needs a non-empty name");
      if (sc.materials.size() >= kMaxMaterials && !sc.material_index(name))
        return fail(path, "too many materials (at most " + std::to_string(kMaxMaterials) + ")");
      const json& m = item.value();
      if (!is_object(m, path) || !check_keys(m, path, {"density", "bulk_density", "thickness", "colour"}))
        return false;
      SceneMaterial mat{name, 1, 0, 0, std::nullopt};
      const bool d = m.contains("density"), b = m.contains("bulk_density"), t = m.contains("thickness");
      if (d && (b || t))
        return fail(join(path, b ? "bulk_density" : "thickness"),
                    "give density (kg/m^2) or bulk_density (kg/m^3) with thickness (m), not both");
      if (b != t)
        return fail(join(path, b ? "thickness" : "bulk_density"),
                    b ? "missing: bulk_density (kg/m^3) needs the discs' thickness (m) to give a mass per area"
                      : "missing: thickness (m) goes with bulk_density (kg/m^3)");
      if (d) {
        auto v = positive(m["density"], join(path, "density"), "density");
        if (!v) return false;
        mat.density = *v;
      }
      if (b) {
        auto bv = positive(m["bulk_density"], join(path, "bulk_density"), "bulk_density");
        auto tv = positive(m["thickness"], join(path, "thickness"), "thickness");
        if (!bv || !tv) return false;
        mat.bulk_density = *bv, mat.thickness = *tv, mat.density = *bv * *tv;
        if (!(mat.density > 0) || !std::isfinite(mat.density))
          return fail(join(path, "bulk_density"), "bulk_density * thickness = " + num(mat.density) +
                                                      " kg/m^2 is not positive and finite");
      }
      if (m.contains("colour")) {
        auto c = colour(m["colour"], join(path, "colour"));
        if (!c) return false;
        mat.colour = *c;
      }
      if (auto i = sc.material_index(name)) sc.materials[*i] = mat;  // default or wall
      else sc.materials.push_back(mat);
    }
    return true;
  }

  // The full table of laws: the defaults for every pair, then "contacts" pair by pair.
  bool contact_laws(const json& root, Scene& sc) {
    const std::size_t n = sc.materials.size();
    sc.laws.assign(n * n, {sc.restitution, sc.friction, sc.beta0});
    if (!root.contains("contacts")) return true;
    const json& cs = root["contacts"];
    if (!cs.is_array())
      return fail("contacts", std::string("must be an array of {\"between\": [A, B], ...} (got ") +
                                  type_name(cs) + ")");
    std::vector<std::size_t> given(n * n, SIZE_MAX);
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string path = "contacts[" + std::to_string(i) + "]", bp = join(path, "between");
      const json& c = cs[i];
      if (!is_object(c, path) || !check_keys(c, path, {"between", "restitution", "friction", "beta0"}))
        return false;
      if (!c.contains("between")) return fail(bp, "missing required field: the two materials [A, B]");
      const json& bt = c["between"];
      if (!bt.is_array() || bt.size() != 2)
        return fail(bp, "must be an array of two material names (got " +
                            (bt.is_array() ? plural(bt.size(), "element") : std::string(type_name(bt))) +
                            ")");
      auto a = material_ref(bt[0], bp + "[0]");
      auto b = material_ref(bt[1], bp + "[1]");
      if (!a || !b) return false;
      if (given[*a * n + *b] != SIZE_MAX)
        return fail(bp, "the pair (" + printable(sc.materials[*a].name) + ", " + printable(sc.materials[*b].name) +
                            ") is already given by contacts[" + std::to_string(given[*a * n + *b]) + "]");
      SceneContactLaw law{sc.restitution, sc.friction, sc.beta0};
      if (c.contains("restitution")) {
        auto v = in_range(c["restitution"], join(path, "restitution"), "restitution", 0, 1);
        if (!v) return false;
        law.e = *v;
      }
      if (c.contains("friction")) {
        auto v = non_negative(c["friction"], join(path, "friction"), "friction coefficient");
        if (!v) return false;
        law.mu = *v;
      }
      if (c.contains("beta0")) {
        auto v = in_range(c["beta0"], join(path, "beta0"), "beta0 (tangential restitution)", -1, 1);
        if (!v) return false;
        law.beta0 = *v;
      }
      sc.laws[*a * n + *b] = sc.laws[*b * n + *a] = law;
      given[*a * n + *b] = given[*b * n + *a] = i;
    }
    return true;
  }

  bool oscillation(const json& j, const std::string& path, SceneOscillation& o) {
    if (!is_object(j, path) || !check_keys(j, path, {"amplitude", "frequency", "phase"})) return false;
    if (!j.contains("amplitude")) return fail(join(path, "amplitude"), "missing required field (metres)");
    if (!j.contains("frequency")) return fail(join(path, "frequency"), "missing required field (hertz)");
    auto a = non_negative(j["amplitude"], join(path, "amplitude"), "amplitude");
    auto f = non_negative(j["frequency"], join(path, "frequency"), "frequency");
    if (!a || !f) return false;
    o.amplitude = *a, o.frequency = *f;
    if (j.contains("phase")) {
      auto p = real(j["phase"], join(path, "phase"));
      if (!p) return false;
      if (std::abs(*p) > 1e3)
        return fail(join(path, "phase"), "phase (radians) must be within [-1000, 1000] (got " + num(*p) + ")");
      o.phase = *p;
    }
    const double w = 2 * std::numbers::pi * o.frequency;
    if (!std::isfinite(o.amplitude * w) || !std::isfinite(o.peak_acceleration()))
      return fail(join(path, "frequency"), "peak velocity A 2 pi f or acceleration A (2 pi f)^2 overflows a double");
    return true;
  }

  bool periodic(const json& root, Scene& sc) {
    const json& j = root["periodic"];
    if (!is_object(j, "periodic") || !check_keys(j, "periodic", {"x", "y"})) return false;
    for (const char* k : {"x", "y"}) {
      if (!j.contains(k)) continue;
      if (!j[k].is_boolean())
        return fail(join("periodic", k), std::string("must be true or false (got ") + type_name(j[k]) + ")");
      (k[0] == 'x' ? sc.periodic_x : sc.periodic_y) = j[k].get<bool>();
    }
    if (!sc.periodic_x && !sc.periodic_y) return true;
    if (sc.periodic_x && sc.periodic_y) {
      if (sc.gravity_x != 0 || sc.gravity_y != 0)
        return fail("gravity", "a periodic scene has no gravity (discs would fall for ever through the seam)");
      if (root.contains("walls")) return fail("walls", "a periodic scene has no walls");
      return true;
    }
    // A cylinder (docs/periodic.md): walls and gravity along the other direction only.
    const char* axis = sc.periodic_x ? "x" : "y";
    if (sc.periodic_x ? sc.gravity_x != 0 : sc.gravity_y != 0)
      return fail("gravity", std::string("the scene is periodic in ") + axis + ": gravity along " + axis +
                                 " would make the discs fall for ever through the seam (gravity along " +
                                 (sc.periodic_x ? "y" : "x") + ", the walled direction, is allowed)");
    if (root.contains("walls"))
      for (int w : sc.periodic_x ? std::array{kLeft, kRight} : std::array{kBottom, kTop})
        if (root["walls"].contains(kWallNames[w]))
          return fail(join("walls", kWallNames[w]), std::string("the scene is periodic in ") + axis +
                                                        ": there is no " + kWallNames[w] + " wall");
    return true;
  }

  bool wall_table(const json& j, Scene& sc) {
    if (!is_object(j, "walls") || !check_keys(j, "walls", {"left", "right", "bottom", "top"})) return false;
    for (int w = 0; w < 4; ++w) {
      if (!j.contains(kWallNames[w])) continue;
      const std::string path = join("walls", kWallNames[w]);
      const json& o = j[kWallNames[w]];
      if (!is_object(o, path) || !check_keys(o, path, {"normal", "tangential", "material"})) return false;
      if (o.contains("normal") && !oscillation(o["normal"], join(path, "normal"), sc.walls[w].normal)) return false;
      if (o.contains("tangential") && !oscillation(o["tangential"], join(path, "tangential"), sc.walls[w].tangential))
        return false;
      if (o.contains("material")) {
        auto m = material_ref(o["material"], join(path, "material"));
        if (!m) return false;
        sc.walls[w].material = *m;
      }
    }
    // Opposite walls must never meet: |A_lo| + |A_hi| < size, exactly (a bound that is
    // reached when their phases line up).
    for (const auto& [lo, hi] : {std::pair{kLeft, kRight}, std::pair{kBottom, kTop}}) {
      const SceneOscillation &a = sc.walls[lo].normal, &b = sc.walls[hi].normal;
      const double aa = a.active() ? a.amplitude : 0, ab = b.active() ? b.amplitude : 0;
      const double size = lo == kLeft ? sc.width : sc.height;
      using number::Rational;
      if (Rational(aa) + Rational(ab) < Rational(size)) continue;
      const int worst = aa > ab ? lo : hi;
      return fail(join(join("walls", kWallNames[worst]), "normal.amplitude"),
                  std::string("the ") + kWallNames[lo] + " and " + kWallNames[hi] + " walls' normal amplitudes " +
                      num(aa) + " + " + num(ab) + " m would close the box (" + (lo == kLeft ? "width " : "height ") +
                      num(size) + " m); they must sum to less");
    }
    return true;
  }

  Result<Scene> scene(const json& root) {
    Scene sc;
    scene_ = &sc;
    auto done = [&]() -> Result<Scene> { return error(); };
    if (!root.is_object()) {
      fail("", std::string("a scene must be a JSON object (got ") + type_name(root) + ")");
      return done();
    }
    if (!root.contains("kinetri_scene")) {
      fail("kinetri_scene", "missing required field: the format version (1); is this a kinetri scene?");
      return done();
    }
    const json& ver = root["kinetri_scene"];
    if (!ver.is_number_integer() || ver.get<std::int64_t>() != kSceneFormatVersion) {
      fail("kinetri_scene", "unsupported format version " + show(ver) + " (this kinetri reads version " +
                                std::to_string(kSceneFormatVersion) + ")");
      return done();
    }
    if (!check_keys(root, "", {"kinetri_scene", "name", "description", "box", "gravity", "restitution",
                               "friction", "beta0", "materials", "contacts", "walls", "tc", "seed", "discs",
                               "generators", "periodic"}))
      return done();
    for (const char* k : {"name", "description"})
      if (root.contains(k)) {
        auto s = string(root[k], k);
        if (!s) return done();
        (std::string(k) == "name" ? sc.name : sc.description) = *s;
      }
    if (!root.contains("box")) {
      fail("box", "missing required field: {\"width\": W, \"height\": H} in metres");
      return done();
    }
    const json& box = root["box"];
    if (!is_object(box, "box") || !check_keys(box, "box", {"width", "height"})) return done();
    for (const char* k : {"width", "height"})
      if (!box.contains(k)) {
        fail(join("box", k), "missing required field");
        return done();
      }
    auto w = positive(box["width"], "box.width", "box width");
    auto h = positive(box["height"], "box.height", "box height");
    if (!w || !h) return done();
    if (*w / *h > kMaxAspect || *h / *w > kMaxAspect) {
      fail("box", "aspect ratio " + num(std::max(*w / *h, *h / *w)) + " exceeds 1e12");
      return done();
    }
    sc.width = *w, sc.height = *h;
    if (root.contains("gravity")) {
      auto g = reals(root["gravity"], "gravity", 2);
      if (!g) return done();
      sc.gravity_x = (*g)[0], sc.gravity_y = (*g)[1];
    }
    if (root.contains("restitution")) {
      auto e = real(root["restitution"], "restitution");
      if (!e) return done();
      if (!(*e >= 0 && *e <= 1)) {
        fail("restitution", "restitution must be in [0, 1] (got " + num(*e) + ")");
        return done();
      }
      sc.restitution = *e;
    }
    if (root.contains("friction")) {
      auto v = non_negative(root["friction"], "friction", "friction coefficient");
      if (!v) return done();
      sc.friction = *v;
    }
    if (root.contains("beta0")) {
      auto v = in_range(root["beta0"], "beta0", "beta0 (tangential restitution)", -1, 1);
      if (!v) return done();
      sc.beta0 = *v;
    }
    if (root.contains("materials") && !material_table(root["materials"], sc)) return done();
    // No friction, beta0 or contacts: the laws stay empty, every impact frictionless with
    // e = restitution, exactly as version-1 files meant before materials existed.
    if ((root.contains("friction") || root.contains("beta0") || root.contains("contacts")) &&
        !contact_laws(root, sc))
      return done();
    if (root.contains("walls") && !wall_table(root["walls"], sc)) return done();
    if (root.contains("periodic") && !periodic(root, sc)) return done();
    if (root.contains("tc")) {
      auto v = non_negative(root["tc"], "tc", "tc (the TC model's duration, seconds)");
      if (!v) return done();
      sc.tc = *v;
    }
    if (root.contains("seed")) {
      auto s = uint(root["seed"], "seed", 0, UINT64_MAX);
      if (!s) return done();
      sc.seed = *s;
    }
    if (seed_override_) sc.seed = *seed_override_;
    std::uint64_t total = 0;
    if (root.contains("discs")) {
      const json& ds = root["discs"];
      if (!ds.is_array()) {
        fail("discs", std::string("must be an array (got ") + type_name(ds) + ")");
        return done();
      }
      if (ds.size() > max_discs_) {
        fail("discs", "too many discs (" + std::to_string(ds.size()) + " > " + disc_limit() + ")");
        return done();
      }
      sc.discs.resize(ds.size());
      sc.origins.resize(ds.size());
      for (std::size_t i = 0; i < ds.size(); ++i) {
        if (!disc(ds[i], "discs[" + std::to_string(i) + "]", sc.discs[i])) return done();
        sc.origins[i] = {-1, static_cast<std::uint32_t>(i)};
      }
      total = ds.size();
    }
    std::vector<Generator> gens;
    if (root.contains("generators")) {
      const json& gs = root["generators"];
      if (!gs.is_array()) {
        fail("generators", std::string("must be an array (got ") + type_name(gs) + ")");
        return done();
      }
      for (std::size_t i = 0; i < gs.size(); ++i) {
        const std::string path = "generators[" + std::to_string(i) + "]";
        auto g = generator(gs[i], path, sc, i);
        if (!g || failed()) return done();
        total += generator_count(*g);
        if (total > max_discs_) {
          fail(path, "too many discs in the scene (" + std::to_string(total) + " > " + disc_limit() + ")");
          return done();
        }
        gens.push_back(*g);
      }
    }
    if (failed()) return done();
    // Everything is checked: now the generators run, in order.
    for (std::size_t i = 0; i < gens.size(); ++i) {
      const std::size_t before = sc.discs.size();
      const std::string msg = run_generator(gens[i], sc);
      if (!msg.empty()) {
        fail("generators[" + std::to_string(i) + "]", msg);
        return done();
      }
      for (std::size_t k = before; k < sc.discs.size(); ++k)
        sc.origins.push_back({static_cast<std::int32_t>(i), static_cast<std::uint32_t>(k - before)});
    }
    for (std::size_t i = 0; i < sc.discs.size(); ++i) {
      const auto& d = sc.discs[i];
      if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.vx) || !std::isfinite(d.vy) ||
          !(d.mass > 0) || !std::isfinite(d.mass)) {
        fail(origin_path(sc.origins[i]), "generated a non-finite value (the parameters are too large)");
        return done();
      }
    }
    auto v = validate_discs(sc, file_);
    if (!v) return v.error();
    return sc;
  }

 private:
  std::string file_;
  std::optional<std::uint64_t> seed_override_;
  std::uint64_t max_discs_;  // kMaxDiscs, or less (parse_scene's max_discs)
  std::optional<SceneError> err_;
  const Scene* scene_ = nullptr;  // the scene being read (materials for references)
};

struct DuplicateKey {
  std::string key;
};

class DuplicateCheckingSax {
 public:
  explicit DuplicateCheckingSax(json& root) : dom_(root, true) {}
  bool null() { return dom_.null(); }
  bool boolean(bool v) { return dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& s) { return dom_.number_float(v, s); }
  bool string(json::string_t& v) { return dom_.string(v); }
  bool binary(json::binary_t& v) { return dom_.binary(v); }
  bool start_object(std::size_t n) {
    starts_.push_back(keys_.size());
    return dom_.start_object(n);
  }
  bool key(json::string_t& k) {
    for (std::size_t i = starts_.back(); i < keys_.size(); ++i)
      if (keys_[i] == k) throw DuplicateKey{k};
    keys_.push_back(k);
    return dom_.key(k);
  }
  bool end_object() {
    keys_.resize(starts_.back());
    starts_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) { return dom_.start_array(n); }
  bool end_array() { return dom_.end_array(); }
  template <class E>
  bool parse_error(std::size_t pos, const std::string& tok, const E& e) { return dom_.parse_error(pos, tok, e); }

 private:
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<std::string> keys_;    // keys of all open objects, innermost last
  std::vector<std::size_t> starts_;  // where each open object's keys begin
};


}  // namespace

Result<bool> validate_discs(const Scene& sc, const std::string& file) {
  auto err = [&](std::size_t i, const std::string& msg) {
    return SceneError{file, i < sc.origins.size() ? origin_path(sc.origins[i]) : "disc " + std::to_string(i), msg};
  };
  // The box with every wall at its t = 0 position (displaced by A sin(phase)).
  const BoxAtZero box = sc.box_at_zero();
  const bool displaced = box.x0 != 0 || box.y0 != 0 || box.x1 != sc.width || box.y1 != sc.height;
  double rsum = 0;
  std::size_t largest = 0;
  const bool periodic = sc.periodic_x && sc.periodic_y;
  const bool cylinder = sc.periodic_x != sc.periodic_y;
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sc.discs.size(); ++i) {
    const auto& d = sc.discs[i];
    if (periodic && !(d.x >= 0 && d.x < sc.width && d.y >= 0 && d.y < sc.height))
      return err(i, "disc centre (x " + num(d.x) + ", y " + num(d.y) + ") is not in the periodic box [0, " +
                        num(sc.width) + ") x [0, " + num(sc.height) + ")");
    if (periodic && !(2 * d.r < std::min(sc.width, sc.height)))
      return err(i, "disc diameter " + num(2 * d.r) + " m is not smaller than the periodic box: it would touch itself");
    if (cylinder) {
      // The periodic direction as on the torus; the walled one as in the walled box.
      const double c = sc.periodic_x ? d.x : d.y, size = sc.periodic_x ? sc.width : sc.height;
      const std::string axis = sc.periodic_x ? "x" : "y";
      if (!(c >= 0 && c < size))
        return err(i, "disc centre " + axis + " " + num(c) + " is not in [0, " + num(size) +
                          ") (the scene is periodic in " + axis + ")");
      if (!(2 * d.r < size))
        return err(i, "disc diameter " + num(2 * d.r) + " m is not smaller than the periodic " +
                          (sc.periodic_x ? "width" : "height") + ": it would touch itself");
      const bool inside = sc.periodic_x ? inside_rect(d.x, d.y, d.r, -inf, box.y0, inf, box.y1)
                                        : inside_rect(d.x, d.y, d.r, box.x0, -inf, box.x1, inf);
      if (!inside)
        return err(i, "disc (x " + num(d.x) + ", y " + num(d.y) + ", r " + num(d.r) + ") is not between the " +
                          (sc.periodic_x ? "bottom and top walls [" + num(box.y0) + ", " + num(box.y1)
                                         : "left and right walls [" + num(box.x0) + ", " + num(box.x1)) +
                          "]" + (displaced ? " (the walls at t = 0, displaced by their normal oscillations)" : ""));
    }
    if (!periodic && !cylinder && !inside_rect(d.x, d.y, d.r, box.x0, box.y0, box.x1, box.y1))
      return err(i, "disc (x " + num(d.x) + ", y " + num(d.y) + ", r " + num(d.r) + ") is not inside the box [" +
                        num(box.x0) + ", " + num(box.x1) + "] x [" + num(box.y0) + ", " + num(box.y1) + "]" +
                        (displaced ? " (the walls at t = 0, displaced by their normal oscillations)" : ""));
    rsum += d.r;
    if (d.r > sc.discs[largest].r) largest = i;
  }
  if (sc.discs.empty()) return true;
  // Oscillating opposite walls come as close as size - A_lo - A_hi; the largest disc must
  // fit between them there (exactly), or the walls would crush it.
  for (const auto& [lo, hi] : {std::pair{kLeft, kRight}, std::pair{kBottom, kTop}}) {
    const SceneOscillation &a = sc.walls[lo].normal, &b = sc.walls[hi].normal;
    if (!a.active() && !b.active()) continue;
    const double aa = a.active() ? a.amplitude : 0, ab = b.active() ? b.amplitude : 0;
    const double size = lo == kLeft ? sc.width : sc.height;
    const double r = sc.discs[largest].r;
    using number::Rational;
    if (Rational(2) * Rational(r) + Rational(aa) + Rational(ab) < Rational(size)) continue;
    return err(largest, "disc diameter " + num(2 * r) + " m does not fit between the " + kWallNames[lo] + " and " +
                            kWallNames[hi] + " walls at their closest (" + num(size) + " m minus amplitudes " +
                            num(aa) + " + " + num(ab) + " m): the walls would crush it");
  }
  DiscGrid grid(sc.width, sc.height, rsum / static_cast<double>(sc.discs.size()), sc.discs.size());
  for (std::uint32_t i = 0; i < sc.discs.size(); ++i) {
    const auto& a = sc.discs[i];
    std::optional<std::uint32_t> hit;
    grid.for_each_near(a.x, a.y, a.r, [&](std::uint32_t j) {
      if (hit) return;
      const auto& b = sc.discs[j];
      if (discs_overlap(a.x, a.y, a.r, b.x, b.y, b.r)) hit = j;
    });
    // Across the seams: a's images that reach into the box, against the stored discs, with
    // a margin for the rounding of the shifted centre, then decided exactly.
    for (int s = 0; (periodic || cylinder) && !hit && s < 9; ++s) {
      const double sx = (s % 3 - 1) * sc.width, sy = (s / 3 - 1) * sc.height;
      if (s == 4) continue;
      if ((sx != 0 && !sc.periodic_x) || (sy != 0 && !sc.periodic_y)) continue;  // a wall, no seam
      const double ix = a.x + sx, iy = a.y + sy, reach = a.r * (1 + 1e-9) + 1e-9 * (sc.width + sc.height);
      if (ix + reach < 0 || ix - reach > sc.width || iy + reach < 0 || iy - reach > sc.height) continue;
      grid.for_each_near(ix, iy, reach, [&](std::uint32_t j) {
        const auto& b = sc.discs[j];
        if (!hit && discs_overlap_shifted(b.x, b.y, b.r, a.x, a.y, a.r, sx, sy)) hit = j;
      });
      if (hit) {
        const auto& b = sc.discs[*hit];
        return SceneError{file, origin_path(sc.origins[*hit]) + " and " + origin_path(sc.origins[i]),
                          "discs overlap across the periodic seam (centres " + num(b.x) + ", " + num(b.y) +
                              " and " + num(a.x) + ", " + num(a.y) + ")"};
      }
    }
    if (hit) {
      const auto& b = sc.discs[*hit];
      // (s^2 - d^2) / (s + d) with the numerator exact: an overlap found only by exact
      // arithmetic still gets a meaningful (tiny) depth instead of 0.
      using number::Rational;
      const Rational ex = Rational(a.x) - Rational(b.x), ey = Rational(a.y) - Rational(b.y);
      const Rational es = Rational(a.r) + Rational(b.r);
      const double depth = static_cast<double>(Rational(es * es - ex * ex - ey * ey)) /
                           (a.r + b.r + std::hypot(a.x - b.x, a.y - b.y));
      char depth_s[32];
      std::snprintf(depth_s, sizeof depth_s, "%.3g", depth);
      const std::string pj = origin_path(sc.origins[*hit]), pi = origin_path(sc.origins[i]);
      return SceneError{file, pj + " and " + pi,
                        std::string("discs overlap by ") + depth_s + " m (touching is allowed, overlap is not)"};
    }
    grid.insert(i, a.x, a.y, a.r);
  }
  return true;
}

Result<Scene> parse_scene(std::string_view text, const std::string& file,
                          std::optional<std::uint64_t> seed_override, std::uint64_t max_discs) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return SceneError{file, "", "empty file (expected a JSON object with \"kinetri_scene\": 1)"};
  // UTF-16 and UTF-32 (with a byte order mark, or ASCII text with NUL bytes between its
  // characters): say so instead of reporting a syntax error at a strange byte.
  const std::string_view head = text.substr(0, 4);
  const bool bom16 = head.starts_with("\xff\xfe") || head.starts_with("\xfe\xff");
  const bool bom32 = head == std::string_view("\0\0\xfe\xff", 4);
  if (bom16 || bom32 || head.find('\0') != std::string_view::npos)
    return SceneError{file, "", std::string("the file is UTF-16 or UTF-32 (") +
                                    (bom16 || bom32 ? "it starts with a byte order mark" : "it has NUL bytes") +
                                    "); scene files are UTF-8"};
  json root;
  // nlohmann keeps the last of duplicate keys silently; a scene with two "r" for one disc
  // is a mistake. A SAX wrapper around nlohmann's own DOM builder tracks the keys of
  // each open object (a parser callback would do it too, but ten times slower).
  DuplicateCheckingSax sax(root);
  try {
    json::sax_parse(text, &sax);
  } catch (const DuplicateKey& d) {
    return SceneError{file, "", "duplicate key '" + printable(d.key) + "' in an object (JSON keeps only one)"};
  } catch (const json::parse_error& e) {
    const auto [line, col] = line_col(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string what = e.what();
    // nlohmann's message carries its own position prefix; keep only the explanation.
    if (auto p = what.find(": "); p != std::string::npos) what = what.substr(p + 2);
    what = printable(what, 200);
    return SceneError{file, "line " + std::to_string(line) + ", column " + std::to_string(col),
                      "invalid JSON: " + what};
  } catch (const json::out_of_range& e) {
    // A number literal beyond the double range (1e999): nlohmann names the literal but
    // not its position, so find it to point at the line.
    std::string what = e.what(), lit;
    if (auto a = what.find('\''), b = what.rfind('\''); a != std::string::npos && b > a)
      lit = what.substr(a + 1, b - a - 1);
    std::string where;
    if (auto at = lit.empty() ? std::string_view::npos : text.find(lit); at != std::string_view::npos) {
      const auto [line, col] = line_col(text, at);
      where = "line " + std::to_string(line) + ", column " + std::to_string(col);
    }
    return SceneError{file, where, "number " + printable(lit) + " overflows a double (values must be finite)"};
  } catch (const json::exception& e) {
    return SceneError{file, "", std::string("invalid JSON: ") + e.what()};
  }
  Reader r(file, seed_override, std::min(max_discs, kMaxDiscs));
  return r.scene(root);
}

Result<Scene> read_scene(const std::filesystem::path& file, std::optional<std::uint64_t> seed_override) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return SceneError{name, "", "no such file"};
  if (std::filesystem::is_directory(file, ec)) return SceneError{name, "", "is a directory, not a scene file"};
  std::ifstream in(file, std::ios::binary);
  if (!in) return SceneError{name, "", "cannot open for reading"};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return SceneError{name, "", "read error"};
  return parse_scene(ss.str(), name, seed_override);
}

}  // namespace kinetri::scene
