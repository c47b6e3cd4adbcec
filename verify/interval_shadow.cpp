#include "verify/interval_shadow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kinetri/kinetic/engine_inspector.hpp"
#include "kinetri/physics/impact.hpp"

namespace kinetri::verify {

namespace {

using I = number::Interval;
using kinetic::Vec2;
namespace bmp = boost::multiprecision;

double lo(const I& x) { return bmp::lower(x).convert_to<double>(); }
double hi(const I& x) { return bmp::upper(x).convert_to<double>(); }
double wid(const I& x) { return hi(x) - lo(x); }
bool certainly_negative(const I& x) { return bmp::upper(x) < 0; }
bool certainly_positive(const I& x) { return bmp::lower(x) > 0; }
bool decided(const I& x) { return certainly_negative(x) || certainly_positive(x); }
I dot(const Vec2<I>& a, const Vec2<I>& b) { return a.x * b.x + a.y * b.y; }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The friction branch and direction the impact law takes must be decided: the sign of
// g_t and of (mu jn - (1 + beta0) m_t |g_t|) (impact.hpp, tangential_impulse).
std::optional<std::string> friction_undecided(const I& g_t, const I& m_t, const I& jn, const I& mu, const I& beta0) {
  if (!decided(g_t)) return "the tangential slip g_t of the impact is undetermined (contains 0)";
  const I stick_needs = (I(1) + beta0) * m_t * bmp::abs(g_t);
  if (!decided(mu * jn - stick_needs)) return "whether the impact sticks or slides is undetermined";
  return std::nullopt;
}

}  // namespace

IntervalShadow::IntervalShadow(const kinetic::Engine<double>& e, unsigned bits) {
  if (bits < 53) throw std::invalid_argument("interval precision must be >= 53 bits (got " + std::to_string(bits) + ")");
  report_.bits_requested = bits;
  report_.bits = number::set_mpfr_bits(bits);
  using In = kinetic::EngineInspector<double>;
  config_ = In::config(e);
  materials_ = std::max<std::uint32_t>(1, config_.materials);
  friction_ = e.model().friction;
  tc_ = e.model().tc;
  now_ = e.now();
  const auto& motions = In::motions(e);
  report_.discs = motions.size();
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const kinetic::Motion<double>& m = motions[i];
    State st{{I(m.x), I(m.y), I(m.vx), I(m.vy), I(m.t_ref)}, I(e.angular_velocity(static_cast<std::uint32_t>(i))), {}};
    st.motion.advance_to(I(now_), {I(config_.gx), I(config_.gy)});
    s_.push_back(std::move(st));
    r_.emplace_back(In::radii(e)[i]);
    m_.emplace_back(In::masses(e)[i]);
  }
  g_ = {I(config_.gx), I(config_.gy)};
  width_ = I(config_.width);
  height_ = I(config_.height);
  // Exact: the engine's periods are the doubles they were made from (Engine::period_x).
  period_x_ = I(e.period_x());
  period_y_ = I(e.period_y());
  pi_ = number::NumberTraits<I>::pi();
}

void IntervalShadow::horizon(const std::string& reason) {
  if (report_.reached) return;
  report_.reached = true;
  report_.horizon_time = now_;
  report_.horizon_event = events_;
  report_.horizon_kind = kind_;
  report_.horizon_discs = discs_;
  report_.horizon_reason = reason;
}

