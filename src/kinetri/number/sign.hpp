// Sign of a predicate or certificate, and the error thrown when an interval cannot decide.
#pragma once

#include <cstdint>
#include <stdexcept>

namespace kinetri {

enum class Sign : std::int8_t { negative = -1, zero = 0, positive = 1 };

constexpr Sign operator-(Sign s) { return static_cast<Sign>(-static_cast<int>(s)); }
constexpr Sign operator*(Sign a, Sign b) {
  return static_cast<Sign>(static_cast<int>(a) * static_cast<int>(b));
}
constexpr int to_int(Sign s) { return static_cast<int>(s); }
constexpr const char* to_string(Sign s) {
  return s == Sign::negative ? "negative" : s == Sign::zero ? "zero" : "positive";
}

/// Thrown by NumberTraits<Interval>::sign when the interval contains zero and is not {0}.
struct UncertainSign : std::runtime_error {
  UncertainSign() : std::runtime_error("interval sign is uncertain") {}
};

}  // namespace kinetri
