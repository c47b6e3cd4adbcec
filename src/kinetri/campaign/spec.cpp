#include "kinetri/campaign/spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "kinetri/scene/json_text.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::campaign {

namespace {

using nlohmann::json;
using scene::SceneError;

using scene::json_text::edit_distance;
using scene::json_text::line_col;
using scene::json_text::show;
using scene::json_text::type_name;

struct DuplicateKey {
  std::string key;
};

std::string index_path(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i) + "]"; }

// Reads one spec; each check returns nullopt after the first error so that parsing reads
// straight through (the scene reader's pattern).
class SpecReader {
 public:
  SpecReader(std::string file, std::filesystem::path base, const NumberCheck& known, const std::string& names)
      : file_(std::move(file)), base_(std::move(base)), known_number_(known), number_names_(names) {}

  scene::Result<Spec> read(const json& root) {
    if (!root.is_object()) return SceneError{file_, "", std::string("must be a JSON object (got ") + type_name(root) + ")"};
    check_keys(root);
    Spec s;
    s.file = file_;
    if (!root.contains("kinetri_campaign"))
      fail("kinetri_campaign", "missing key (the format version: \"kinetri_campaign\": 1)");
    else if (auto v = uint(root["kinetri_campaign"], "kinetri_campaign", 0, 1u << 30); v && *v != kSpecFormatVersion)
      fail("kinetri_campaign", "unsupported format version " + std::to_string(*v) + " (this build reads version " +
                                   std::to_string(kSpecFormatVersion) + ")");
    if (!root.contains("name")) fail("name", "missing key (the campaign's name, a string)");
    else if (auto v = string(root["name"], "name")) s.name = *v;
    if (root.contains("description"))
      if (auto v = string(root["description"], "description")) s.description = *v;
    scenes(root, s);
    seeds(root, s);
    numbers(root, s);
    modes(root, s);
    args(root, s);
    if (root.contains("repeat"))
      if (auto v = uint(root["repeat"], "repeat", 1, kMaxRepeat)) s.repeat = static_cast<unsigned>(*v);
    if (root.contains("timeout"))
      if (auto v = real(root["timeout"], "timeout")) {
        if (!(*v > 0)) fail("timeout", "must be a positive number of seconds (got " + shortest(*v) + ")");
        else s.timeout = *v;
      }
    if (err_) return *err_;
    // Scenes last: reading them is the expensive part, and the spec's own mistakes are
    // reported first.
    for (std::size_t i = 0; i < s.scenes.size(); ++i)
      if (!scene_file(s.scenes[i], index_path("scenes", i))) return *err_;
    return s;
  }

 private:
  bool fail(const std::string& path, const std::string& msg) {
    if (!err_) err_ = SceneError{file_, path, msg};
    return false;
  }
  bool failed() const { return err_.has_value(); }

  void check_keys(const json& obj) {
    static const char* const keys[] = {"kinetri_campaign", "name", "description", "scenes", "seeds", "numbers",
                                       "modes", "args", "repeat", "timeout"};
    for (const auto& item : obj.items()) {
      const std::string& k = item.key();  // not a structured binding: clang 14 cannot capture those
      if (std::find_if(std::begin(keys), std::end(keys), [&](const char* s) { return k == s; }) != std::end(keys))
        continue;
      std::string best;
      std::size_t best_d = 3;
      for (const char* s : keys)
        if (const std::size_t d = edit_distance(k, s); d < best_d) best_d = d, best = s;
      std::string msg = "unknown key '" + k + "'";
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      else {
        msg += "; known keys:";
        for (const char* s : keys) msg += std::string(" ") + s;
      }
      fail(k, msg);
    }
  }

  std::optional<std::uint64_t> uint(const json& j, const std::string& path, std::uint64_t lo, std::uint64_t hi) {
    if (failed()) return std::nullopt;
    if (!j.is_number_unsigned()) {
      if (j.is_number_integer()) fail(path, "must be a non-negative integer (got " + show(j) + ")");
      else fail(path, std::string("must be an integer (got ") + type_name(j) +
                          (j.is_number_float() ? " " + show(j) : std::string()) + ")");
      return std::nullopt;
    }
    const auto v = j.get<std::uint64_t>();
    if (v < lo || v > hi) {
      fail(path, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " +
                     std::to_string(v) + ")");
      return std::nullopt;
    }
    return v;
  }