void IntervalShadow::observe(const kinetic::Engine<double>& e, const kinetic::Event<double>& ev) {
  ++events_;
  report_.events = events_;
  report_.sim_time = ev.time;
  if (report_.reached) return;
  using In = kinetic::EngineInspector<double>;
  now_ = ev.time;
  if (ev.kind == kinetic::EventKind::disc_disc) {
    std::uint32_t i, j;
    triangulation::Cell cell;
    if (In::triangulated(e)) {
      i = e.tds().origin(ev.slot);
      j = e.tds().target(ev.slot);
      // A collision changes no edge: the slot still holds the image the engine collided with.
      if (e.periodic()) cell = triangulation::edge_offset(e.corner_cells(), ev.slot);
    } else {
      i = In::pairs(e)[ev.slot].first;
      j = In::pairs(e)[ev.slot].second;
    }
    kind_ = "disc_disc";
    discs_ = {i, j};
    try {
      if (disc_disc(i, j, ev.time, cell)) ++report_.impacts;
    } catch (const UncertainSign&) {
      horizon("a sign in the impact of discs " + std::to_string(i) + " and " + std::to_string(j) + " is undetermined");
    }
  } else if (ev.kind == kinetic::EventKind::disc_wall) {
    const std::uint32_t i = ev.slot - In::wall_slot0(e);
    kind_ = "disc_wall";
    discs_ = {i};
    try {
      if (disc_wall(i, ev.data, ev.time)) ++report_.impacts;
    } catch (const UncertainSign&) {
      horizon("a sign in the impact of disc " + std::to_string(i) + " on wall " + std::to_string(ev.data) +
              " is undetermined");
    }
  }
}

bool IntervalShadow::accept_time(const I& tau, double t, std::uint32_t i, std::optional<std::uint32_t> j) {
  for (const std::optional<std::uint32_t> d : {std::optional<std::uint32_t>(i), j}) {
    if (!d || !s_[*d].last) continue;
    if (!certainly_positive(tau - *s_[*d].last)) {
      horizon("the order of disc " + std::to_string(*d) + "'s impacts is undetermined: this impact's time [" +
              num(lo(tau)) + ", " + num(hi(tau)) + "] is not certainly after its last one [" +
              num(lo(*s_[*d].last)) + ", " + num(hi(*s_[*d].last)) + "]");
      return false;
    }
  }
  report_.max_time_width = std::max(report_.max_time_width, wid(tau));
  if (bmp::lower(tau) > t || bmp::upper(tau) < t) {
    ++report_.double_outside;
    report_.worst_outside = std::max(report_.worst_outside, bmp::lower(tau) > t ? lo(tau) - t : t - hi(tau));
  }
  return true;
}

std::optional<IntervalShadow::LawI> IntervalShadow::law(std::uint32_t i, std::uint32_t j, bool wall, const I& tau) {
  bool recent = false;
  if (tc_ > 0) {
    // The TC model (engine.hpp, law): elastic and frictionless when a partner had an
    // impact within tc. Decided on the enclosures of the impact times.
    const I tc(tc_);
    for (const std::uint32_t d : {i, j}) {
      if (d == j && wall) continue;
      if (!s_[d].last) continue;
      const I margin = tau - *s_[d].last - tc;
      if (!decided(margin)) {
        horizon("whether disc " + std::to_string(d) + "'s previous impact lies within tc is undetermined");
        return std::nullopt;
      }
      recent = recent || certainly_negative(margin);
    }
  }
  s_[i].last = tau;
  if (!wall) s_[j].last = tau;
  if (recent) return LawI{I(1), I(0), I(0)};
  if (config_.laws.empty()) return LawI{I(config_.restitution), I(0), I(0)};
  const std::uint32_t mi = config_.discs[i].material;
  const std::uint32_t mj = wall ? config_.walls[j].material : config_.discs[j].material;
  const kinetic::ContactLaw& l = config_.laws[static_cast<std::size_t>(mi) * materials_ + mj];
  return LawI{I(l.e), I(l.mu), I(l.beta0)};
}

