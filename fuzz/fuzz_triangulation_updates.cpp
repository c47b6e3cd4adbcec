// Fuzz target: triangulation updates. The bytes decode into 3..24 discs (grids, rings of
// exactly cocircular centres, duplicate centres, exactly touching 3-4-5 pairs, nudged
// near-touching pairs, collinear runs, radius ratios up to 65280, units 2^-32..2^8),
// the overlapping ones skipped or shrunk (decided exactly), plus velocities, gravity and
// restitution. Static part: build_incremental (Hilbert order, input order, a byte-chosen
// order, byte-chosen subsets) and build_sweep must be valid by exact predicates and agree
// with CGAL's Regular_triangulation_2 (exactly in input order, where both apply CGAL's
// rules; in any order when the triangulation is unique). Kinetic part: Engine<double>
// under byte-chosen operations (step, run a few events, jump the clock); after each,
// Tds::is_valid, exact regularity at check_time() and every touching pair an edge.
// A violation in double is re-run in Engine<Mpfr> at 256 bits: if mpfr-256 also fails,
// or double does not repair it within a few events, it aborts; otherwise it is counted
// as a double rounding finding (docs/fuzzing.md).
#include <algorithm>
#include <bit>
#include <numeric>
#include <optional>
#include <type_traits>
#include <vector>

#include "fuzz/cgal_fast_oracle.hpp"
#include "fuzz/engine_checks.hpp"
#include "fuzz/fuzz_support.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/scene/exact_checks.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "verify/cgal_oracle.hpp"
#include "verify/exact_roots.hpp"

