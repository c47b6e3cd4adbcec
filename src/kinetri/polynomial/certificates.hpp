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

/// power_determinant(p(t), q(t), r(t), s(t)) as a polynomial: det of the rows
/// (x_i - x_s, y_i - y_s, |.|^2 - (r_i - r_s)(r_i + r_s)) for i = p, q, r. Positive iff s
/// is strictly inside the power circle of counterclockwise p, q, r (the edge is illegal).
template <class T>
Polynomial<T> power_polynomial(const MovingDisc<T>& p, const MovingDisc<T>& q,
                               const MovingDisc<T>& r, const MovingDisc<T>& s) {
  const Polynomial<T> ax = relative_x(p, s), ay = relative_y(p, s);
  const Polynomial<T> bx = relative_x(q, s), by = relative_y(q, s);
  const Polynomial<T> cx = relative_x(r, s), cy = relative_y(r, s);
  // Relative weights as (difference) * (sum), as the static predicate does.
  const auto weight = [&s](const MovingDisc<T>& d) {
    return Polynomial<T>::constant((d.r - s.r) * (d.r + s.r));
  };
  const Polynomial<T> az = ax * ax + ay * ay - weight(p);
  const Polynomial<T> bz = bx * bx + by * by - weight(q);
  const Polynomial<T> cz = cx * cx + cy * cy - weight(r);
  // Cofactor expansion along the first column, the same as power_determinant.
  return ax * (by * cz - cy * bz) - bx * (ay * cz - cy * az) + cx * (ay * bz - by * az);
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
