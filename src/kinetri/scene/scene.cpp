// Scene's small helpers. No FMA contraction (as in portable_random.cpp): the t = 0 wall
// positions that validation and the generators use must be the same bits everywhere.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "kinetri/scene/scene.hpp"

#include <numbers>

#include "kinetri/scene/portable_random.hpp"

namespace kinetri::scene {

double SceneOscillation::displacement_at_zero() const {
  if (!active()) return 0;
  return amplitude * portable_sin(phase);
}

double SceneOscillation::peak_acceleration() const {
  const double w = 2 * std::numbers::pi * frequency;
  return amplitude * w * w;
}

BoxAtZero Scene::box_at_zero() const {
  return {walls[kLeft].normal.displacement_at_zero(), walls[kBottom].normal.displacement_at_zero(),
          width + walls[kRight].normal.displacement_at_zero(), height + walls[kTop].normal.displacement_at_zero()};
}

SceneContactLaw Scene::law(std::uint32_t a, std::uint32_t b) const {
  if (laws.empty()) return {restitution, 0, 0};
  return laws[static_cast<std::size_t>(a) * materials.size() + b];
}

std::optional<std::uint32_t> Scene::material_index(const std::string& n) const {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == n) return static_cast<std::uint32_t>(i);
  return std::nullopt;
}

}  // namespace kinetri::scene