namespace kinetri::fuzz {
namespace {

using geometry::Disc;
using triangulation::BuildResult;
using triangulation::HalfEdge;
using triangulation::kInfinite;
using triangulation::Tds;
using triangulation::VertexId;
using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

struct Input {
  std::vector<Disc<double>> raw;   // as decoded: may overlap, repeat centres
  std::vector<Disc<double>> discs; // non-overlapping, inside the box
  std::vector<kinetic::DiscInit> init;
  kinetic::EngineConfig config;
};

std::string show(const std::vector<Disc<double>>& d) {
  std::string s = "[";
  for (const auto& c : d) s += "(" + hex(c.x) + "," + hex(c.y) + "," + hex(c.r) + ")";
  return s + "]";
}

// Caps that keep an input small and an execution ~1 ms (docs/fuzzing.md): small cases are
// where degeneracies are dense, and a night's campaign needs ~1000 executions per second.
// 24 discs still hold a 4x4 grid, a 24-disc ring and every decoder kind; 16 operations
// reach a few dozen events.
constexpr int kMaxDiscs = 24;
constexpr std::size_t kMaxOps = 16;

Input decode(Bytes& in) {
  Input out;
  const int n = in.range(3, kMaxDiscs);
  const double unit = std::ldexp(1.0, in.range(-20, 20) - 12);  // coordinates are multiples
  const int r_grid = in.range(1, 64);   // shared radius (units) of grid discs: cocircular cells
  const int r_ring = in.range(1, 48);   // shared radius of ring discs
  const double vscale = std::ldexp(unit, in.range(0, 16)) / 128;
  std::vector<double> vx, vy;
  // One read per statement: the decoding must not depend on the compiler's evaluation order.
  const auto radius = [&] {
    const double m = in.range(1, 255);
    const int shift = in.range(0, 4);
    return std::ldexp(m, -shift) * in.range(1, 16) * unit;
  };
  for (int i = 0; i < n; ++i) {
    const int kind = in.u8() % 8;
    const std::size_t m = out.raw.size();
    Disc<double> d{};
    switch (m == 0 && kind >= 3 ? 0 : kind) {
      case 0:  // anywhere, in units
        d = {double(in.u16() % 8192) * unit, double(in.u16() % 8192) * unit, radius()};
        break;
      case 1:  // square grid of spacing 128 units
        d = {double(64 + 128 * (in.u8() % 12)) * unit, double(64 + 128 * (in.u8() % 12)) * unit, r_grid * unit};
        break;
      case 2: {  // a ring: rational points of the circle of radius 25 * 16 units
        static constexpr int kDir[][2] = {{25, 0}, {24, 7}, {20, 15}, {15, 20}, {7, 24}, {0, 25}};
        const auto& p = kDir[in.u8() % 6];
        const int q = in.u8() % 4;
        d = {(2048 + 16 * (q & 1 ? -p[0] : p[0])) * unit, (2048 + 16 * (q & 2 ? -p[1] : p[1])) * unit, r_ring * unit};
        break;
      }
      case 3:  // the centre of an earlier disc, another radius
        d = out.raw[in.u8() % m];
        d.r = radius();
        break;
      case 4:
      case 5: {  // touching an earlier disc exactly (3-4-5 offset); kind 5 nudged by ulps
        const Disc<double>& a = out.raw[in.u8() % m];
        const double ra = a.r / unit;  // an integer number of units, or a dyadic fraction
        const double k = std::ceil((ra + 1) / 5) + in.u8() % 8;
        static constexpr int kDir[][2] = {{3, 4}, {4, 3}, {-3, 4}, {-4, 3}, {3, -4}, {4, -3}, {-3, -4}, {-4, -3}, {5, 0}, {0, 5}, {-5, 0}, {0, -5}};
        const auto& dir = kDir[in.u8() % 12];
        d = {a.x + dir[0] * k * unit, a.y + dir[1] * k * unit, (5 * k - ra) * unit};
        if (kind == 5) {
          const int ulps = in.range(-4, 4);
          for (int s = 0; s < std::abs(ulps); ++s) d.x = std::nextafter(d.x, ulps > 0 ? HUGE_VAL : -HUGE_VAL);
        }
        break;
      }
      case 6: {  // on the line of two earlier centres
        const Disc<double>& a = out.raw[in.u8() % m];
        const Disc<double>& b = out.raw[in.u8() % m];
        const double t = in.range(-3, 4);
        d = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), radius()};
        break;
      }
      default: {  // near an earlier disc, full-precision offsets (inexact data)
        const Disc<double>& a = out.raw[in.u8() % m];
        const double s = a.r * 4;
        d = {a.x + s * (double(in.u32()) / 4294967296.0 - 0.5), a.y + s * (double(in.u32()) / 4294967296.0 - 0.5),
             a.r * (0.25 + double(in.u16()) / 65536)};
        break;
      }
    }
    out.raw.push_back(d);
    vx.push_back(static_cast<std::int8_t>(in.u8()) * vscale);
    vy.push_back(static_cast<std::int8_t>(in.u8()) * vscale);
  }
  // Translate into the positive quadrant by a whole number of units (exact for the unit
  // multiples; may round the full-precision kind, which is then just other data).
  double min_x = 0, min_y = 0, r_max = 0;
  for (const auto& d : out.raw) min_x = std::min(min_x, d.x), min_y = std::min(min_y, d.y), r_max = std::max(r_max, d.r);
  const double shift_x = std::ceil((r_max - min_x) / unit) * unit, shift_y = std::ceil((r_max - min_y) / unit) * unit;
  for (auto& d : out.raw) d.x += shift_x, d.y += shift_y;

  // Non-overlapping subset, decided exactly: an overlapping disc is halved up to 3 times.
  double width = 0, height = 0;
  for (std::size_t i = 0; i < out.raw.size(); ++i) {
    Disc<double> d = out.raw[i];
    for (int shrink = 0; shrink < 4; ++shrink, d.r /= 2) {
      bool free = true;
      for (const auto& k : out.discs) free = free && !scene::discs_overlap(d.x, d.y, d.r, k.x, k.y, k.r);
      if (!free) continue;
      out.discs.push_back(d);
      out.init.push_back({d.x, d.y, d.r, 1.0 + (i % 3), vx[i], vy[i]});
      width = std::max(width, d.x + d.r), height = std::max(height, d.y + d.r);
      break;
    }
  }
  // The box: flush with the outermost discs (touching walls) or with a margin.
  const std::uint8_t box = in.u8();
  out.config.width = width + (box & 1 ? 0.0 : 64 * unit);
  out.config.height = height + (box & 2 ? 0.0 : 64 * unit);
  std::erase_if(out.init, [&](const kinetic::DiscInit& d) {
    return !scene::inside_rect(d.x, d.y, d.r, 0, 0, out.config.width, out.config.height);
  });
  const std::uint8_t phys = in.u8();
  if (phys & 1) {
    out.config.gy = -vscale * 64 / unit * unit;  // gravity of the velocity scale per unit time
    // A disc touching the floor at rest would be a resting contact, which the engine refuses
    // by design (docs/physics.md); start it upwards instead (docs/fuzzing.md, finding 6).
    for (kinetic::DiscInit& d : out.init)
      if (d.y - d.r == 0 && d.vy == 0) d.vy = vscale;
  }
  out.config.discs = out.init;
  out.config.restitution = (phys & 1) ? 1.0 : (phys & 2 ? 0.5 : 1.0);
  return out;
}