  std::optional<double> real(const json& j, const std::string& path) {
    if (failed()) return std::nullopt;
    if (!j.is_number()) {
      fail(path, std::string("must be a number (got ") + type_name(j) + ")");
      return std::nullopt;
    }
    const double v = j.get<double>();
    if (!std::isfinite(v)) {
      fail(path, "must be a finite number");
      return std::nullopt;
    }
    // Integers must be exactly representable (as in scene files): 2^53 + 1 is refused.
    bool exact = true;
    if (j.is_number_unsigned()) exact = v < 0x1p64 && static_cast<std::uint64_t>(v) == j.get<std::uint64_t>();
    else if (j.is_number_integer()) exact = v < 0x1p63 && static_cast<std::int64_t>(v) == j.get<std::int64_t>();
    if (!exact) {
      fail(path, "integer " + j.dump() + " is not exactly representable as a double");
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

  /// A non-empty array whose elements are read by `each`; duplicates (by the key `each`
  /// returns) are refused: they would be the same case twice.
  template <class F>
  void list(const json& root, const char* key, bool required, F each) {
    if (failed()) return;
    if (!root.contains(key)) {
      if (required) fail(key, "missing key (a non-empty array)");
      return;
    }
    const json& a = root[key];
    if (!a.is_array() || a.empty()) {
      fail(key, std::string("must be a non-empty array (got ") + (a.is_array() ? "an empty array" : type_name(a)) + ")");
      return;
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < a.size() && !failed(); ++i) {
      const std::string path = index_path(key, i);
      std::optional<std::string> k = each(a[i], path);
      if (k && !seen.insert(*k).second) fail(path, "duplicate entry " + show(a[i]) + " (it would run the same cases twice)");
    }
  }

  void scenes(const json& root, Spec& s) {
    list(root, "scenes", true, [&](const json& j, const std::string& path) -> std::optional<std::string> {
      auto v = string(j, path);
      if (!v) return std::nullopt;
      if (v->empty()) {
        fail(path, "empty scene path");
        return std::nullopt;
      }
      const std::filesystem::path p(*v);
      s.scenes.push_back({*v, p.is_absolute() ? p : base_ / p, {}});
      return v;
    });
  }

  void seeds(const json& root, Spec& s) {
    list(root, "seeds", false, [&](const json& j, const std::string& path) -> std::optional<std::string> {
      auto v = uint(j, path, 0, std::numeric_limits<std::uint64_t>::max());
      if (!v) return std::nullopt;
      s.seeds.emplace_back(*v);
      return std::to_string(*v);
    });
    if (s.seeds.empty()) s.seeds.emplace_back(std::nullopt);
  }

  void numbers(const json& root, Spec& s) {
    list(root, "numbers", false, [&](const json& j, const std::string& path) -> std::optional<std::string> {
      auto v = string(j, path);
      if (!v) return std::nullopt;
      if (!known_number_(*v)) {
        fail(path, "unknown number type '" + *v + "' (known: " + number_names_ + ")");
        return std::nullopt;
      }
      s.numbers.push_back(*v);
      return v;
    });
    if (s.numbers.empty()) s.numbers.push_back("double");
  }

  void modes(const json& root, Spec& s) {
    list(root, "modes", false, [&](const json& j, const std::string& path) -> std::optional<std::string> {
      auto v = string(j, path);
      if (!v) return std::nullopt;
      if (*v == "run") s.modes.push_back(Mode::run);
      else if (*v == "verify") s.modes.push_back(Mode::verify);
      else {
        fail(path, "unknown mode '" + *v + "' (known: run, verify)");
        return std::nullopt;
      }
      return v;
    });
    if (s.modes.empty()) s.modes.push_back(Mode::run);
  }

  void args(const json& root, Spec& s) {
    if (failed()) return;
    if (!root.contains("args")) {
      fail("args", "missing key (each case needs an end: {\"max_events\": N} and/or {\"until\": T})");
      return;
    }
    const json& a = root["args"];
    if (!a.is_object()) {
      fail("args", std::string("must be an object (got ") + type_name(a) + ")");
      return;
    }
    for (const auto& [k, v] : a.items()) {
      if (k == "max_events") s.args.max_events = uint(v, "args.max_events", 0, std::numeric_limits<std::uint64_t>::max());
      else if (k == "until") {
        if (auto t = real(v, "args.until")) {
          if (!(*t >= 0)) fail("args.until", "must be >= 0 (got " + shortest(*t) + ")");
          else s.args.until = *t;
        }
      } else {
        std::string msg = "unknown key '" + k + "' (known: max_events, until)";
        if (edit_distance(k, "max_events") < 3) msg = "unknown key '" + k + "' (did you mean 'max_events'?)";
        else if (edit_distance(k, "until") < 3) msg = "unknown key '" + k + "' (did you mean 'until'?)";
        fail("args." + k, msg);
      }
    }
    if (!failed() && !s.args.max_events && !s.args.until)
      fail("args", "each case needs an end: give max_events and/or until");
  }

  bool scene_file(SceneEntry& e, const std::string& path) {
    std::error_code ec;
    if (std::filesystem::exists(e.file, ec) && !std::filesystem::is_regular_file(e.file, ec))
      return fail(path, e.file.string() + " is not a regular file");
    if (!std::filesystem::is_regular_file(e.file, ec))
      return fail(path, "no such scene file: " + e.file.string() +
                            (std::filesystem::path(e.path).is_relative() ? " (relative paths are relative to the spec's directory)" : ""));
    std::ifstream in(e.file, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (!in) return fail(path, "cannot read scene file " + e.file.string());
    const std::string text = ss.str();
    e.content_hash = fnv1a_hex(text);
    auto sc = scene::parse_scene(text, e.file.string());
    if (!sc) return fail(path, "bad scene: " + sc.error().format());
    return true;
  }

  std::string file_;
  std::filesystem::path base_;
  const NumberCheck& known_number_;
  const std::string& number_names_;
  std::optional<SceneError> err_;
};

}  // namespace

const char* mode_name(Mode m) { return m == Mode::run ? "run" : "verify"; }

std::string fnv1a_hex(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string shortest(double v) { return scene::json_text::shortest(v); }

scene::Result<Spec> parse_spec(std::string_view text, const std::string& file, const std::filesystem::path& base_dir,
                               const NumberCheck& known_number, const std::string& number_names) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    return SceneError{file, "", "empty file (expected a JSON object with \"kinetri_campaign\": 1)"};
  json root;
  // Duplicate keys are refused as in scene files: JSON would silently keep one of them.
  std::vector<std::set<std::string>> open;
  const json::parser_callback_t cb = [&](int, json::parse_event_t ev, json& parsed) {
    if (ev == json::parse_event_t::object_start) open.emplace_back();
    else if (ev == json::parse_event_t::object_end) open.pop_back();
    else if (ev == json::parse_event_t::key && !open.back().insert(parsed.get<std::string>()).second)
      throw DuplicateKey{parsed.get<std::string>()};
    return true;
  };
  try {
    root = json::parse(text, cb);
  } catch (const DuplicateKey& d) {
    return SceneError{file, "", "duplicate key '" + d.key + "' in an object (JSON keeps only one)"};
  } catch (const json::parse_error& e) {
    const auto [line, col] = line_col(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string what = e.what();
    if (auto p = what.find(": "); p != std::string::npos) what = what.substr(p + 2);
    return SceneError{file, "line " + std::to_string(line) + ", column " + std::to_string(col), "invalid JSON: " + what};
  } catch (const json::exception& e) {
    return SceneError{file, "", std::string("invalid JSON: ") + e.what()};
  }
  return SpecReader(file, base_dir, known_number, number_names).read(root);
}

scene::Result<Spec> read_spec(const std::filesystem::path& file, const NumberCheck& known_number,
                              const std::string& number_names) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return SceneError{name, "", "no such file"};
  if (std::filesystem::is_directory(file, ec)) return SceneError{name, "", "is a directory, not a campaign spec"};
  std::ifstream in(file, std::ios::binary);
  if (!in) return SceneError{name, "", "cannot open for reading"};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return SceneError{name, "", "read error"};
  const std::filesystem::path base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  return parse_spec(ss.str(), name, base, known_number, number_names);
}

std::vector<Case> expand(const Spec& spec) {
  std::vector<Case> out;
  for (std::size_t s = 0; s < spec.scenes.size(); ++s)
    for (const auto& seed : spec.seeds)
      for (const auto& number : spec.numbers)
        for (const Mode mode : spec.modes)
          for (unsigned r = 0; r < spec.repeat; ++r) {
            Case c{out.size(), {}, s, seed, number, mode, r};
            // Everything the case computes from, one field a line: a change of any of
            // them is a different case. The resolved path and the timeout are not in it:
            // moving the directory or waiting longer does not change the result.
            std::string key = "kinetri-campaign-case 1\nscene " + spec.scenes[s].path + "\nscene-fnv1a " +
                              spec.scenes[s].content_hash + "\nseed " + (seed ? std::to_string(*seed) : "scene") +
                              "\nnumber " + number + "\nmode " + mode_name(mode) + "\nmax_events " +
                              (spec.args.max_events ? std::to_string(*spec.args.max_events) : "none") + "\nuntil " +
                              (spec.args.until ? shortest(*spec.args.until) : "none") + "\nrepeat " +
                              std::to_string(r) + "\n";
            c.id = fnv1a_hex(key);
            out.push_back(std::move(c));
          }
  return out;
}

std::vector<std::string> case_argv(const Spec& spec, const Case& c, const std::filesystem::path& case_dir) {
  // run writes DIR/summary.json; verify writes its report where --report says: the
  // case's summary.json, so the runner reads either the same way.
  std::vector<std::string> a = {"kinetri", mode_name(c.mode), spec.scenes[c.scene].file.string(), "--number", c.number};
  if (c.mode == Mode::verify) a.insert(a.end(), {"--report", (case_dir / "summary.json").string(), "--quiet"});
  else a.insert(a.end(), {"--out", case_dir.string(), "--quiet"});
  if (c.seed) a.insert(a.end(), {"--seed", std::to_string(*c.seed)});
  if (spec.args.max_events) a.insert(a.end(), {"--max-events", std::to_string(*spec.args.max_events)});
  if (spec.args.until) a.insert(a.end(), {"--until", shortest(*spec.args.until)});
  return a;
}

nlohmann::json case_fields(const Spec& spec, const Case& c) {
  json args = json::object();
  if (spec.args.max_events) args["max_events"] = *spec.args.max_events;
  if (spec.args.until) args["until"] = *spec.args.until;
  return {{"id", c.id},
          {"scene", spec.scenes[c.scene].path},
          {"seed", c.seed ? json(*c.seed) : json(nullptr)},
          {"number", c.number},
          {"mode", mode_name(c.mode)},
          {"repeat", c.repeat},
          {"args", args}};
}

}  // namespace kinetri::campaign
