// Text for error messages about JSON input, shared by the scene reader and the campaign
// spec reader so that both describe values, types and positions the same way.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace kinetri::scene::json_text {

/// The shortest decimal form of v that reads back as v (%.17g at most).
std::string shortest(double v);

/// Text from a file, safe inside a one-line message: control characters and bytes that
/// are not UTF-8 become \xNN, and anything longer than `max` bytes is cut (at a character
/// boundary) with "...".
std::string printable(std::string_view t, std::size_t max = 40);

/// A JSON value as a message shows it: numbers in shortest form, at most 40 bytes.
std::string show(const nlohmann::json& j);

/// "an object", "a string", "an integer", ... for "must be X (got Y)" messages.
const char* type_name(const nlohmann::json& j);

/// Levenshtein distance, exact when at most 3 (callers suggest names within 2); otherwise
/// some value > 3. Strings whose lengths differ by more than 3 cost nothing, so a 16 MB
/// key is harmless.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// 1-based line and column of byte offset `byte` in text.
std::pair<std::size_t, std::size_t> line_col(std::string_view text, std::size_t byte);

}  // namespace kinetri::scene::json_text