/// Whether two disc sets hold the same values bit for bit, in the same order.
bool same_values(const std::vector<Disc<double>>& a, const std::vector<Disc<double>>& b) {
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [&](const Disc<double>& p, const Disc<double>& q) {
    return bits(p.x) == bits(q.x) && bits(p.y) == bits(q.y) && bits(p.r) == bits(q.r);
  });
}

Edges finite_edges(const Tds& tds) {
  Edges e;
  e.reserve(3 * tds.vertex_slots());  // at most 3n - 6 edges: one allocation
  tds.for_each_edge([&](HalfEdge h) {
    const VertexId u = tds.origin(h), w = tds.target(h);
    if (u != kInfinite && w != kInfinite) e.emplace_back(std::min(u, w), std::max(u, w));
  });
  std::sort(e.begin(), e.end());
  return e;
}

/// Every edge strictly legal (no co-power-circular quadrilateral, no flat hull vertex):
/// then the regular triangulation of the vertex set is unique.
bool strictly_regular(const Tds& tds, const triangulation::StaticGeometry& g) {
  bool strict = true;
  tds.for_each_edge([&](HalfEdge h) {
    const VertexId a = tds.apex(h), b = tds.apex(tds.twin(h));
    if (a == kInfinite || b == kInfinite) return;  // finite hull edge: always legal
    strict = strict && triangulation::edge_conflict(tds, g, h) == Sign::negative;
  });
  return strict;
}

/// The context of a failure message, formatted only when a check fails (formatting every
/// disc in hex for every construction was a measurable part of an execution).
struct Context {
  const char* what;
  const std::vector<Disc<double>>& discs;
  friend std::ostream& operator<<(std::ostream& os, const Context& c) { return os << c.what << " on " << show(c.discs); }
};

void check_touching_edges(const std::vector<Disc<double>>& discs, const Edges& edges, const Context& ctx);

/// One static construction on `discs`, checked against `cgal`, CGAL's answer for exactly
/// these discs in input order (`cgal_oracle(discs)`, computed once per disc set by the
/// caller: it depends on the discs only, not on the construction under test).
/// `tds` is scratch space shared by the constructions of one input: both builders clear it
/// first (Tds::clear keeps the vectors' capacity), so its earlier content does not matter,
/// and the later constructions reuse its storage instead of growing new vectors.
void check_static(Tds& tds, const std::vector<Disc<double>>& discs, const verify::OracleTriangulation& cgal,
                  const std::vector<VertexId>& order, bool sweep, const char* what, bool non_overlapping = false) {
  const triangulation::StaticGeometry g(discs);
  const BuildResult built = sweep ? triangulation::build_sweep(tds, g) : triangulation::build_incremental(tds, g, order);
  const Context ctx{what, discs};
  if (sweep && !built.ok) {
    // The sweep has no way to hide a disc: it must fail exactly when some disc is
    // redundant or two centres coincide, and then say why.
    KINETRI_FUZZ_CHECK(!built.error.empty(), "sweep failed without a message: " << ctx);
    KINETRI_FUZZ_CHECK(!cgal.hidden.empty(), "sweep failed (" << built.error << ") though CGAL hides nothing: " << ctx);
    return;
  }
  KINETRI_FUZZ_CHECK(built.ok, "build failed: " << built.error << ": " << ctx);
  if (built.dimension < 2 || cgal.dimension < 2) {
    KINETRI_FUZZ_CHECK(built.dimension == cgal.dimension,
                       "dimension " << built.dimension << " vs CGAL " << cgal.dimension << ": " << ctx);
    return;
  }
  // Checked without a message stream first (constructing one per check cost more than
  // the combinatorial check), and again with one to say why when a check fails.
  const auto why = [&](auto&& check) {
    std::ostringstream out;
    check(&out);
    return out.str();
  };
  // triangulation::is_valid runs Tds::is_valid first: one call checks both; a failure is
  // told apart afterwards (combinatorics or regularity) for the message.
  if (!triangulation::is_valid(tds, g)) {
    KINETRI_FUZZ_CHECK(tds.is_valid(),
                       "Tds::is_valid: " << why([&](std::ostream* o) { tds.is_valid(o); }) << ": " << ctx);
    KINETRI_FUZZ_CHECK(false, "not regular: " << why([&](std::ostream* o) { triangulation::is_valid(tds, g, o); })
                                              << ": " << ctx);
  }
  const Edges edges = finite_edges(tds);
  if (non_overlapping) check_touching_edges(discs, edges, ctx);
  const bool input_order = !sweep && !order.empty() && std::is_sorted(order.begin(), order.end());
  if (input_order) {
    // Same insertion order and CGAL's tie rules: the same triangulation, ties included.
    KINETRI_FUZZ_CHECK(built.hidden == cgal.hidden, "hidden set differs from CGAL's: " << ctx);
    KINETRI_FUZZ_CHECK(edges == cgal.edges, "edges differ from CGAL's (input order): " << ctx);
  } else if (built.hidden.empty() && cgal.hidden.empty() && strictly_regular(tds, g)) {
    KINETRI_FUZZ_CHECK(edges == cgal.edges, "edges differ from CGAL's (unique triangulation): " << ctx);
  }
}

