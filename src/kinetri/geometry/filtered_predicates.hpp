// Filtered double predicates: a semi-static forward error bound decides when it can, and
// an exact evaluation on GMP rationals decides the rest. The sign returned always equals
// the exact sign of the determinant of the input doubles, zeros included. Each predicate
// counts its calls and its exact fallbacks (per thread).
//
// Error bounds: standard model fl(a op b) = (a op b)(1 + d), |d| <= u = 2^-53. Inputs that
// could overflow, or small enough for underflow to matter (range checks, derivation in
// docs/predicates.md), always take the exact path.
#pragma once

#include <cstdint>

#include "kinetri/geometry/predicates.hpp"

namespace kinetri::geometry {

struct FilterStats {
  std::uint64_t orient_calls = 0, orient_exact = 0;
  std::uint64_t power_calls = 0, power_exact = 0;
};

/// This thread's counters.
FilterStats& filter_stats();

/// orient2d on doubles, exact sign.
Sign orient2d_filtered(double ax, double ay, double bx, double by, double cx, double cy);
inline Sign orient2d_filtered(const Disc<double>& a, const Disc<double>& b, const Disc<double>& c) {
  return orient2d_filtered(a.x, a.y, b.x, b.y, c.x, c.y);
}

/// power_test on doubles, exact sign (same sign convention as power_test).
Sign power_test_filtered(const Disc<double>& p, const Disc<double>& q, const Disc<double>& r,
                         const Disc<double>& s);

/// power_test_collinear on doubles, exact sign (always evaluated exactly: rare).
Sign power_test_collinear_filtered(const Disc<double>& p, const Disc<double>& q,
                                   const Disc<double>& t);

/// The exact evaluations the filters fall back on (exposed for tests and benchmarks).
Sign orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy);
Sign power_test_exact(const Disc<double>& p, const Disc<double>& q, const Disc<double>& r,
                      const Disc<double>& s);

}  // namespace kinetri::geometry
