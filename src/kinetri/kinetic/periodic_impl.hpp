// Engine<T> members for periodic boundaries in x, y or both (docs/periodic.md), included
// at the end of engine_impl.hpp. The engine's hooks are one-line dispatches: the
// triangulation lives on the torus (triangulation/periodic.hpp; a cylinder's walled
// direction padded), every certificate is the walled engine's own, applied to the discs'
// images shifted by their corner cells times the periods.
#pragma once

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <tuple>

namespace kinetri::kinetic {

template <class T>
void Engine<T>::check_periodic_config() {
  image_ = {T(0), T(0)};
  period_xd_ = config_.width;
  period_yd_ = config_.height;
  if (!config_.periodic_x && !config_.periodic_y) return;
  const bool cylinder = config_.periodic_x != config_.periodic_y;
  const char* axis = config_.periodic_x ? "x" : "y";  // a cylinder's periodic direction
  if (config_.detection != EngineConfig::Detection::triangulation)
    throw UnsupportedScene("all-pairs detection does not know periodic images: use the triangulation");
  // Gravity along a periodic direction: the discs would fall for ever (unbounded energy).
  // Along a cylinder's walled direction it is a floor and a ceiling, as in the walled box.
  if ((config_.periodic_x && config_.gx != 0) || (config_.periodic_y && config_.gy != 0))
    throw UnsupportedScene(std::string("gravity along a periodic direction: the discs would fall for ever "
                                       "(unbounded energy); ") +
                           (cylinder ? std::string("gravity must be along the walled direction (") +
                                           (config_.periodic_x ? "y" : "x") + ")"
                                     : std::string("a scene periodic in x and y has no gravity")));
  for (std::uint32_t k = 0; k < 4; ++k) {
    const bool periodic_wall = k < 2 ? config_.periodic_x : config_.periodic_y;
    if (periodic_wall && (config_.walls[k].normal.active() || config_.walls[k].tangential.active()))
      throw UnsupportedScene(std::string("the ") + kWallNames[k] + " wall oscillates, but the scene is periodic in " +
                             (k < 2 ? "x" : "y") + ": there is no " + kWallNames[k] + " wall");
  }
  periodic_ = true;
  if (!cylinder) {
    wall_k0_ = wall_k1_ = 0;  // no walls
    return;
  }
  // The cylinder (docs/periodic.md): the torus construction with the walled direction's
  // period padded by pad = 2 r_max + A_lo + A_hi (the walls' normal amplitudes). The walls
  // keep every centre within [r - A_lo, size + A_hi - r], so across the padded seam two
  // discs stay at least pad - A_lo - A_hi = 2 r_max beyond contact: those edges are never
  // contacts, only flips. The pad is checked exactly (its sum is rounded).
  const std::uint32_t lo = config_.periodic_x ? 2 : 0, hi = lo + 1;
  wall_k0_ = lo;
  wall_k1_ = hi + 1;
  padded_ = config_.periodic_x ? triangulation::Cell{0, 1} : triangulation::Cell{1, 0};
  double r_max = 0;
  for (const DiscInit& d : config_.discs) r_max = std::max(r_max, d.r);
  const double a_lo = config_.walls[lo].normal.active() ? std::fabs(config_.walls[lo].normal.amplitude) : 0.0;
  const double a_hi = config_.walls[hi].normal.active() ? std::fabs(config_.walls[hi].normal.amplitude) : 0.0;
  const double size = config_.periodic_x ? config_.height : config_.width;
  const double padded = size + (2 * r_max + a_lo + a_hi);
  using R = number::Rational;
  if (!(std::isfinite(padded) && R(padded) >= R(size) + R(a_lo) + R(a_hi) + R(r_max)))
    throw UnsupportedScene(std::string("cannot pad the walled direction of the scene periodic in ") + axis +
                           " (size " + std::to_string(size) + ", largest radius " + std::to_string(r_max) + ")");
  (config_.periodic_x ? period_yd_ : period_xd_) = padded;
}

template <class T>
void Engine<T>::build_periodic_triangulation() {
  const std::size_t n = size();
  std::vector<geometry::Disc<double>> discs(n);
  for (std::size_t i = 0; i < n; ++i) discs[i] = {config_.discs[i].x, config_.discs[i].y, config_.discs[i].r};
  for (std::size_t i = 0; i < n; ++i)
    if (!(2 * config_.discs[i].r < std::min(period_xd_, period_yd_)))
      throw UnsupportedScene("disc " + std::to_string(i) +
                             " is as wide as the periodic box: it would touch itself");
  if (n < 4) throw UnsupportedScene("a periodic scene needs at least 4 discs for its triangulation");
  const triangulation::PeriodicBuildResult built =
      triangulation::build_periodic(tds_, cells_, discs, discs_exact(), period_xd_, period_yd_);
  if (!built.ok) throw UnsupportedScene("initial periodic triangulation failed: " + built.error);
  triangulated_ = true;
}

template <class T>
Vec2<T> Engine<T>::cell_shift(const triangulation::Cell& c) const {
  return {T(c.x) * period_x_, T(c.y) * period_y_};
}

template <class T>
typename Engine<T>::Moving Engine<T>::image_of(VertexId v, const triangulation::Cell& c) const {
  Moving m = moving(v);
  // Shifting by zero would be exact too; skipping it keeps interior quadrilaterals bit for
  // bit those of the walled engine.
  if (c.x != 0) m.p.x += T(c.x) * period_x_;
  if (c.y != 0) m.p.y += T(c.y) * period_y_;
  return m;
}

template <class T>
bool Engine<T>::certificate_cells(HalfEdge slot, triangulation::Cell q[4]) const {
  if (!periodic_) {
    for (int k = 0; k < 4; ++k) q[k] = {};
    return false;
  }
  // edge_certificate's order on the torus (no hull): u, w, a, b, quad_cells' order.
  triangulation::quad_cells(tds_, cells_, slot, q);
  return q[1].x * padded_.x + q[1].y * padded_.y != 0;
}

template <class T>
const certified::CertDisc& Engine<T>::cimage(VertexId v, const triangulation::Cell& c,
                                             certified::CertDisc& store) const {
  const certified::CertDisc& at = cmoving(v);
  if (c.x == 0 && c.y == 0) return at;
  if constexpr (std::is_same_v<T, double>) {
    // image_of's operations, p + fl(c L), with the exact error of each rounding (an FMA
    // for the product, TwoSum for the sum): the exact image is p + c L for the exact p and
    // the double period L, what the exact fallback and the verifier shift to.
    store = at;
    double err = 0;
    const auto shift = [&err](double& p, std::int32_t k, double l) {
      if (k == 0) return;
      const double kd = static_cast<double>(k), s = kd * l;
      // k L - s, exactly (representable): 0 when |k| is a power of two (no FMA call, which
      // is a library routine without -mfma), else by an FMA.
      const std::uint32_t a = static_cast<std::uint32_t>(k < 0 ? -static_cast<std::int64_t>(k) : k);
      const double es = (a & (a - 1)) == 0 ? 0.0 : std::fma(kd, l, -s);
      const double sum = p + s, pv = sum - s, sv = sum - pv;
      const double ea = (p - pv) + (s - sv);  // p + s - sum, exactly (TwoSum)
      p = sum;
      err = std::max(err, std::fabs(es) + std::fabs(ea));
    };
    shift(store.m.p.x, c.x, period_xd_);
    shift(store.m.p.y, c.y, period_yd_);
    // Sums of nonnegative terms: kUp covers their roundings.
    if (err > 0) store.e.dp = polynomial::certified::kUp * (store.e.dp + err);
    return store;
  } else {
    (void)store;
    return at;
  }
}

template <class T>
void Engine<T>::shift_exact(polynomial::MovingDisc<number::Rational>& d, const triangulation::Cell& c) const {
  if (c.x != 0) d.x += number::Rational(c.x) * number::Rational(period_xd_);
  if (c.y != 0) d.y += number::Rational(c.y) * number::Rational(period_yd_);
}

template <class T>
void Engine<T>::schedule_periodic_edge(HalfEdge h, bool just_flipped, std::uint32_t rechecks_left) {
  // schedule_edge's interior case on the quadrilateral's images (there is no hull).
  const HalfEdge slot = edge_slot(h);  // its twin holds no event (schedule_edge says why)
  triangulation::Cell q[4];
  triangulation::quad_cells(tds_, cells_, slot, q);
  const Moving mu = moving(tds_.origin(slot)), mw = image_of(tds_.target(slot), q[1]);
  // Across a cylinder's padded seam the walls keep the two discs apart: no contact to seek.
  const bool padded_seam = q[1].x * padded_.x + q[1].y * padded_.y != 0;
  const std::optional<T> t_contact =
      padded_seam ? std::nullopt : contact_time(mu.p, mu.v, mu.r, mw.p, mw.v, mw.r);
  const polynomial::Polynomial<T> c =
      flip_certificate(mu, mw, image_of(tds_.apex(slot), q[2]), image_of(tds_.apex(tds_.twin(slot)), q[3]));
  const double bound = rechecks_left == 0 || just_flipped ? 0.0 : no_root_before(c);
  std::optional<T> t_cert;
  bool tentative = false;
  if (bound > 0) {
    tentative = true;
    if (bound < std::numeric_limits<double>::infinity()) t_cert = Traits::from_double(bound);
  } else {
    t_cert = first_failure_time(c, just_flipped);
  }
  if (t_contact && (!t_cert || *t_contact < *t_cert)) {
    queue_.set({now_ + *t_contact, EventKind::disc_disc, slot, 0});
  } else if (t_cert) {
    queue_.set({now_ + *t_cert, EventKind::flip, slot, tentative ? rechecks_left : 0u});
  } else {
    queue_.erase(slot);
  }
}

template <class T>
bool Engine<T>::periodic_diagonal_exists(HalfEdge h) const {
  triangulation::Cell q[4];
  triangulation::quad_cells(tds_, cells_, h, q);
  // The new diagonal a -> b (offset q[3] - q[2]); another edge between the same two discs
  // with another offset is a different edge on the torus.
  const VertexId pa = tds_.apex(h), pb = tds_.apex(tds_.twin(h));
  const triangulation::Cell diag = q[3] - q[2];
  bool exists = pa == pb && diag == triangulation::Cell{0, 0};
  tds_.for_each_outgoing(pa, [&](HalfEdge k) {
    exists = exists || (tds_.target(k) == pb && triangulation::edge_offset(cells_, k) == diag);
  });
  return exists;
}

template <class T>
bool Engine<T>::periodic_flip_joins_an_image(HalfEdge h) {
  const VertexId pa = tds_.apex(h), pb = tds_.apex(tds_.twin(h));
  if (pa != pb) return false;
  triangulation::Cell q[4];
  triangulation::quad_cells(tds_, cells_, h, q);
  if (q[3] == q[2]) return false;  // the same image: periodic_diagonal_exists reports it
  error_ = "the flip of edge " + std::to_string(tds_.origin(h)) + "-" + std::to_string(tds_.target(h)) +
           " at t = " + std::to_string(Traits::to_double(now_)) + " would join disc " + std::to_string(pa) +
           " to its own periodic image: an empty region as wide as the period opened (a gas too sparse for "
           "its periodic box, e.g. settled under gravity far below the ceiling of a narrow channel; "
           "docs/periodic.md)";
  return true;
}

template <class T>
bool Engine<T>::periodic_triangulation_is_valid(std::ostream* out, const std::optional<T>& t) const {
  return triangulation::periodic_is_valid(tds_, cells_, discs_exact(t), number::Rational(period_xd_),
                                          number::Rational(period_yd_), out);
}

namespace detail {
/// Calls f(i, j), i < j, for every pair of discs whose centres are within `reach` of each
/// other on the torus (lx, ly), and maybe more: a grid of the wrapped centres with cells at
/// least `reach` wide, each disc against the 3 x 3 cells around its own (checks of O(N) pairs
/// instead of all of them, so a run at N = 1e5 ends in seconds).
template <class F>
void for_each_periodic_near_pair(const std::vector<geometry::Disc<double>>& d, double lx, double ly, double reach,
                                 F&& f) {
  const auto cells_along = [&](double l) {
    const double k = std::floor(l / reach);
    return static_cast<std::int64_t>(std::clamp(k, 1.0, 4096.0));
  };
  std::int64_t nx = cells_along(lx), ny = cells_along(ly);
  // At most a few cells per disc (larger cells are still at least `reach` wide).
  while (nx * ny > 4 * static_cast<std::int64_t>(d.size()) + 16) {
    nx = std::max<std::int64_t>(1, nx / 2);
    ny = std::max<std::int64_t>(1, ny / 2);
  }
  auto cell_of = [&](double c, double l, std::int64_t n) {
    double w = c - std::floor(c / l) * l;  // wrapped into [0, l] (l itself by rounding)
    return std::clamp(static_cast<std::int64_t>(w / l * static_cast<double>(n)), std::int64_t{0}, n - 1);
  };
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx * ny) + 1, 0), order(d.size());
  std::vector<std::int64_t> at(d.size());
  for (std::uint32_t i = 0; i < d.size(); ++i) {
    at[i] = cell_of(d[i].y, ly, ny) * nx + cell_of(d[i].x, lx, nx);
    ++start[static_cast<std::size_t>(at[i]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < d.size(); ++i) order[fill[static_cast<std::size_t>(at[i])]++] = i;
  std::vector<std::int64_t> around;
  for (std::uint32_t i = 0; i < d.size(); ++i) {
    const std::int64_t cx = at[i] % nx, cy = at[i] / nx;
    around.clear();
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        around.push_back(((cy + dy + ny) % ny) * nx + (cx + dx + nx) % nx);
    std::sort(around.begin(), around.end());  // fewer than 3 cells along a side: each once
    around.erase(std::unique(around.begin(), around.end()), around.end());
    for (const std::int64_t c : around)
      for (std::uint32_t k = start[static_cast<std::size_t>(c)]; k < start[static_cast<std::size_t>(c) + 1]; ++k)
        if (order[k] > i) f(i, order[k]);
  }
}
}  // namespace detail

template <class T>
std::vector<std::pair<std::uint32_t, std::uint32_t>> Engine<T>::periodic_contact_edge_violations(
    double tolerance, const std::optional<T>& t) const {
  using R = number::Rational;
  // Edges as (i < j, cell of j's image relative to i).
  std::set<std::tuple<std::uint32_t, std::uint32_t, std::int32_t, std::int32_t>> edges;
  tds_.for_each_edge([&](HalfEdge h) {
    const VertexId u = tds_.origin(h), w = tds_.target(h);
    const triangulation::Cell o = triangulation::edge_offset(cells_, h);
    if (u < w) edges.emplace(u, w, o.x, o.y);
    else edges.emplace(w, u, -o.x, -o.y);
  });
  const std::vector<geometry::Disc<double>> d = discs_as_double(t);
  const std::vector<geometry::Disc<R>> exact = discs_exact(t);
  const double lx = period_xd_, ly = period_yd_;
  const R rlx(lx), rly(ly), factor = R(1) + R(tolerance);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bad;
  double r_max = 0;
  for (const auto& c : d) r_max = std::max(r_max, c.r);
  const double near = 2 * r_max * (1 + 2 * tolerance) * 1.001 + 1e-9 * (lx + ly);
  detail::for_each_periodic_near_pair(d, lx, ly, near, [&](std::uint32_t i, std::uint32_t j) {
      // The nearest image by doubles and its neighbours (generously), then decided exactly.
      const std::int32_t kx = static_cast<std::int32_t>(std::lround((d[i].x - d[j].x) / lx));
      const std::int32_t ky = static_cast<std::int32_t>(std::lround((d[i].y - d[j].y) / ly));
      const double s2 = (d[i].r + d[j].r) * (1 + 2 * tolerance);
      for (std::int32_t cx = kx - 1; cx <= kx + 1; ++cx)
        for (std::int32_t cy = ky - 1; cy <= ky + 1; ++cy) {
          const double dx = d[j].x + cx * lx - d[i].x, dy = d[j].y + cy * ly - d[i].y;
          if (dx * dx + dy * dy > 1.0001 * s2 * s2) continue;
          const R ex = exact[j].x + R(cx) * rlx - exact[i].x, ey = exact[j].y + R(cy) * rly - exact[i].y;
          const R reach = (exact[i].r + exact[j].r) * factor;
          if (ex * ex + ey * ey <= reach * reach && !edges.count({i, j, cx, cy})) bad.emplace_back(i, j);
        }
  });
  return bad;
}

template <class T>
double Engine<T>::periodic_max_overlap(const std::optional<T>& t) const {
  const std::vector<geometry::Disc<double>> d = discs_as_double(t);
  const double lx = period_xd_, ly = period_yd_;
  double worst = 0;
  // The walls that exist (a cylinder's): how far a disc reaches past one.
  const T& at = t ? *t : now_;
  for (std::uint32_t k = wall_k0_; k < wall_k1_; ++k) {
    const double off = Traits::to_double(wall_offset(k, at));
    for (const auto& c : d)
      worst = std::max(worst, k == 0 ? c.r - c.x + off : k == 1 ? c.x + c.r - config_.width - off
                            : k == 2 ? c.r - c.y + off : c.y + c.r - config_.height - off);
  }
  double r_max = 0;
  for (const auto& c : d) r_max = std::max(r_max, c.r);
  detail::for_each_periodic_near_pair(d, lx, ly, 2 * r_max * 1.001 + 1e-9 * (lx + ly),
                                      [&](std::uint32_t i, std::uint32_t j) {
    // The nearest image is the closest (every disc is narrower than the box; across a
    // cylinder's padded seam the images are far).
    double dx = d[i].x - d[j].x, dy = d[i].y - d[j].y;
    dx -= lx * std::nearbyint(dx / lx);
    dy -= ly * std::nearbyint(dy / ly);
    const double s = d[i].r + d[j].r, dist2 = dx * dx + dy * dy;
    if (dist2 < s * s) worst = std::max(worst, s - std::sqrt(dist2));
  });
  return worst;
}

template <class T>
Vec2<T> Engine<T>::wrapped_position(std::uint32_t i) const {
  Vec2<T> p = position(i);
  if (!periodic_) return p;
  using std::floor;
  // Only the periodic directions wrap (a cylinder's walls keep the other inside the box).
  if (config_.periodic_x) {
    p.x -= floor(p.x / width_) * width_;
    if (!(p.x < width_)) p.x -= width_;  // rounding can land on the upper edge: the lower one
  }
  if (config_.periodic_y) {
    p.y -= floor(p.y / height_) * height_;
    if (!(p.y < height_)) p.y -= height_;
  }
  return p;
}

}  // namespace kinetri::kinetic