bool IntervalShadow::disc_disc(std::uint32_t i, std::uint32_t j, double t, const triangulation::Cell& cell) {
  const I T0(t);
  const Vec2<I> shift{I(cell.x) * period_x_, I(cell.y) * period_y_};  // encloses j's image shift c L
  const Vec2<I> pi = s_[i].motion.position_at(T0, g_);
  Vec2<I> pj = s_[j].motion.position_at(T0, g_);
  pj.x += shift.x;
  pj.y += shift.y;
  const Vec2<I> vi = s_[i].motion.velocity_at(T0, g_), vj = s_[j].motion.velocity_at(T0, g_);
  // Relative motion is linear (same gravity): |d0 + u s| = R, s the time after the double
  // time t. The entering root s = c / (-b + sqrt(b^2 - a c)) has no cancellation when
  // the discs approach (b < 0), and c (the gap) may straddle 0.
  const Vec2<I> d0{pj.x - pi.x, pj.y - pi.y}, u{vj.x - vi.x, vj.y - vi.y};
  const I R = r_[i] + r_[j];
  const I a = dot(u, u), b = dot(d0, u), c = dot(d0, d0) - R * R;
  if (!certainly_negative(b)) {
    horizon("whether discs " + std::to_string(i) + " and " + std::to_string(j) + " approach is undetermined");
    return false;
  }
  const I D = b * b - a * c;
  if (!certainly_positive(D)) {
    horizon("whether discs " + std::to_string(i) + " and " + std::to_string(j) + " touch at all is undetermined");
    return false;
  }
  const I tau = T0 + c / (-b + bmp::sqrt(D));
  if (!accept_time(tau, t, i, j)) return false;
  kinetic::Motion<I>& A = s_[i].motion;
  kinetic::Motion<I>& B = s_[j].motion;
  A.advance_to(tau, g_);
  B.advance_to(tau, g_);
  const std::optional<LawI> l = law(i, j, false, tau);
  if (!l) return false;
  const I zero(0);
  const physics::Body<I> b1{{A.vx, A.vy}, friction_ ? s_[i].w : zero, m_[i], r_[i]};
  const physics::Body<I> b2{{B.vx, B.vy}, friction_ ? s_[j].w : zero, m_[j], r_[j]};
  const Vec2<I> d{A.x - (B.x + shift.x), A.y - (B.y + shift.y)};
  const I approach = (A.vx - B.vx) * d.x + (A.vy - B.vy) * d.y;
  if (!certainly_negative(approach)) {
    horizon("whether discs " + std::to_string(i) + " and " + std::to_string(j) + " approach at contact is undetermined");
    return false;
  }
  if (config_.laws.size() && certainly_positive(l->mu)) {
    const I dist = bmp::sqrt(dot(d, d));
    const Vec2<I> tn{-d.y / dist, d.x / dist};
    const I g_t = (A.vx - B.vx) * tn.x + (A.vy - B.vy) * tn.y - (b1.r * b1.w + b2.r * b2.w);
    const I m_eff = b1.m * b2.m / (b1.m + b2.m);
    const I jn = -(I(1) + l->e) * m_eff * (approach / dist);
    if (auto why = friction_undecided(g_t, m_eff / I(3), jn, l->mu, l->beta0)) {
      horizon(*why);
      return false;
    }
  }
  const physics::Impact<I> out = physics::disc_disc_impact(b1, b2, d, physics::Law<I>{l->e, l->mu, l->beta0});
  A.vx = out.v1.x;
  A.vy = out.v1.y;
  B.vx = out.v2.x;
  B.vy = out.v2.y;
  if (friction_) {
    s_[i].w = out.w1;
    s_[j].w = out.w2;
  }
  // Back to a point reference time: the enclosure of the same trajectory.
  A.advance_to(T0, g_);
  B.advance_to(T0, g_);
  return true;
}

