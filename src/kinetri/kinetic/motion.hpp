// Free flight under uniform gravity, advanced lazily: a disc stores its position and
// velocity at its reference time t_ref and is evaluated at any later time on demand.
// All discs share the gravity g, so relative motion between two free discs is linear
// in time (the free-falling frame): certificates are polynomials in the time since now.
#pragma once

#include "kinetri/number/number_traits.hpp"

namespace kinetri::kinetic {

template <class T>
struct Vec2 {
  T x, y;
};

template <class T>
struct Motion {
  T x, y;    // position at t_ref
  T vx, vy;  // velocity at t_ref
  T t_ref;

  Vec2<T> position_at(const T& t, const Vec2<T>& g) const {
    const T dt = t - t_ref;
    const T half_dt2 = dt * dt / T(2);
    return {x + vx * dt + g.x * half_dt2, y + vy * dt + g.y * half_dt2};
  }
  Vec2<T> velocity_at(const T& t, const Vec2<T>& g) const {
    const T dt = t - t_ref;
    return {vx + g.x * dt, vy + g.y * dt};
  }
  /// Moves the reference to time t (the state is unchanged as a function of time).
  void advance_to(const T& t, const Vec2<T>& g) {
    const Vec2<T> p = position_at(t, g), v = velocity_at(t, g);
    x = p.x;
    y = p.y;
    vx = v.x;
    vy = v.y;
    t_ref = t;
  }
};

/// What the engine stores of a disc: its motion and its radius. A disc's state at now is
/// computed from it at every lookup (two Horner steps), never cached: for double the record is
/// 48 bytes, one cache line (the engine aligns it to 64).
template <class T>
struct FreeDisc {
  Motion<T> motion;
  T r;
};

/// A disc's state at one instant, as certificates see it.
template <class T>
struct MovingDisc {
  Vec2<T> p, v;
  T r;
};

}  // namespace kinetri::kinetic
