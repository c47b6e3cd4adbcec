// IntervalShadow: follows a double run with MPFI intervals that provably enclose the
// exact (real-number) trajectory of the same scene, and reports how wide each disc's
// position enclosure grows over time and the horizon after which the arithmetic no
// longer determines the trajectory.
//
// The shadow takes the double run's sequence of impacts (which discs, which wall, in
// which order) and recomputes each impact in interval arithmetic from its own state: the
// contact time as an enclosure of the exact root of the contact equation, the positions
// at that time, and the velocities (and spins) after the impact law. Flips change no
// trajectory and are skipped. Every decision the impact needs (approaching or not, the
// friction branch and direction, the TC model's "recent impact", the order of two impacts
// of one disc) is taken by the sign of an interval; the first one an interval cannot
// decide is the horizon: from there on the exact trajectory may differ from the double
// run's in kind, not just by rounding. Intervals overestimate (each impact re-references
// a disc at an uncertain time), so the horizon is a rigorous lower bound.
//
// On the torus (periodic boundaries) a collision is with the partner's image the engine
// used (the edge's lattice offset), shifted exactly by the periods in intervals.
//
// Scope (docs/verifier.md): static walls and walls sliding along themselves; a wall
// moving along its normal ends the shadow (its contact root is not enclosed here). The
// shadow trusts the double run's set of impacts; that no certificate root was missed is
// what `kinetri verify` checks.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/number/types.hpp"

namespace kinetri::verify {

/// Position enclosure widths over all discs at one time.
struct WidthSample {
  double time = 0;
  std::uint64_t event = 0;   // events of the double run processed so far
  double max_width = 0;      // widest position enclosure (max of x and y widths), metres
  double median_width = 0;
  std::uint32_t widest = 0;  // the disc with the widest enclosure
};

struct HorizonReport {
  unsigned bits_requested = 0;
  unsigned bits = 0;  // obtained: Boost sets MPFR precision in decimal digits (53 requested: 55)
  std::size_t discs = 0;
  std::uint64_t events = 0;    // events of the double run observed
  std::uint64_t impacts = 0;   // disc-disc and disc-wall impacts recomputed in intervals
  double sim_time = 0;         // the double run's time at the end of observation
  bool reached = false;        // the horizon was reached (else determined throughout)
  double horizon_time = 0;     // the double run's time of the undetermined impact
  std::uint64_t horizon_event = 0;
  std::string horizon_kind;    // disc_disc or disc_wall
  std::vector<std::uint32_t> horizon_discs;
  std::string horizon_reason;
  /// Impacts whose double time lies outside the enclosure of the exact time: the double
  /// run has left the exact trajectory by more than the enclosure's width.
  std::uint64_t double_outside = 0;
  double worst_outside = 0;    // the largest distance of a double time outside its enclosure, seconds
  double max_time_width = 0;   // widest contact-time enclosure seen, seconds
  std::vector<WidthSample> samples;
  std::vector<double> final_width;  // per disc, at sim_time (or at the horizon)
  std::string stop_reason;          // why the double run stopped (horizon_run)

  nlohmann::json to_json() const;
};

class IntervalShadow {
 public:
  using I = number::Interval;

  /// Starts from the engine's state now (normally t = 0). Sets the MPFR/MPFI precision to
  /// `bits` (>= 53, so that every double converts exactly). Throws std::invalid_argument
  /// for bits below 53.
  IntervalShadow(const kinetic::Engine<double>& engine, unsigned bits);

  /// Call after every event of the double run (an EventObserver). After the horizon it
  /// only counts events.
  void observe(const kinetic::Engine<double>& engine, const kinetic::Event<double>& event);

  /// Records the widths of all position enclosures at time t (>= the last impact).
  void sample(double t, std::uint64_t events);

  bool following() const { return !report_.reached; }
  const HorizonReport& report() const { return report_; }
  /// Drops every other sample (the first is kept): horizon_run's bounded sampling.
  void decimate();
  /// Closes the report at time t: the final widths.
  void finish(double t);

  /// The enclosure of disc i's position at time t (for tests).
  kinetic::Vec2<I> position(std::uint32_t i, double t) const;

 private:
  struct State {
    kinetic::Motion<I> motion;  // reference time t_ref is a point (a double time)
    I w;                        // angular velocity (friction only)
    std::optional<I> last;      // enclosure of the last impact's time
  };
  struct LawI {
    I e, mu, beta0;
  };

  /// `cell`: the lattice cell of j's image relative to i (periodic boundaries), else 0.
  bool disc_disc(std::uint32_t i, std::uint32_t j, double t, const triangulation::Cell& cell);
  bool disc_wall(std::uint32_t i, std::uint32_t k, double t);
  /// Checks the time enclosure against disc i's last impact (order) and against the double
  /// time (outside), and records it.
  bool accept_time(const I& tau, double t, std::uint32_t i, std::optional<std::uint32_t> j);
  /// The impact law for discs i and j (a wall: j = wall, wall = true), after the TC model,
  /// decided in intervals; nullopt (with the horizon set) when undecidable.
  std::optional<LawI> law(std::uint32_t i, std::uint32_t j, bool wall, const I& tau);
  void horizon(const std::string& reason);
  double width(std::uint32_t i, double t) const;

  std::vector<State> s_;
  std::vector<I> r_, m_;
  kinetic::Vec2<I> g_;
  I width_, height_;
  I period_x_, period_y_;  // the torus's periods (a cylinder's walled one padded): image shifts
  kinetic::EngineConfig config_;
  std::uint32_t materials_ = 1;
  bool friction_ = false;
  double tc_ = 0;
  I pi_;
  std::string kind_;  // of the event being processed
  std::vector<std::uint32_t> discs_;
  std::uint64_t events_ = 0;
  double now_ = 0;
  HorizonReport report_;
};

struct HorizonRunSpec {
  unsigned bits = 53;
  double until = 1e300;
  std::uint64_t max_events = 1'000'000;
  std::size_t samples = 100;   // width samples kept: between samples and 2 * samples
  bool stop_at_horizon = true;  // the double run stops where the shadow must
};

/// Runs the scene in double with an IntervalShadow observing every event.
HorizonReport horizon_run(const kinetic::EngineConfig& config, const HorizonRunSpec& spec);

}  // namespace kinetri::verify