bool IntervalShadow::disc_wall(std::uint32_t i, std::uint32_t k, double t) {
  if (config_.walls[k].normal.active()) {
    horizon("wall " + std::to_string(k) + " moves along its normal: the interval shadow does not enclose its contact roots");
    return false;
  }
  const I T0(t);
  const Vec2<I> p = s_[i].motion.position_at(T0, g_), v = s_[i].motion.velocity_at(T0, g_);
  // Gap Delta + b s + a s^2 to the wall along its normal, s after the double time; the
  // approaching root 2 Delta / (-b + sqrt(b^2 - 4 a Delta)) has no cancellation for b < 0.
  const bool lower_wall = k == 0 || k == 2;
  const I& q = k < 2 ? p.x : p.y;
  const I& vq = k < 2 ? v.x : v.y;
  const I& gq = k < 2 ? g_.x : g_.y;
  const I& L = k < 2 ? width_ : height_;
  const I half(0.5);
  const I delta = lower_wall ? I(q - r_[i]) : I(L - r_[i] - q);
  const I b = lower_wall ? vq : I(-vq);
  const I a = lower_wall ? I(gq * half) : I(-gq * half);
  if (!certainly_negative(b)) {
    horizon("whether disc " + std::to_string(i) + " approaches wall " + std::to_string(k) + " is undetermined");
    return false;
  }
  const I D = b * b - I(4) * a * delta;
  if (!certainly_positive(D)) {
    horizon("whether disc " + std::to_string(i) + " reaches wall " + std::to_string(k) + " is undetermined");
    return false;
  }
  const I tau = T0 + I(2) * delta / (-b + bmp::sqrt(D));
  if (!accept_time(tau, t, i, std::nullopt)) return false;
  kinetic::Motion<I>& M = s_[i].motion;
  M.advance_to(tau, g_);
  // At the contact the coordinate normal to the wall is r from it, exactly: only the
  // time carries the uncertainty. Setting it so keeps the enclosure from compounding the
  // width of tau into the position at every bounce (the wrapping effect).
  (k < 2 ? M.x : M.y) = lower_wall ? r_[i] : I(L - r_[i]);
  const std::optional<LawI> l = law(i, k, true, tau);
  if (!l) return false;
  static const int normals[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const Vec2<I> n{I(normals[k][0]), I(normals[k][1])};
  Vec2<I> V{I(0), I(0)};
  if (const kinetic::Oscillation& o = config_.walls[k].tangential; o.active()) {
    const I omega = I(2) * pi_ * I(o.frequency);
    const I vt = I(o.amplitude) * omega * bmp::cos(omega * tau + I(o.phase));
    (k < 2 ? V.y : V.x) = vt;
  }
  const I zero(0);
  const physics::Body<I> body{{M.vx, M.vy}, friction_ ? s_[i].w : zero, m_[i], r_[i]};
  const I g_n = (M.vx - V.x) * n.x + (M.vy - V.y) * n.y;
  if (!certainly_negative(g_n)) {
    horizon("whether disc " + std::to_string(i) + " approaches wall " + std::to_string(k) + " at contact is undetermined");
    return false;
  }
  if (config_.laws.size() && certainly_positive(l->mu)) {
    const Vec2<I> tn{-n.y, n.x};
    const I g_t = (M.vx - V.x) * tn.x + (M.vy - V.y) * tn.y - body.r * body.w;
    const I jn = -(I(1) + l->e) * body.m * g_n;
    if (auto why = friction_undecided(g_t, body.m / I(3), jn, l->mu, l->beta0)) {
      horizon(*why);
      return false;
    }
  }
  const physics::WallImpact<I> out = physics::disc_wall_impact(body, n, V, physics::Law<I>{l->e, l->mu, l->beta0});
  M.vx = out.v.x;
  M.vy = out.v.y;
  if (friction_) s_[i].w = out.w;
  M.advance_to(T0, g_);
  return true;
}

Vec2<I> IntervalShadow::position(std::uint32_t i, double t) const { return s_[i].motion.position_at(I(t), g_); }

double IntervalShadow::width(std::uint32_t i, double t) const {
  const Vec2<I> p = position(i, t);
  return std::max(wid(p.x), wid(p.y));
}

void IntervalShadow::sample(double t, std::uint64_t events) {
  WidthSample w;
  w.time = t;
  w.event = events;
  std::vector<double> all(s_.size());
  for (std::uint32_t i = 0; i < s_.size(); ++i) {
    all[i] = width(i, t);
    if (all[i] > w.max_width) w.max_width = all[i], w.widest = i;
  }
  if (!all.empty()) {
    std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
    w.median_width = all[all.size() / 2];
  }
  report_.samples.push_back(w);
}

void IntervalShadow::decimate() {
  std::vector<WidthSample>& v = report_.samples;
  std::size_t k = 0;
  for (std::size_t i = 0; i < v.size(); i += 2) v[k++] = v[i];
  v.resize(k);
}

void IntervalShadow::finish(double t) {
  const double at = report_.reached ? report_.horizon_time : t;
  report_.final_width.resize(s_.size());
  for (std::uint32_t i = 0; i < s_.size(); ++i) report_.final_width[i] = width(i, at);
}

HorizonReport horizon_run(const kinetic::EngineConfig& config, const HorizonRunSpec& spec) {
  // A cylinder runs as the torus with its walled direction padded: collisions follow the
  // partner's image by the engine's periods (none crosses the padded seam), impacts the two
  // walls that exist (the engine schedules no other).
  kinetic::Engine<double> engine(config);
  IntervalShadow shadow(engine, spec.bits);
  // Samples after impacts, at most 2 * samples of them evenly spaced in events: when the
  // buffer is full every other one goes and the stride doubles.
  std::uint64_t stride = 1, impacts_seen = 0;
  shadow.sample(engine.now(), 0);
  const std::size_t cap = std::max<std::size_t>(2, 2 * spec.samples);
  const kinetic::EventObserver<double> observe = [&](const kinetic::Engine<double>& e,
                                                     const kinetic::Event<double>& ev) {
    shadow.observe(e, ev);
    if (!shadow.following()) return;
    if (ev.kind != kinetic::EventKind::disc_disc && ev.kind != kinetic::EventKind::disc_wall) return;
    if (++impacts_seen % stride == 0) shadow.sample(ev.time, e.counts().total);
    if (shadow.report().samples.size() >= cap) {
      shadow.decimate();
      stride *= 2;
    }
  };
  std::string stop = "max_events";
  for (std::uint64_t k = 0; k < spec.max_events; ++k) {
    if (!engine.step(spec.until, observe)) {
      stop = engine.error().empty() ? "until_reached" : "error: " + engine.error();
      break;
    }
    if (spec.stop_at_horizon && !shadow.following()) {
      stop = "horizon";
      break;
    }
  }
  if (shadow.following()) shadow.sample(engine.now(), engine.counts().total);
  shadow.finish(engine.now());
  HorizonReport r = shadow.report();
  r.stop_reason = stop;
  return r;
}

nlohmann::json HorizonReport::to_json() const {
  nlohmann::json j;
  j["bits_requested"] = bits_requested;
  j["bits"] = bits;
  j["discs"] = discs;
  j["events"] = events;
  j["impacts"] = impacts;
  j["sim_time"] = sim_time;
  j["stop"] = stop_reason;
  j["determined_throughout"] = !reached;
  if (reached) {
    j["horizon"] = {{"time", horizon_time}, {"event", horizon_event}, {"kind", horizon_kind},
                    {"discs", horizon_discs}, {"reason", horizon_reason}};
  } else {
    j["horizon"] = nullptr;
  }
  j["double_outside"] = double_outside;
  j["worst_outside"] = worst_outside;
  j["max_time_width"] = max_time_width;
  nlohmann::json s = nlohmann::json::array();
  for (const WidthSample& w : samples)
    s.push_back({{"time", w.time}, {"event", w.event}, {"max_width", w.max_width},
                 {"median_width", w.median_width}, {"widest", w.widest}});
  j["widths"] = s;
  j["final_width"] = final_width;
  return j;
}

}  // namespace kinetri::verify