/// Every exactly touching pair of (non-overlapping) discs is an edge of the triangulation.
void check_touching_edges(const std::vector<Disc<double>>& discs, const Edges& edges, const Context& ctx) {
  using number::Rational;
  for (std::uint32_t i = 0; i < discs.size(); ++i)
    for (std::uint32_t j = i + 1; j < discs.size(); ++j) {
      const auto& a = discs[i];
      const auto& b = discs[j];
      // Not touching for certain when the double values differ by far more than their
      // rounding (each of d2 and s2 is within 4 ulps of its exact value; no overflow or
      // underflow in the checked range); else the rationals decide.
      const double fx = a.x - b.x, fy = a.y - b.y, fs = a.r + b.r;
      const double d2 = fx * fx + fy * fy, s2 = fs * fs;
      if (std::isfinite(d2 + s2) && d2 + s2 > 0x1p-900 && std::fabs(d2 - s2) > 0x1p-40 * (d2 + s2)) continue;
      const Rational dx = verify::to_rational(a.x) - verify::to_rational(b.x);
      const Rational dy = verify::to_rational(a.y) - verify::to_rational(b.y);
      const Rational s = verify::to_rational(a.r) + verify::to_rational(b.r);
      if (dx * dx + dy * dy != s * s) continue;
      KINETRI_FUZZ_CHECK(std::binary_search(edges.begin(), edges.end(), std::make_pair(i, j)),
                         "touching discs " << i << " and " << j << " share no edge: " << ctx);
    }
}

