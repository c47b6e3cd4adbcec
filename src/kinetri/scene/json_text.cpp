#include "kinetri/scene/json_text.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace kinetri::scene::json_text {

using nlohmann::json;

std::string shortest(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  return buf;
}

std::string printable(std::string_view t, std::size_t max) {
  std::string out;
  auto cont = [&](std::size_t i) { return i < t.size() && (static_cast<unsigned char>(t[i]) & 0xc0) == 0x80; };
  for (std::size_t i = 0; i < t.size();) {
    if (out.size() >= max) return out + "...";
    const auto c = static_cast<unsigned char>(t[i]);
    // Length of a well-formed UTF-8 sequence starting here (overlongs and surrogates
    // are not excluded: nlohmann has already refused them in strings and keys).
    const std::size_t n = c < 0x80 ? 1 : (c >= 0xc2 && c < 0xe0) ? 2 : (c >= 0xe0 && c < 0xf0) ? 3
                        : (c >= 0xf0 && c < 0xf5) ? 4 : 0;
    bool ok = n > 0 && i + n <= t.size();
    for (std::size_t k = 1; ok && k < n; ++k) ok = cont(i + k);
    if (ok && !(n == 1 && (c < 0x20 || c == 0x7f))) {
      out.append(t.substr(i, n));
      i += n;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
      ++i;
    }
  }
  return out;
}

std::string show(const json& j) { return printable(j.is_number_float() ? shortest(j.get<double>()) : j.dump(), 40); }

const char* type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "an integer";
    case json::value_t::number_float: return "a number";
    default: return "a value";
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  if (std::max(a.size(), b.size()) - std::min(a.size(), b.size()) > 3) return 4;
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::pair<std::size_t, std::size_t> line_col(std::string_view text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return {line, col};
}

}  // namespace kinetri::scene::json_text
