// The equation-of-state measurements of a run (docs/pressure.md): the compressibility
// factor Z = P A / (N kT) from the collision virial and from the momentum the walls
// take, the collision rate per disc and the mean free time, each with a block-averaged
// standard error. Fed by the engine's impact observer; generic on the number type (the
// sums are kept in T, the results are doubles).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "kinetri/kinetic/engine.hpp"
#include "kinetri/measure/block_average.hpp"
#include "kinetri/number/number_traits.hpp"

namespace kinetri::measure {

/// Henderson's equation of state for hard discs (Mol. Phys. 30, 971, 1975), eta the
/// packing fraction: Z = (1 + eta^2 / 8) / (1 - eta)^2. Good to a fraction of a percent
/// in the fluid up to eta ~ 0.65.
inline double henderson_z(double eta) { return (1 + eta * eta / 8) / ((1 - eta) * (1 - eta)); }

/// kT as equipartition defines it: the translational kinetic energy per disc, KE / N with
/// KE = sum m v^2 / 2, since each of a disc's two translational degrees of freedom carries
/// kT / 2 on average (k = 1: kT in joules). Rotation is
/// left out: without friction it never exchanges energy with translation. The centre of
/// mass motion is not subtracted (the generated gases have zero total momentum).
template <class T>
T translational_kT(const kinetic::Engine<T>& engine) {
  T ke(0);
  for (std::uint32_t i = 0; i < engine.size(); ++i) {
    const kinetic::Vec2<T> v = engine.velocity(i);
    ke += engine.mass(i) * (v.x * v.x + v.y * v.y) / T(2);
  }
  return engine.size() > 0 ? ke / T(static_cast<double>(engine.size())) : T(0);
}

/// Which walls the box has: those normal to x (left and right) and those normal to y
/// (bottom and top). A direction with periodic boundaries has none (docs/periodic.md).
struct Walls {
  bool normal_x = true, normal_y = true;
  /// Their total length in a width x height box (0 on the torus).
  double length(double width, double height) const {
    return (normal_x ? 2 * height : 0.0) + (normal_y ? 2 * width : 0.0);
  }
};

/// The walls of the engine's box.
template <class T>
Walls walls_of(const kinetic::Engine<T>& engine) {
  return {!engine.periodic_x(), !engine.periodic_y()};
}

/// The boundary for summaries: "walls", "periodic" (the torus), "periodic-x" or
/// "periodic-y" (a cylinder: periodic in that direction, walled in the other).
template <class T>
std::string boundary_name(const kinetic::Engine<T>& engine) {
  if (!engine.periodic()) return "walls";
  if (engine.periodic_x() && engine.periodic_y()) return "periodic";
  return engine.periodic_x() ? "periodic-x" : "periodic-y";
}

/// Result of a measurement over the complete blocks of [start, end].
struct PressureResult {
  double kT = 0;
  std::uint32_t discs = 0;
  double area = 0, perimeter = 0;  // perimeter: the length of the walls that exist (0 on the torus)
  double start = 0, block_time = 0, measured_time = 0;  // measured_time = blocks * block_time
  std::size_t blocks = 0;                               // complete blocks
  std::uint64_t collisions = 0, wall_impacts = 0;       // in the complete blocks
  /// 1 + sum r_ij . dp_ij / (2 N kT t): the collision virial over the box area A.
  BlockEstimate z;
  /// P_wall A / (N kT), P_wall = sum |dp_wall| / (perimeter t): the walls' momentum flux
  /// (NaN without walls).
  BlockEstimate z_wall;
  /// Disc-disc collisions per disc per second: 2 C / (N t) (each collision has two discs).
  BlockEstimate collision_rate;
  /// 1 / collision_rate: the mean time between two collisions of one disc; its error by
  /// the delta method, collision_rate.error / collision_rate.mean^2.
  double mean_free_time = std::numeric_limits<double>::quiet_NaN();
  double mean_free_time_error = std::numeric_limits<double>::quiet_NaN();
  /// The block means behind z, z_wall and collision_rate, in time order.
  std::vector<double> z_blocks, z_wall_blocks, rate_blocks;
};

template <class T>
class PressureMeter {
 public:
  using Traits = number::NumberTraits<T>;