/// The invariants of a running engine at its check time; the first problem on *why.
template <class T>
bool engine_ok(const kinetic::Engine<T>& e, std::string* why) {
  if (!e.error().empty()) {
    *why = "engine error: " + e.error();
    return false;
  }
  const T t = e.check_time();
  if (!(t > e.now())) return true;  // a cluster of simultaneous events: checked after it
  // The checks run without a message stream first (a stream per check costs more than the
  // combinatorial check), and again with one to say why when they fail.
  const auto tds_invalid = [&] {
    if (e.tds().is_valid()) return false;
    std::ostringstream out;
    e.tds().is_valid(&out);
    *why = "Tds::is_valid: " + out.str();
    return true;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bad;
  if constexpr (std::is_same_v<T, double>) {
    // The engine's exact observers' verdicts, rationals only where intervals cannot decide
    // (fuzz/engine_checks.hpp).
    // fuzz::triangulation_is_valid is triangulation::is_valid over g when the scene is not
    // periodic and has a triangulation, and that runs Tds::is_valid first; otherwise
    // (periodic, or no triangulation yet) Tds::is_valid is checked here.
    if ((e.periodic() || !e.has_triangulation()) && tds_invalid()) return false;
    const MotionGeometry g(e, t);
    if (!fuzz::triangulation_is_valid(e, g, t, nullptr)) {
      if (tds_invalid()) return false;
      std::ostringstream out;
      fuzz::triangulation_is_valid(e, g, t, &out);
      *why = "not regular at check_time: " + out.str();
      return false;
    }
    contact_edges_ok(e, g, t, &bad);
  } else {
    if (tds_invalid()) return false;
    if (!e.triangulation_is_valid(nullptr, t)) {
      std::ostringstream out;
      e.triangulation_is_valid(&out, t);
      *why = "not regular at check_time: " + out.str();
      return false;
    }
    bad = e.contact_edge_violations(0.0, t);
  }
  if (!bad.empty()) {
    *why = "touching pair " + std::to_string(bad[0].first) + "-" + std::to_string(bad[0].second) + " is no edge";
    return false;
  }
  return true;
}

struct EngineRun {
  int checks = 0;
  int first_bad = -1;      // index of the first failed check
  bool ends_valid = true;  // the last check (after the repair window) passed
  std::string why;
  bool unsupported = false;
};

/// Runs the operations encoded in `ops` on Engine<T>, checking after each; after a
/// violation, up to `repair_events` further events are run to see whether it heals.
template <class T>
EngineRun run_engine(const kinetic::EngineConfig& config, const std::vector<std::uint8_t>& ops, int repair_events) {
  EngineRun r;
  std::optional<kinetic::Engine<T>> engine;
  try {
    engine.emplace(config);
  } catch (const kinetic::UnsupportedScene& ex) {
    r.unsupported = true;
    r.why = ex.what();
    return r;
  }
  kinetic::Engine<T>& e = *engine;
  using Tr = number::NumberTraits<T>;
  const auto check = [&] {
    std::string why;
    const bool ok = engine_ok(e, &why);
    if (!ok && r.first_bad < 0) r.first_bad = r.checks, r.why = why;
    r.ends_valid = ok;
    ++r.checks;
  };
  check();
  // The time scale of the scene: a box crossing at unit speed is width / vmax.
  double vmax = 0;
  for (const auto& d : config.discs) vmax = std::max({vmax, std::fabs(d.vx), std::fabs(d.vy)});
  const double tscale = vmax > 0 ? config.width / vmax : 1.0;
  for (std::size_t k = 0; k + 1 < ops.size(); k += 2) {
    const std::uint8_t op = ops[k], arg = ops[k + 1];
    switch (op % 3) {
      case 0: e.step(Tr::from_double(HUGE_VAL)); break;
      case 1: e.run(Tr::to_double(e.now()) + tscale * std::ldexp(1.0, -(arg % 24)), 1 + arg % 8); break;
      default: {  // jump the clock by a fraction (1/2^k, k = 0..7) of the wait for the next event
        const std::optional<T> next = e.next_event_time();
        const T dt = next ? T((*next - e.now()) * T(std::ldexp(1.0, -(arg % 8)))) : T(tscale);
        e.run(Tr::to_double(T(e.now() + dt)), 64);
        break;
      }
    }
    check();
    if (!e.error().empty()) break;
  }
  for (int extra = 0; !r.ends_valid && extra < repair_events && e.error().empty(); ++extra) {
    if (!e.step(Tr::from_double(HUGE_VAL))) break;
    check();
  }
  return r;
}

std::uint64_t rounding_findings = 0;

void check_engine(const Input& input, const std::vector<std::uint8_t>& ops) {
  const EngineRun d = run_engine<double>(input.config, ops, 16);
  if (d.unsupported) {
    KINETRI_FUZZ_CHECK(false, "engine rejected a non-overlapping scene: " << d.why << ": " << show(input.discs));
  }
  if (d.first_bad < 0) return;
  number::set_mpfr_bits(256);
  const EngineRun m = run_engine<number::Mpfr>(input.config, ops, 16);
  KINETRI_FUZZ_CHECK(m.first_bad < 0, "engine violation also in mpfr-256 (check " << m.first_bad << "): " << m.why
                                                                                << "; double: " << d.why << ": " << show(input.discs));
  KINETRI_FUZZ_CHECK(d.ends_valid, "double violation not repaired within 16 events (mpfr-256 is fine): " << d.why
                                                                                                    << ": " << show(input.discs));
  // Transient in double, right in mpfr-256: a rounding decision (docs/fuzzing.md).
  if (rounding_findings++ < 3)
    std::fprintf(stderr, "[fuzz_triangulation_updates] double rounding finding (transient, mpfr-256 fine): %s\n",
                 d.why.c_str());
}

}  // namespace

