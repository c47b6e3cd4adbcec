// Campaign specifications (docs/campaigns.md): which scenes, seeds, number types and modes
// to run, with which arguments, how many times. A spec expands to cases in a fixed order,
// and each case has an id that depends only on what the case computes (scene text, seed,
// number type, mode, arguments, repeat), so a campaign can be resumed, extended and
// split across processes without any process having to agree on anything but the spec.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinetri/scene/result.hpp"

namespace kinetri::campaign {

inline constexpr int kSpecFormatVersion = 1;
inline constexpr unsigned kMaxRepeat = 10000;

enum class Mode { run, verify };
const char* mode_name(Mode m);

struct SceneEntry {
  std::string path;             // as written in the spec (part of the case id)
  std::filesystem::path file;   // resolved: a relative path is relative to the spec's directory
  std::string content_hash;     // FNV-1a 64 of the file's bytes (part of the case id)
};

/// Passed to every case's subprocess. At least one is set (a run needs an end).
struct CaseArgs {
  std::optional<std::uint64_t> max_events;
  std::optional<double> until;
};

struct Spec {
  std::string file;  // as given, for messages
  std::string name, description;
  std::vector<SceneEntry> scenes;
  std::vector<std::optional<std::uint64_t>> seeds;  // {nullopt}: each scene's own seed
  std::vector<std::string> numbers;
  std::vector<Mode> modes;
  CaseArgs args;
  unsigned repeat = 1;
  std::optional<double> timeout;  // seconds per case; the command line's --timeout wins
};

/// One subprocess of a campaign: index is the position in expand()'s order (scenes, then
/// seeds, numbers, modes, repeats, the last varying fastest).
struct Case {
  std::size_t index = 0;
  std::string id;  // 16 hex digits
  std::size_t scene = 0;
  std::optional<std::uint64_t> seed;
  std::string number;
  Mode mode = Mode::run;
  unsigned repeat = 0;
};

/// Whether a number type name is known (the command passes its dispatcher's test).
using NumberCheck = std::function<bool(const std::string&)>;

/// Reads and validates a spec. Every scene must exist and pass the scene reader (with its
/// own seed); errors are "FILE: JSON-PATH: message" like the scene reader's.
scene::Result<Spec> read_spec(const std::filesystem::path& file, const NumberCheck& known_number,
                              const std::string& number_names);

/// The same from text in memory: `file` names it in messages, relative scene paths are
/// resolved against `base_dir`.
scene::Result<Spec> parse_spec(std::string_view text, const std::string& file, const std::filesystem::path& base_dir,
                               const NumberCheck& known_number, const std::string& number_names);

std::vector<Case> expand(const Spec& spec);

/// FNV-1a 64 of `bytes` as 16 hex digits.
std::string fnv1a_hex(std::string_view bytes);

/// Shortest decimal that reads back as the same double.
std::string shortest(double v);

/// argv of the case's subprocess (argv[0] = "kinetri"): `kinetri MODE SCENE --number N
/// --out CASE_DIR --quiet [--seed S] [--max-events M] [--until T]`.
std::vector<std::string> case_argv(const Spec& spec, const Case& c, const std::filesystem::path& case_dir);

/// The fields that identify a case in its records: id, scene, seed (null: the scene's
/// own), number, mode, repeat, args.
nlohmann::json case_fields(const Spec& spec, const Case& c);

}  // namespace kinetri::campaign
