#include "kinetri/kinetic/checkpoint.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <type_traits>

namespace kinetri::kinetic {

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

// Native byte order and sizes: a checkpoint resumes on the machine (architecture) that
// wrote it; the header's number type and the state's own tag refuse anything else.
class Writer {
 public:
  void bytes(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  void u8(std::uint8_t v) { bytes(&v, 1); }
  void u32(std::uint32_t v) { bytes(&v, 4); }
  void u64(std::uint64_t v) { bytes(&v, 8); }
  void f64(double v) { bytes(&v, 8); }
  void str(std::string_view s) {
    u64(s.size());
    bytes(s.data(), s.size());
  }
  template <class T>
  void num(const T& x);
  template <class T>
  void nums(const std::vector<T>& v) {
    u64(v.size());
    for (const T& x : v) num(x);
  }
  std::string& out() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  void bytes(void* p, std::size_t n) {
    if (in_.size() - at_ < n)
      throw CheckpointError("engine state truncated at byte " + std::to_string(at_) + " of " +
                            std::to_string(in_.size()));
    std::memcpy(p, in_.data() + at_, n);
    at_ += n;
  }
  std::uint8_t u8() {
    std::uint8_t v;
    bytes(&v, 1);
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v;
    bytes(&v, 4);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v;
    bytes(&v, 8);
    return v;
  }
  double f64() {
    double v;
    bytes(&v, 8);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (n > in_.size() - at_) throw CheckpointError("engine state: a string runs past the end");
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  /// A count of items of at least `min_bytes` each, checked against what is left.
  std::uint64_t count(std::size_t min_bytes) {
    const std::uint64_t n = u64();
    if (n > (in_.size() - at_) / min_bytes) throw CheckpointError("engine state: a length runs past the end");
    return n;
  }
  template <class T>
  T num();
  template <class T>
  std::vector<T> nums() {
    const std::uint64_t n = count(1);
    std::vector<T> v;
    v.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) v.push_back(num<T>());
    return v;
  }
  bool done() const { return at_ == in_.size(); }

 private:
  std::string_view in_;
  std::size_t at_ = 0;
};

// long double on x86 is 80 bits in 16 bytes; the 6 padding bytes carry nothing.
constexpr std::size_t kLongDoubleBytes =
    std::numeric_limits<long double>::digits == 64 ? 10 : sizeof(long double);

template <>
void Writer::num(const double& x) {
  f64(x);
}
template <>
double Reader::num<double>() {
  return f64();
}

template <>
void Writer::num(const long double& x) {
  bytes(&x, kLongDoubleBytes);
}
template <>
long double Reader::num<long double>() {
  long double x = 0;
  bytes(&x, kLongDoubleBytes);
  return x;
}

template <>
void Writer::num(const number::Float128& x) {
  const __float128 q = x.backend().value();
  bytes(&q, sizeof q);
}
template <>
number::Float128 Reader::num<number::Float128>() {
  __float128 q;
  bytes(&q, sizeof q);
  return number::Float128(q);
}

// An MPFR value as its own precision and "%Ra" (exact hexadecimal: every bit of the
// significand, the binary exponent, the sign of zero, inf and nan).
template <>
void Writer::num(const number::Mpfr& x) {
  u32(static_cast<std::uint32_t>(mpfr_get_prec(x.backend().data())));
  char* s = nullptr;
  if (mpfr_asprintf(&s, "%Ra", x.backend().data()) < 0 || !s)
    throw CheckpointError("cannot format an MPFR value");
  str(s);
  mpfr_free_str(s);
}
template <>
number::Mpfr Reader::num<number::Mpfr>() {
  const std::uint32_t prec = u32();
  const std::string s = str();
  if (prec < MPFR_PREC_MIN || prec > 1000000)
    throw CheckpointError("engine state: MPFR precision out of range");
  number::Mpfr x;
  mpfr_set_prec(x.backend().data(), static_cast<mpfr_prec_t>(prec));
  char* end = nullptr;
  const int inexact = mpfr_strtofr(x.backend().data(), s.c_str(), &end, 16, MPFR_RNDN);
  if (s.empty() || !end || *end != '\0' || inexact != 0)
    throw CheckpointError("engine state: MPFR value '" + s + "' does not read back exactly at " +
                          std::to_string(prec) + " bits");
  return x;
}

[[noreturn]] void mismatch(const std::string& what, std::uint64_t saved, std::uint64_t here) {
  throw CheckpointError("engine state does not fit this run: " + what + " " + std::to_string(saved) +
                        " saved, " + std::to_string(here) + " here");
}

}  // namespace

template <class T>
std::string CheckpointAccess<T>::save(const Engine<T>& e) {
  using Traits = number::NumberTraits<T>;
  // Certified mode keeps per-slot proofs, exact events and caches that this format does
  // not hold: a resume would not be bit for bit, so it is refused rather than wrong.
  if (e.certified_) throw CheckpointError("certified mode's schedule state is not in checkpoint format 2");
  Writer w;
  // The type tag: name (with the MPFR precision) and the bytes of one number.
  w.str(Traits::name());
  const std::size_t n = e.disc_.size();
  w.u64(n);
  for (const auto& d : e.disc_) {
    const Motion<T>& m = d.motion;
    w.num(m.x);
    w.num(m.y);
    w.num(m.vx);
    w.num(m.vy);
    w.num(m.t_ref);
  }
  w.nums(e.w_);
  w.nums(e.last_impact_);
  w.num(e.dissipated_);
  w.num(e.wall_work_);
  w.u64(e.tc_impacts_);
  w.u64(e.sticking_impacts_);
  w.u64(e.sliding_impacts_);
  // The triangulation: origins and twins of every half-edge, each vertex's half-edge.
  // Kinetic flips keep the face count; the engine never has free faces (it refuses
  // hidden discs), which this format relies on.
  const triangulation::Tds& tds = e.tds_;
  w.u8(e.triangulated_ ? 1 : 0);
  if (tds.num_faces() != tds.face_capacity())
    throw CheckpointError("the triangulation has free faces, which checkpoints cannot carry");
  w.u64(tds.vertex_slots());
  w.u64(tds.face_capacity());
  for (triangulation::HalfEdge h = 0; h < 3 * tds.face_capacity(); ++h) {
    w.u32(tds.origin(h));
    w.u32(tds.twin(h));
  }
  for (std::uint32_t v = 0; v < tds.vertex_slots(); ++v) w.u32(tds.edge_of(v));
  w.u32(tds.edge_of(triangulation::kInfinite));
  // On the torus, each face corner's lattice cell (periodic.hpp; format version 2).
  w.u8(e.periodic_ ? 1 : 0);
  w.u64(e.cells_.size());
  for (const triangulation::Cell& c : e.cells_) {
    w.u32(static_cast<std::uint32_t>(c.x));
    w.u32(static_cast<std::uint32_t>(c.y));
  }
  w.u64(e.pairs_.size());
  // The schedule, event by event in slot order. The heap's layout is not stored: the
  // queue's order is total (time, kind, slot; slots are unique), so its top and every
  // later decision depend only on the set of events, not on where they sit in the heap.
  const EventQueue<T>& q = e.queue_;
  w.u64(q.slots());
  w.u64(q.size());
  for (std::uint32_t s = 0; s < q.slots(); ++s) {
    if (!q.contains(s)) continue;
    const Event<T>& ev = q.at(s);
    w.u32(ev.slot);
    w.u8(static_cast<std::uint8_t>(ev.kind));
    w.u32(ev.data);
    w.num(ev.time);
  }
  w.u32(e.wall_slot0_);
  w.num(e.now_);
  w.u64(e.counts_.total);
  w.u64(e.counts_.flip);
  w.u64(e.counts_.hull);
  w.u64(e.counts_.disc_disc);
  w.u64(e.counts_.disc_wall);
  w.u64(e.hash_);
  w.f64(e.max_overlap_);
  w.u64(e.same_time_events_);
  w.u64(e.rechecks_);
  w.u64(e.stamp_);
  w.str(e.error_);
  w.u8(e.wall_search_stuck_ ? 1 : 0);
  return std::move(w.out());
}

template <class T>
void CheckpointAccess<T>::restore(Engine<T>& e, std::string_view state) {
  using Traits = number::NumberTraits<T>;
  using triangulation::HalfEdge;
  Reader r(state);
  const std::string type = r.str();
  if (type != Traits::name())
    throw CheckpointError("engine state is for number type " + type + ", this run uses " + Traits::name());
  const std::uint64_t n = r.u64();
  if (n != e.disc_.size()) mismatch("disc count", n, e.disc_.size());
  for (auto& d : e.disc_) {
    Motion<T>& m = d.motion;
    m.x = r.num<T>();
    m.y = r.num<T>();
    m.vx = r.num<T>();
    m.vy = r.num<T>();
    m.t_ref = r.num<T>();
  }
  std::vector<T> w = r.nums<T>();
  if (w.size() != e.w_.size()) mismatch("spin count", w.size(), e.w_.size());
  e.w_ = std::move(w);
  std::vector<T> last = r.nums<T>();
  if (last.size() != e.last_impact_.size()) mismatch("last-impact count", last.size(), e.last_impact_.size());
  e.last_impact_ = std::move(last);
  e.dissipated_ = r.num<T>();
  e.wall_work_ = r.num<T>();
  e.tc_impacts_ = r.u64();
  e.sticking_impacts_ = r.u64();
  e.sliding_impacts_ = r.u64();

  const bool triangulated = r.u8() != 0;
  if (triangulated != e.triangulated_) mismatch("triangulated", triangulated, e.triangulated_);
  triangulation::Tds& tds = e.tds_;
  const std::uint64_t vertex_slots = r.u64(), faces = r.u64();
  if (vertex_slots != tds.vertex_slots())
    mismatch("triangulation vertex slots", vertex_slots, tds.vertex_slots());
  if (faces != tds.face_capacity()) mismatch("triangulation faces", faces, tds.face_capacity());
  const std::uint64_t half_edges = 3 * faces;
  std::vector<std::uint32_t> origin(half_edges), twin(half_edges), vertex_edge(vertex_slots);
  for (std::uint64_t h = 0; h < half_edges; ++h) {
    origin[h] = r.u32();
    twin[h] = r.u32();
  }
  for (std::uint32_t& h : vertex_edge) h = r.u32();
  const std::uint32_t inf_edge = r.u32();
  // Guard the structure (a wrong index would read out of bounds later): vertices in
  // range, twins mutual and in range, vertex half-edges starting at their vertex.
  for (std::uint64_t h = 0; h < half_edges; ++h) {
    if (origin[h] != triangulation::kInfinite && origin[h] >= vertex_slots)
      throw CheckpointError("engine state: half-edge " + std::to_string(h) + " has an invalid origin");
    if (twin[h] >= half_edges || twin[twin[h]] != h)
      throw CheckpointError("engine state: half-edge " + std::to_string(h) + " has an invalid twin");
  }
  for (std::uint32_t v = 0; v < vertex_slots; ++v)
    if (vertex_edge[v] != triangulation::kNoEdge &&
        (vertex_edge[v] >= half_edges || origin[vertex_edge[v]] != v))
      throw CheckpointError("engine state: vertex " + std::to_string(v) + " has an invalid half-edge");
  if (inf_edge != triangulation::kNoEdge &&
      (inf_edge >= half_edges || origin[inf_edge] != triangulation::kInfinite))
    throw CheckpointError("engine state: the infinite vertex has an invalid half-edge");
  // Rebuilt through Tds's own building blocks: faces in index order (no free faces, so
  // add_face appends), then twins and vertex half-edges.
  tds.clear(vertex_slots);
  for (std::uint64_t f = 0; f < faces; ++f) tds.add_face(origin[3 * f], origin[3 * f + 1], origin[3 * f + 2]);
  for (HalfEdge h = 0; h < half_edges; ++h) tds.link(h, twin[h]);
  for (std::uint32_t v = 0; v < vertex_slots; ++v) tds.set_edge_of(v, vertex_edge[v]);
  tds.set_edge_of(triangulation::kInfinite, inf_edge);
  const bool periodic = r.u8() != 0;
  if (periodic != e.periodic_) mismatch("periodic", periodic, e.periodic_);
  const std::uint64_t cells = r.u64();
  if (cells != e.cells_.size()) mismatch("torus corner cells", cells, e.cells_.size());
  for (triangulation::Cell& c : e.cells_) {
    c.x = static_cast<std::int32_t>(r.u32());
    c.y = static_cast<std::int32_t>(r.u32());
  }
  const std::uint64_t pairs = r.u64();
  if (pairs != e.pairs_.size()) mismatch("all-pairs count", pairs, e.pairs_.size());

  const std::uint64_t slots = r.u64();
  if (slots != e.queue_.slots()) mismatch("schedule slots", slots, e.queue_.slots());
  const std::uint64_t events = r.count(9);
  e.queue_.clear();
  std::uint32_t last_slot = 0;
  for (std::uint64_t k = 0; k < events; ++k) {
    Event<T> ev;
    ev.slot = r.u32();
    const std::uint8_t kind = r.u8();
    const std::uint32_t data = r.u32();
    ev.time = r.num<T>();
    if (ev.slot >= slots || (k > 0 && ev.slot <= last_slot) ||
        kind > static_cast<std::uint8_t>(EventKind::disc_wall) || data >= Event<T>::kDataLimit)
      throw CheckpointError("engine state: event " + std::to_string(k) + " has an invalid slot, kind or data");
    last_slot = ev.slot;
    ev.kind = static_cast<EventKind>(kind);
    ev.data = data;
    e.queue_.set(ev);
  }
  const std::uint32_t wall_slot0 = r.u32();
  if (wall_slot0 != e.wall_slot0_) mismatch("first wall slot", wall_slot0, e.wall_slot0_);
  e.now_ = r.num<T>();
  e.counts_.total = r.u64();
  e.counts_.flip = r.u64();
  e.counts_.hull = r.u64();
  e.counts_.disc_disc = r.u64();
  e.counts_.disc_wall = r.u64();
  e.hash_ = r.u64();
  e.max_overlap_ = r.f64();
  e.same_time_events_ = r.u64();
  e.rechecks_ = r.u64();
  e.stamp_ = r.u64();
  e.error_ = r.str();
  e.wall_search_stuck_ = r.u8() != 0;
  if (!r.done()) throw CheckpointError("engine state: trailing bytes after the state");
  // (A disc's state at now is computed from its restored motion at every lookup: nothing to
  // forget. Certified mode's per-disc cache is keyed by the stamp.)
  if (e.stamp_ == 0) throw CheckpointError("engine state: stamp 0");
}

template <class T>
std::string save_engine_state(const Engine<T>& engine) {
  return CheckpointAccess<T>::save(engine);
}

template <class T>
void restore_engine_state(Engine<T>& engine, std::string_view state) {
  CheckpointAccess<T>::restore(engine, state);
}

template struct CheckpointAccess<double>;
template struct CheckpointAccess<long double>;
template struct CheckpointAccess<number::Float128>;
template struct CheckpointAccess<number::Mpfr>;
template std::string save_engine_state(const Engine<double>&);
template std::string save_engine_state(const Engine<long double>&);
template std::string save_engine_state(const Engine<number::Float128>&);
template std::string save_engine_state(const Engine<number::Mpfr>&);
template void restore_engine_state(Engine<double>&, std::string_view);
template void restore_engine_state(Engine<long double>&, std::string_view);
template void restore_engine_state(Engine<number::Float128>&, std::string_view);
template void restore_engine_state(Engine<number::Mpfr>&, std::string_view);

// --- the file ---

namespace {
constexpr char kMagic[8] = {'K', 'T', 'R', 'I', 'C', 'K', 'P', 'T'};
// magic, version (u32), total length (u64), then three strings, then the checksum.
constexpr std::size_t kFixed = 8 + 4 + 8;
}  // namespace

std::string encode_checkpoint(const CheckpointContent& c) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.u32(kCheckpointVersion);
  w.u64(0);  // total length, filled in below
  w.str(c.number);
  w.str(c.header);
  w.str(c.state);
  std::string& out = w.out();
  const std::uint64_t total = out.size() + 8;
  std::memcpy(out.data() + 12, &total, 8);
  const std::uint64_t sum = fnv1a64(out);
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return std::move(out);
}

