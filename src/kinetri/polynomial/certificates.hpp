// Certificate polynomials of linearly moving discs: the power test of four discs (degree
// <= 4), the orientation of three centres (degree <= 2) and the contact of two discs
// (degree 2). Each equals, at every t and exactly for an exact T, the static predicate's
// determinant (geometry/predicates.hpp) of the discs moved to p + v t; signs are those of
// the static predicates, the engine negates a certificate so that "valid" is positive.
#pragma once

#include "kinetri/polynomial/polynomial.hpp"

namespace kinetri::polynomial {

/// A disc in linear motion: centre (x, y) + (vx, vy) t, radius r (constant).
template <class T>
struct MovingDisc {
  T x, y, vx, vy, r;
};

/// x(t) - x_s(t) and y(t) - y_s(t) of disc a relative to disc s, as degree-1 polynomials.
/// Differences are taken coefficient by coefficient, which for an exact T is the same as
/// subtracting the moved positions.
template <class T>
Polynomial<T> relative_x(const MovingDisc<T>& a, const MovingDisc<T>& s) {
  return Polynomial<T>::linear(a.x - s.x, a.vx - s.vx);
}
template <class T>
Polynomial<T> relative_y(const MovingDisc<T>& a, const MovingDisc<T>& s) {
  return Polynomial<T>::linear(a.y - s.y, a.vy - s.vy);
}

/// A disc as the power test reads it: centre (x, y) + (vx, vy) t, radius r, by reference
/// (callers hold their discs in different structs; see power_coefficients).
template <class T>
struct DiscView {
  const T &x, &y, &vx, &vy, &r;
};

/// The coefficients d[0..4] (low to high) of power_determinant(p(t), q(t), r(t), s(t)): det
/// of the rows (x_i - x_s, y_i - y_s, |.|^2 - (r_i - r_s)(r_i + r_s)) for i = p, q, r. `view`
/// maps a disc of type D to its DiscView<T>. The one expansion of the power test in t:
/// power_polynomial, the engine's flip certificates (kinetic/certificates.hpp) and certified
/// mode's double filter (kinetic/certified.cpp) all call it, so they agree bit for bit (the
/// engine's event sequence depends on every bit; certified mode's rounding analysis is that
/// of these operations). The constant term has exactly the operations of the static
/// power_determinant.
template <class T, class D, class View>
void power_coefficients(const D& p, const D& q, const D& r, const D& s, View view, T d[5]) {
  struct Row {
    T x, u, y, v, z0, z1, z2;  // X = x + u t, Y = y + v t, Z = z0 + z1 t + z2 t^2
  };
  const DiscView<T> o_s = view(s);
  const auto row = [&](const D& disc) {
    const DiscView<T> e = view(disc);
    Row o{e.x - o_s.x, e.vx - o_s.vx, e.y - o_s.y, e.vy - o_s.vy, T(0), T(0), T(0)};
    o.z0 = o.x * o.x + o.y * o.y - (e.r - o_s.r) * (e.r + o_s.r);
    o.z1 = T(2) * (o.x * o.u + o.y * o.v);
    o.z2 = o.u * o.u + o.v * o.v;
    return o;
  };
  const Row a = row(p), b = row(q), c = row(r);
  // X_i * (Y_j Z_k - Y_k Z_j), a degree-4 polynomial, accumulated into d with sign.
  for (int n = 0; n < 5; ++n) d[n] = T(0);
  const auto term = [&d](const Row& i, const Row& j, const Row& k, bool negate) {
    const T m0 = j.y * k.z0 - k.y * j.z0;
    const T m1 = j.y * k.z1 + j.v * k.z0 - k.y * j.z1 - k.v * j.z0;
    const T m2 = j.y * k.z2 + j.v * k.z1 - k.y * j.z2 - k.v * j.z1;
    const T m3 = j.v * k.z2 - k.v * j.z2;
    const T t[5] = {i.x * m0, i.x * m1 + i.u * m0, i.x * m2 + i.u * m1, i.x * m3 + i.u * m2, i.u * m3};
    for (int n = 0; n < 5; ++n) d[n] = negate ? T(d[n] - t[n]) : T(d[n] + t[n]);
  };
  term(a, b, c, false);
  term(b, a, c, true);
  term(c, a, b, false);
}

/// power_determinant(p(t), q(t), r(t), s(t)) as a polynomial (power_coefficients). Positive
/// iff s is strictly inside the power circle of counterclockwise p, q, r (the edge is illegal).
template <class T>
Polynomial<T> power_polynomial(const MovingDisc<T>& p, const MovingDisc<T>& q,
                               const MovingDisc<T>& r, const MovingDisc<T>& s) {
  T d[5];
  power_coefficients(p, q, r, s, [](const MovingDisc<T>& m) { return DiscView<T>{m.x, m.y, m.vx, m.vy, m.r}; }, d);
  return Polynomial<T>{d[0], d[1], d[2], d[3], d[4]};
}

/// orient2d's determinant of the moving centres a, b, c: positive when counterclockwise.
template <class T>
Polynomial<T> orient_polynomial(const MovingDisc<T>& a, const MovingDisc<T>& b,
                                const MovingDisc<T>& c) {
  return relative_x(b, a) * relative_y(c, a) - relative_y(b, a) * relative_x(c, a);
}

/// |centre_a(t) - centre_b(t)|^2 - (r_a + r_b)^2: positive while the discs are apart,
/// zero at contact, negative when they overlap.
template <class T>
Polynomial<T> contact_polynomial(const MovingDisc<T>& a, const MovingDisc<T>& b) {
  const Polynomial<T> dx = relative_x(a, b), dy = relative_y(a, b);
  const T sigma = a.r + b.r;
  return dx * dx + dy * dy - Polynomial<T>::constant(sigma * sigma);
}

}  // namespace kinetri::polynomial
