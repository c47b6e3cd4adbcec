#include "verify/filter.hpp"

namespace kinetri::verify {

namespace {

/// Sign of p just after 0 when every coefficient up to the first nonzero one is certain.
bool sign_after_zero(const AePoly& p, int& s) {
  for (int k = 0; k <= 4; ++k) {
    const int t = certain_sign(p[k]);
    if (t == 2) return false;
    if (t != 0) {
      s = t;
      return true;
    }
  }
  s = 0;
  return true;
}

/// The exact semantics (slot_check's resolve) when the filter can decide them.
bool resolve_ae(const AeComponent& c, Resolved& r) {
  const AePoly& p = c.poly;
  int s = 0;
  switch (c.mode) {
    case Mode::first_failure:
      if (!sign_after_zero(p, s)) return false;
      r = s == 0 ? Resolved::never : s < 0 ? Resolved::now : Resolved::first_failure;
      return true;
    case Mode::after_turning_valid:
      if (!sign_after_zero(p, s)) return false;
      r = s == 0 ? Resolved::never : s > 0 ? Resolved::first_failure : Resolved::after_turning_valid;
      return true;
    case Mode::contact: {
      const int s1 = certain_sign(p[1]);
      if (s1 == 2) return false;
      if (s1 >= 0) {
        r = Resolved::never;
        return true;
      }
      const int s0 = certain_sign(p[0]);
      if (s0 == 2) return false;
      if (s0 <= 0) {
        r = Resolved::now;
        return true;
      }
      const int sd = certain_sign(p[1] * p[1] - Ae(4.0) * p[2] * p[0]);
      if (sd == 2) return false;
      r = sd < 0 ? Resolved::never : sd == 0 ? Resolved::contact_double : Resolved::contact_root;
      return true;
    }
    case Mode::wall: {
      if (p.is_zero()) {
        r = Resolved::never;
        return true;
      }
      const int s0 = certain_sign(p[0]);
      if (s0 == 2) return false;
      if (s0 > 0) {
        r = Resolved::first_failure;
        return true;
      }
      if (!sign_after_zero(p.derivative(), s)) return false;
      r = s < 0 ? Resolved::now : Resolved::after_turning_valid;
      return true;
    }
  }
  return false;
}

/// An upper bound (exact double) of the true value behind an enclosure of a value >= 0.
double upper(const Ae& b) { return (b.v + b.e) * filter_detail::kK; }

/// No firing in [0, s_q] for every s_q in the enclosure b.
bool quiet_until_ae(const AeComponent& c, Resolved r, const Ae& b) {
  const AePoly& p = c.poly;
  const Ae bu(upper(b));
  switch (r) {
    case Resolved::never: return true;
    case Resolved::first_failure: {
      // p(s) >= q(s) = p0 - sum of the negative parts of p_k s^k, decreasing on s >= 0:
      // q(bu) > 0 proves p > 0 on [0, bu] (the engine's own no-root bound, certified).
      Ae q = p[0];
      Ae power(1.0);
      for (int k = 1; k <= 4; ++k) {
        power = power * bu;
        const double lo = p[k].v - p[k].e;
        if (lo < 0) q = q - Ae((p[k].e - p[k].v) * filter_detail::kK) * power;
      }
      return certain_sign(q) == 1;
    }
    case Resolved::contact_root:
    case Resolved::contact_double: {
      // Before the parabola's vertex and still apart at bu: the smaller root is later.
      const Ae value = p[0] + p[1] * bu + p[2] * bu * bu;
      const Ae slope = p[1] + Ae(2.0) * p[2] * bu;
      return certain_sign(value) == 1 && certain_sign(slope) == -1;
    }
    default: return false;
  }
}

bool quiet_forever_ae(const AeComponent& c, Resolved r) {
  if (r == Resolved::never) return true;
  if (r != Resolved::first_failure) return false;
  // Positive just after 0 and no negative coefficient: no positive root (Descartes).
  for (int k = 1; k <= 4; ++k) {
    const int s = certain_sign(c.poly[k]);
    if (s != 0 && s != 1) return false;
  }
  return true;
}

}  // namespace

FilterOutcome filter_slot(const std::vector<AeComponent>& comps, int type, int q, const Ae& s_q,
                          bool s_q_zero) {
  FilterOutcome out;
  std::vector<Resolved> res(comps.size());
  for (std::size_t i = 0; i < comps.size(); ++i)
    if (!resolve_ae(comps[i], res[i])) return out;
  const bool is_event = type == 1;
  const bool at_now = type != 0 && s_q_zero;
  if (is_event && q < 0) return out;
  // Predicates, as in check_slot.
  for (std::size_t i = 0; i < comps.size(); ++i) {
    if (!comps[i].check_predicate || comps[i].mode == Mode::after_turning_valid) continue;
    if (is_event && at_now && static_cast<int>(i) > q) continue;
    const bool engine_now = is_event && at_now && q == static_cast<int>(i);
    ++out.predicates;
    if (engine_now != (res[i] == Resolved::now)) ++out.wrong_signs;
  }
  if (type == 0) {
    for (std::size_t i = 0; i < comps.size(); ++i)
      if (!quiet_forever_ae(comps[i], res[i])) return out;
  } else if (type == 2) {
    for (std::size_t i = 0; i < comps.size(); ++i)
      if (s_q_zero ? res[i] == Resolved::now : !quiet_until_ae(comps[i], res[i], s_q)) return out;
  } else {
    for (std::size_t i = 0; i < comps.size(); ++i) {
      if (static_cast<int>(i) == q) continue;
      if (s_q_zero ? (static_cast<int>(i) < q && res[i] == Resolved::now)
                   : !quiet_until_ae(comps[i], res[i], s_q))
        return out;
    }
    const Resolved r = res[static_cast<std::size_t>(q)];
    const bool bracketable =
        r == Resolved::first_failure || r == Resolved::after_turning_valid || r == Resolved::contact_root;
    if (!(bracketable || (r == Resolved::now && s_q_zero))) return out;
    out.queued = q;
    out.queued_resolved = r;
  }
  out.decided = true;
  return out;
}

}  // namespace kinetri::verify
