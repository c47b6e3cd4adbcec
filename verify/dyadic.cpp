#include "verify/dyadic.hpp"

#include <array>

namespace kinetri::verify {

namespace {

using Coeffs = std::array<Dyadic, 5>;

int load(const DyPoly& p, Coeffs& c) {
  for (int i = 0; i <= 4; ++i) c[static_cast<std::size_t>(i)] = p[i];
  return p.degree();
}

DyPoly store(const Coeffs& c) {
  DyPoly p;
  for (int i = 4; i >= 0; --i) p.set(i, c[static_cast<std::size_t>(i)]);
  return p;
}

/// In place: c(x) -> c(x + a) for degree n (synthetic division, n(n+1)/2 products).
void shift(Coeffs& c, int n, const Dyadic& a) {
  if (a.is_zero()) return;
  for (int i = 0; i < n; ++i)
    for (int j = n - 1; j >= i; --j) c[static_cast<std::size_t>(j)] += a * c[static_cast<std::size_t>(j + 1)];
}

/// In place: c(x) -> c(x + 1), additions only.
void shift_one(Coeffs& c, int n) {
  for (int i = 0; i < n; ++i)
    for (int j = n - 1; j >= i; --j) c[static_cast<std::size_t>(j)] += c[static_cast<std::size_t>(j + 1)];
}

int variations(const Coeffs& c, int n) {
  int count = 0, last = 0;
  for (int i = 0; i <= n; ++i) {
    const int s = c[static_cast<std::size_t>(i)].sign();
    if (s == 0) continue;
    if (last != 0 && s != last) ++count;
    last = s;
  }
  return count;
}

}  // namespace

DyPoly taylor_shift(const DyPoly& p, const Dyadic& a) {
  Coeffs c;
  const int n = load(p, c);
  if (n <= 0) return p;
  shift(c, n, a);
  return store(c);
}

int descartes_variations(const DyPoly& p, const Dyadic& a, const Dyadic& b) {
  Coeffs c;
  const int n = load(p, c);
  if (n <= 0) return 0;
  // q(x) = p(a + (b - a) x) has the roots of p in (a, b) in (0, 1); then
  // (1 + x)^n q(1 / (1 + x)) = reverse(q)(x + 1) has them in (0, inf).
  shift(c, n, a);
  const Dyadic w = b - a;
  Dyadic wk = w;
  for (int k = 1; k <= n; ++k) {
    c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)] * wk;
    if (k < n) wk = wk * w;
  }
  Coeffs r;
  for (int k = 0; k <= n; ++k) r[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(n - k)];
  shift_one(r, n);
  return variations(r, n);
}

int descartes_variations_from(const DyPoly& p, const Dyadic& a) {
  Coeffs c;
  const int n = load(p, c);
  if (n <= 0) return 0;
  shift(c, n, a);
  return variations(c, n);
}

Sign sign_after_at(const DyPoly& p, const Dyadic& s) { return polynomial::sign_after(p, s); }

polynomial::Polynomial<number::Rational> to_absolute_time(const DyPoly& p, const Dyadic& t0) {
  // p(t - t0) = the Taylor shift of p by -t0.
  const DyPoly q = taylor_shift(p, -t0);
  polynomial::Polynomial<number::Rational> r;
  for (int i = 4; i >= 0; --i) r.set(i, to_rational(q[i]));
  return r;
}

}  // namespace kinetri::verify