CheckpointContent decode_checkpoint(std::string_view bytes) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError("not a kinetri checkpoint (bad magic; expected \"KTRICKPT\")");
  if (bytes.size() < kFixed + 8)
    throw CheckpointError("truncated: " + std::to_string(bytes.size()) +
                          " bytes, shorter than any checkpoint");
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + 8, 4);
  if (version != kCheckpointVersion)
    throw CheckpointError("format version " + std::to_string(version) + ", this kinetri reads version " +
                          std::to_string(kCheckpointVersion));
  std::uint64_t total;
  std::memcpy(&total, bytes.data() + 12, 8);
  if (bytes.size() < total)
    throw CheckpointError("truncated: " + std::to_string(bytes.size()) + " bytes of " +
                          std::to_string(total));
  if (bytes.size() > total)
    throw CheckpointError("corrupt: " + std::to_string(bytes.size() - total) +
                          " bytes after the end of the checkpoint");
  std::uint64_t sum;
  std::memcpy(&sum, bytes.data() + total - 8, 8);
  if (sum != fnv1a64(bytes.substr(0, total - 8)))
    throw CheckpointError(
        "corrupt: checksum mismatch (the file was changed or damaged after it was written)");
  Reader r(bytes.substr(kFixed, total - 8 - kFixed));
  CheckpointContent c;
  c.number = r.str();
  c.header = r.str();
  c.state = r.str();
  if (!r.done()) throw CheckpointError("corrupt: trailing bytes inside the checkpoint");
  return c;
}

}  // namespace kinetri::kinetic