  /// Measures over [start, end] in `blocks` blocks of equal duration (end > start >= 0,
  /// blocks >= 1) for `discs` discs in a width x height box with the given walls (all four
  /// by default; walls_of(engine) for a periodic box).
  PressureMeter(double start, double end, std::uint32_t blocks, std::uint32_t discs, double width,
                double height, Walls walls = {})
      : start_(start), block_time_((end - start) / blocks), blocks_(blocks), discs_(discs), width_(width),
        height_(height), walls_(walls), virial_(blocks, T(0)), wall_(blocks, T(0)), collisions_(blocks, 0),
        wall_impacts_(blocks, 0) {}

  /// Books one impact into the block that holds its time (impacts outside [start, end)
  /// are ignored: the equilibration period, or past the end).
  void record(const kinetic::ImpactRecord<T>& rec) {
    const double t = Traits::to_double(rec.time);
    if (!(t >= start_)) return;
    const double k = std::floor((t - start_) / block_time_);
    if (!(k < static_cast<double>(blocks_))) return;
    const auto b = static_cast<std::size_t>(k);
    if (rec.wall) {
      // The wall's share of the momentum flux: |dp| along its normal (static walls only;
      // a frictionless impact has no tangential part).
      wall_[b] += Traits::abs(rec.dp.x) + Traits::abs(rec.dp.y);
      ++wall_impacts_[b];
    } else {
      // r_ij . dp_ij, dp_ij the impulse on i from j: > 0 for a repulsive contact.
      virial_[b] += rec.r.x * rec.dp.x + rec.r.y * rec.dp.y;
      ++collisions_[b];
    }
  }

  /// The estimates from the blocks complete at time `now`, for kT per disc (see
  /// translational_kT; constant in the scenes this applies to).
  PressureResult result(double now, double kT) const {
    PressureResult out;
    out.kT = kT;
    out.discs = discs_;
    out.area = width_ * height_;
    out.perimeter = walls_.length(width_, height_);
    out.start = start_;
    out.block_time = block_time_;
    // A block is complete when the clock reached its end (to rounding of start + k dt).
    std::size_t complete = 0;
    while (complete < blocks_ && now >= start_ + (complete + 1) * block_time_ * (1 - 1e-12)) ++complete;
    out.blocks = complete;
    out.measured_time = complete * block_time_;
    const double n = discs_, dt = block_time_;
    std::vector<double>&z = out.z_blocks, &zw = out.z_wall_blocks, &rate = out.rate_blocks;
    z.resize(complete);
    zw.resize(complete);
    rate.resize(complete);
    for (std::size_t b = 0; b < complete; ++b) {
      z[b] = 1 + Traits::to_double(virial_[b]) / (2 * n * kT * dt);
      zw[b] = out.perimeter > 0 ? Traits::to_double(wall_[b]) / (out.perimeter * dt) * out.area / (n * kT)
                                : std::numeric_limits<double>::quiet_NaN();
      rate[b] = 2 * static_cast<double>(collisions_[b]) / (n * dt);
      out.collisions += collisions_[b];
      out.wall_impacts += wall_impacts_[b];
    }
    out.z = block_mean(z);
    out.z_wall = block_mean(zw);
    out.collision_rate = block_mean(rate);
    if (out.collision_rate.mean > 0) {
      out.mean_free_time = 1 / out.collision_rate.mean;
      const double rate = out.collision_rate.mean;
      out.mean_free_time_error = out.collision_rate.error / (rate * rate);
    }
    return out;
  }

 private:
  double start_, block_time_;
  std::uint32_t blocks_, discs_;
  double width_, height_;
  Walls walls_;
  std::vector<T> virial_, wall_;  // per block: sum r . dp, sum |dp_wall|
  std::vector<std::uint64_t> collisions_, wall_impacts_;
};

}  // namespace kinetri::measure
