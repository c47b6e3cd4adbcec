// Maps a CLI number name (double, certified, long-double, float128, mpfr-BITS) to a call
// of a generic function with that number type. Unknown names are bad input (exit 2).
// "certified" runs on double with EngineConfig::certified set (is_certified_number): the
// callee sets the flag in the engine's configuration.
#pragma once

#include <optional>
#include <string>

#include "kinetri/number/number_traits.hpp"

namespace kinetri::cli {

inline const char* kNumberNames = "double, certified, long-double, float128, mpfr-BITS (e.g. mpfr-256)";

/// Whether the name selects certified mode: double arithmetic whose decisions are the
/// exact ones (kinetic::EngineConfig::certified, docs/certified.md).
inline bool is_certified_number(const std::string& name) { return name == "certified"; }

/// Calls f.template operator()<T>() for the named type; returns nullopt for an unknown
/// name. For mpfr-BITS it first sets the MPFR precision; "certified" calls it with double.
template <class F>
auto with_number_type(const std::string& name, F&& f) -> std::optional<decltype(f.template operator()<double>())> {
  if (name == "double" || is_certified_number(name)) return f.template operator()<double>();
  if (name == "long-double") return f.template operator()<long double>();
  if (name == "float128") return f.template operator()<number::Float128>();
  if (name.rfind("mpfr-", 0) == 0) {
    const std::string bits = name.substr(5);
    if (bits.empty() || bits.size() > 6 || bits.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    const unsigned b = static_cast<unsigned>(std::stoul(bits));
    if (b < 53 || b > 100000) return std::nullopt;  // below 53 bits the input doubles would round
    number::set_mpfr_bits(b);
    return f.template operator()<number::Mpfr>();
  }
  return std::nullopt;
}

}  // namespace kinetri::cli
