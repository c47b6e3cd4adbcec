// Polynomial<T>: a polynomial of degree <= 4 in t with coefficients in T, stored low to
// high in a fixed array. Invariant: degree() is the index of the highest nonzero
// coefficient (-1 for the zero polynomial) and every coefficient above it is exactly 0,
// so a leading coefficient that cancels to 0 lowers the degree. Certificates of the
// kinetic triangulation are such polynomials (flip <= 4, hull <= 2, contact 2).
#pragma once

#include <array>
#include <initializer_list>
#include <stdexcept>

#include "kinetri/number/number_traits.hpp"

namespace kinetri::polynomial {

template <class T>
class Polynomial {
 public:
  static constexpr int max_degree = 4;

  /// The zero polynomial.
  Polynomial() { coeff_.fill(T(0)); }
  /// Coefficients from low to high: {c0, c1, ...}; at most max_degree + 1 of them.
  Polynomial(std::initializer_list<T> coeffs) {
    if (coeffs.size() > static_cast<std::size_t>(max_degree + 1))
      throw std::length_error("kinetri::polynomial::Polynomial: degree above 4");
    coeff_.fill(T(0));
    int i = 0;
    for (const T& c : coeffs) coeff_[static_cast<std::size_t>(i++)] = c;
    trim();
  }
  /// -Polynomial{d[0], ..., d[4]}, bit for bit (the coefficients above the degree +0, as
  /// operator- leaves them), in one construction: the engine builds its flip certificates
  /// so, about 15 an event, and the braced list, its trim and the negated copy cost more
  /// than the negation.
  static Polynomial negated(const T (&d)[max_degree + 1]) {
    Polynomial r;
    int deg = max_degree;
    while (deg >= 0 && number::sign_of(d[idx(deg)]) == Sign::zero) --deg;
    for (int i = 0; i <= deg; ++i) r.coeff_[idx(i)] = -d[idx(i)];
    r.degree_ = deg;
    return r;
  }
  /// The constant polynomial c.
  static Polynomial constant(const T& c) { return Polynomial{c}; }
  /// The linear polynomial a + b t (a position plus velocity times time).
  static Polynomial linear(const T& a, const T& b) { return Polynomial{a, b}; }

  int degree() const { return degree_; }
  bool is_zero() const { return degree_ < 0; }
  /// Coefficient of t^i (0 for i above the degree).
  const T& operator[](int i) const { return coeff_[static_cast<std::size_t>(i)]; }
  const T& leading() const { return coeff_[static_cast<std::size_t>(degree_ < 0 ? 0 : degree_)]; }
  /// Sets the coefficient of t^i and restores the degree invariant.
  void set(int i, const T& c) {
    if (i < 0 || i > max_degree) throw std::out_of_range("Polynomial::set: index");
    coeff_[static_cast<std::size_t>(i)] = c;
    trim();
  }

  /// Horner evaluation.
  T operator()(const T& t) const {
    if (degree_ < 0) return T(0);
    T acc = coeff_[static_cast<std::size_t>(degree_)];
    for (int i = degree_ - 1; i >= 0; --i) acc = acc * t + coeff_[static_cast<std::size_t>(i)];
    return acc;
  }

  Polynomial derivative() const {
    Polynomial d;
    for (int i = 1; i <= degree_; ++i)
      d.coeff_[static_cast<std::size_t>(i - 1)] = coeff_[static_cast<std::size_t>(i)] * T(i);
    d.trim();
    return d;
  }

  Polynomial operator-() const {
    Polynomial r;
    for (int i = 0; i <= degree_; ++i) r.coeff_[idx(i)] = -coeff_[idx(i)];
    r.degree_ = degree_;
    return r;
  }
  friend Polynomial operator+(const Polynomial& a, const Polynomial& b) {
    Polynomial r;
    for (int i = 0; i <= max_degree; ++i) r.coeff_[idx(i)] = a.coeff_[idx(i)] + b.coeff_[idx(i)];
    r.trim();
    return r;
  }
  friend Polynomial operator-(const Polynomial& a, const Polynomial& b) {
    Polynomial r;
    for (int i = 0; i <= max_degree; ++i) r.coeff_[idx(i)] = a.coeff_[idx(i)] - b.coeff_[idx(i)];
    r.trim();
    return r;
  }
  /// Product; throws std::length_error if the degree would exceed 4 (a certificate
  /// builder bug, not an input condition).
  friend Polynomial operator*(const Polynomial& a, const Polynomial& b) {
    Polynomial r;
    if (a.is_zero() || b.is_zero()) return r;
    if (a.degree_ + b.degree_ > max_degree)
      throw std::length_error("kinetri::polynomial::Polynomial: product degree above 4");
    for (int i = 0; i <= a.degree_; ++i)
      for (int j = 0; j <= b.degree_; ++j)
        r.coeff_[idx(i + j)] = r.coeff_[idx(i + j)] + a.coeff_[idx(i)] * b.coeff_[idx(j)];
    r.trim();
    return r;
  }
  friend Polynomial operator*(const T& s, const Polynomial& p) {
    Polynomial r;
    for (int i = 0; i <= p.degree_; ++i) r.coeff_[idx(i)] = s * p.coeff_[idx(i)];
    r.trim();
    return r;
  }
  friend bool operator==(const Polynomial& a, const Polynomial& b) {
    if (a.degree_ != b.degree_) return false;
    for (int i = 0; i <= a.degree_; ++i)
      if (!(a.coeff_[idx(i)] == b.coeff_[idx(i)])) return false;
    return true;
  }

 private:
  static constexpr std::size_t idx(int i) { return static_cast<std::size_t>(i); }
  void trim() {
    degree_ = max_degree;
    while (degree_ >= 0 && number::sign_of(coeff_[idx(degree_)]) == Sign::zero) --degree_;
  }

  std::array<T, max_degree + 1> coeff_;
  int degree_ = -1;
};

/// Sign of p just after t0: the sign of the first nonzero derivative p^(k)(t0), k >= 0
/// (Taylor's theorem). Exact for an exact T; zero only for the zero polynomial.
template <class T>
Sign sign_after(const Polynomial<T>& p, const T& t0) {
  Polynomial<T> d = p;
  while (!d.is_zero()) {
    const Sign s = number::sign_of(d(t0));
    if (s != Sign::zero) return s;
    d = d.derivative();
  }
  return Sign::zero;
}

/// Sign of p just before t0: p^(k)(t0) times (-1)^k for the first nonzero derivative.
template <class T>
Sign sign_before(const Polynomial<T>& p, const T& t0) {
  Polynomial<T> d = p;
  bool odd = false;
  while (!d.is_zero()) {
    const Sign s = number::sign_of(d(t0));
    if (s != Sign::zero) return odd ? -s : s;
    d = d.derivative();
    odd = !odd;
  }
  return Sign::zero;
}

}  // namespace kinetri::polynomial
