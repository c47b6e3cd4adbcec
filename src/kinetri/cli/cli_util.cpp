#include "kinetri/cli/cli_util.hpp"

#include <iostream>

#include "kinetri/scene/reader.hpp"

namespace kinetri::cli {

std::optional<scene::Scene> load_scene_or_report(const std::string& file) {
  auto r = scene::read_scene(file);
  if (!r) {
    std::cerr << r.error().format() << "\n";
    return std::nullopt;
  }
  return std::move(r).value();
}

std::vector<geometry::Disc<double>> predicate_discs(const scene::Scene& s) {
  std::vector<geometry::Disc<double>> out;
  out.reserve(s.discs.size());
  for (const auto& d : s.discs) out.push_back({d.x, d.y, d.r});
  return out;
}

}  // namespace kinetri::cli