int kinetri_fuzz_triangulation_updates(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const Input input = decode(in);
  const std::uint8_t what = in.u8();
  if (std::getenv("KINETRI_FUZZ_VERBOSE")) {  // for reports: the decoded scene
    std::fprintf(stderr, "box %a x %a, gy %a, e %g, %zu raw discs, %zu kept\n", input.config.width,
                 input.config.height, input.config.gy, input.config.restitution, input.raw.size(),
                 input.config.discs.size());
    for (const auto& d : input.config.discs)
      std::fprintf(stderr, "  {%a, %a, %a, %g, %a, %a},\n", d.x, d.y, d.r, d.mass, d.vx, d.vy);
  }

  // Static constructions.
  std::vector<VertexId> identity(input.raw.size());
  std::iota(identity.begin(), identity.end(), 0u);
  // CGAL's answer (Epeck's, cgal_fast_oracle.hpp) once per disc set: the raw set's also
  // serves the non-overlapping set when nothing was skipped or shrunk (the same values).
  const verify::OracleTriangulation cgal_raw = cgal_oracle(input.raw);
  Tds tds;  // scratch for every static construction (check_static)
  // When nothing was skipped or shrunk, the non-overlapping set is the raw set value for
  // value, and build_incremental in Hilbert order is a function of the values alone (its
  // walk's generator is seeded per call): the non-overlapping Hilbert build would be this
  // build again, so this one also takes its touching-pair check.
  const bool same = input.discs.size() >= 3 && same_values(input.discs, input.raw);
  check_static(tds, input.raw, cgal_raw, {}, false,
               same ? "incremental, Hilbert order, raw discs (= non-overlapping)" : "incremental, Hilbert order, raw discs",
               same);
  check_static(tds, input.raw, cgal_raw, identity, false, "incremental, input order, raw discs");
  if (input.discs.size() >= 3) {
    std::optional<verify::OracleTriangulation> own;
    if (!same) own.emplace(cgal_oracle(input.discs));
    const verify::OracleTriangulation& cgal = same ? cgal_raw : *own;
    if (!same) check_static(tds, input.discs, cgal, {}, false, "incremental, non-overlapping", true);
    check_static(tds, input.discs, cgal, {}, true, "sweep, non-overlapping", true);
    if (what & 1) {  // a byte-chosen insertion order
      std::vector<VertexId> order(input.discs.size());
      std::iota(order.begin(), order.end(), 0u);
      for (std::size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[in.u8() % (i + 1)]);
      check_static(tds, input.discs, cgal, order, false, "incremental, byte order, non-overlapping", true);
    }
    if (what & 2) {  // rebuild of a byte-chosen subset, as after removals and insertions
      std::vector<Disc<double>> subset;
      for (const auto& d : input.raw)
        if (in.u8() & 1) subset.push_back(d);
      std::vector<VertexId> ids(subset.size());
      std::iota(ids.begin(), ids.end(), 0u);
      const verify::OracleTriangulation cgal_subset = cgal_oracle(subset);
      check_static(tds, subset, cgal_subset, ids, false, "incremental, input order, subset");
      check_static(tds, subset, cgal_subset, {}, false, "incremental, Hilbert order, subset");
    }
  }

  // Kinetic operations: the rest of the bytes, two per operation, at most kMaxOps.
  std::vector<std::uint8_t> ops;
  while (!in.empty() && ops.size() < 2 * kMaxOps) ops.push_back(in.u8());
  if (!(what & 4)) check_engine(input, ops);
  return 0;
}

}  // namespace kinetri::fuzz

KINETRI_FUZZ_ENTRY(kinetri::fuzz::kinetri_fuzz_triangulation_updates)
