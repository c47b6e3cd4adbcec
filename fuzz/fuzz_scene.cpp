// Fuzz target: scene::parse_scene on arbitrary text. It must never crash; an error must
// name the file and carry a message; an accepted scene must satisfy the Scene invariants,
// re-checked here independently: finite positive box within the aspect limit, restitution
// in [0, 1], radii and masses positive and finite, every disc inside the box and no two
// overlapping (both decided exactly by scene/exact_checks, pairs found by a sweep in x).
#include <algorithm>
#include <numeric>
#include <string_view>

#include "fuzz/fuzz_support.hpp"
#include "kinetri/scene/exact_checks.hpp"
#include "kinetri/scene/reader.hpp"

namespace kinetri::fuzz {

// The reader's disc limit for this target (scene::parse_scene's max_discs): with the
// reader's own 10 million, one generator line ("count": 10000000) costs minutes and 3 GB
// under ASan, an out-of-memory or timeout report for a scene the reader rightly accepts.
// The code paths are the same below the limit; the limit's own check is exercised here.
inline constexpr std::uint64_t kFuzzMaxDiscs = 20'000;

int kinetri_fuzz_scene(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const scene::Result<scene::Scene> result = scene::parse_scene(text, "fuzz", std::nullopt, kFuzzMaxDiscs);
  if (!result) {
    const scene::SceneError& e = result.error();
    KINETRI_FUZZ_CHECK(e.file == "fuzz", "error names file '" << e.file << "'");
    KINETRI_FUZZ_CHECK(!e.message.empty(), "empty error message (path '" << e.path << "')");
    KINETRI_FUZZ_CHECK(e.format().rfind("fuzz: ", 0) == 0, "formatted error: " << e.format());
    return 0;
  }
  const scene::Scene& s = result.value();
  KINETRI_FUZZ_CHECK(std::isfinite(s.width) && std::isfinite(s.height) && s.width > 0 && s.height > 0,
                     "box " << hex(s.width) << " x " << hex(s.height));
  KINETRI_FUZZ_CHECK(std::max(s.width / s.height, s.height / s.width) <= scene::kMaxAspect, "aspect ratio");
  KINETRI_FUZZ_CHECK(std::isfinite(s.gravity_x) && std::isfinite(s.gravity_y), "gravity not finite");
  KINETRI_FUZZ_CHECK(s.restitution >= 0 && s.restitution <= 1, "restitution " << hex(s.restitution));
  KINETRI_FUZZ_CHECK(s.origins.size() == s.discs.size(), "origins " << s.origins.size() << " discs " << s.discs.size());
  KINETRI_FUZZ_CHECK(s.discs.size() <= kFuzzMaxDiscs, "too many discs");
  KINETRI_FUZZ_CHECK(std::isfinite(s.tc) && s.tc >= 0, "tc " << hex(s.tc));
  const std::size_t materials = std::max<std::size_t>(1, s.materials.size());
  KINETRI_FUZZ_CHECK(s.laws.empty() || s.laws.size() == materials * materials, "laws " << s.laws.size());
  for (const auto& l : s.laws)
    KINETRI_FUZZ_CHECK(l.e >= 0 && l.e <= 1 && l.mu >= 0 && std::isfinite(l.mu) && l.beta0 >= -1 && l.beta0 <= 1,
                       "law e " << hex(l.e) << " mu " << hex(l.mu) << " beta0 " << hex(l.beta0));
  for (const auto& w : s.walls)
    for (const auto* o : {&w.normal, &w.tangential})
      KINETRI_FUZZ_CHECK(std::isfinite(o->amplitude) && o->amplitude >= 0 && std::isfinite(o->frequency) &&
                             o->frequency >= 0 && std::isfinite(o->phase),
                         "wall oscillation");
  // Discs lie inside the box with the walls where they are at t = 0.
  const scene::BoxAtZero box = s.box_at_zero();
  double r_max = 0;
  for (std::size_t i = 0; i < s.discs.size(); ++i) {
    const scene::SceneDisc& d = s.discs[i];
    KINETRI_FUZZ_CHECK(std::isfinite(d.r) && d.r > 0, "disc " << i << " radius " << hex(d.r));
    KINETRI_FUZZ_CHECK(std::isfinite(d.mass) && d.mass > 0, "disc " << i << " mass " << hex(d.mass));
    KINETRI_FUZZ_CHECK(std::isfinite(d.vx) && std::isfinite(d.vy) && std::isfinite(d.w), "disc " << i << " velocity");
    KINETRI_FUZZ_CHECK(d.colour <= 0xFFFFFFu, "disc " << i << " colour");
    KINETRI_FUZZ_CHECK(d.material < materials, "disc " << i << " material " << d.material);
    KINETRI_FUZZ_CHECK(scene::inside_rect(d.x, d.y, d.r, box.x0, box.y0, box.x1, box.y1),
                       "disc " << i << " (" << hex(d.x) << ", " << hex(d.y) << ", " << hex(d.r) << ") outside the box");
    r_max = std::max(r_max, d.r);
  }
  // Overlapping discs have |xi - xj| < ri + rj <= ri + r_max: a sweep in x with a margin
  // for rounding finds every candidate; overlap itself is decided exactly.
  std::vector<std::uint32_t> order(s.discs.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return s.discs[a].x < s.discs[b].x; });
  for (std::size_t a = 0; a < order.size(); ++a) {
    const scene::SceneDisc& p = s.discs[order[a]];
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const scene::SceneDisc& q = s.discs[order[b]];
      if (q.x - p.x > (p.r + r_max) * (1 + 1e-12)) break;
      KINETRI_FUZZ_CHECK(!scene::discs_overlap(p.x, p.y, p.r, q.x, q.y, q.r),
                         "accepted overlapping discs " << order[a] << " and " << order[b]);
    }
  }
  return 0;
}

}  // namespace kinetri::fuzz

KINETRI_FUZZ_ENTRY(kinetri::fuzz::kinetri_fuzz_scene)
