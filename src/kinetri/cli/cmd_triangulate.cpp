// `kinetri triangulate SCENE.json`: the regular triangulation of the discs at t = 0 by one
// of the two constructions, checked by is_valid (exact predicates), optionally compared
// with CGAL, summarised on stdout and drawn as SVG.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "kinetri/cli/cli_util.hpp"
#include "kinetri/cli/commands.hpp"
#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/io/svg.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "verify/cgal_oracle.hpp"

namespace kinetri::cli {
namespace {

struct TriangulateOptions {
  std::string scene;
  std::string method = "incremental";
  std::string svg = "out/triangulation.svg";
  bool check = false;
  bool quiet = false;
};

using Pair = std::pair<std::uint32_t, std::uint32_t>;

int run_triangulate(const TriangulateOptions& o) {
  namespace tri = triangulation;
  auto sc = load_scene_or_report(o.scene);
  if (!sc) return kExitBadInput;
  const auto discs = predicate_discs(*sc);
  const tri::StaticGeometry geom(discs);
  tri::Tds tds(discs.size());

  geometry::filter_stats() = {};
  const auto t0 = std::chrono::steady_clock::now();
  const tri::BuildResult br =
      o.method == "sweep" ? tri::build_sweep(tds, geom) : tri::build_incremental(tds, geom);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const geometry::FilterStats fs = geometry::filter_stats();

  std::ostringstream why;
  const bool valid = br.ok && tri::is_valid(tds, geom, &why);

  // Finite edges and hull edges, as sorted disc-index pairs.
  std::vector<Pair> edges, hull;
  std::map<Pair, tri::HalfEdge> edge_of;
  if (br.ok) {
    tds.for_each_edge([&](tri::HalfEdge h) {
      const auto a = tds.origin(h), b = tds.target(h);
      if (a == tri::kInfinite || b == tri::kInfinite) return;
      const Pair p{std::min(a, b), std::max(a, b)};
      edges.push_back(p);
      edge_of[p] = h;
      if (tds.is_infinite(tri::face_of(h)) || tds.is_infinite(tri::face_of(tds.twin(h)))) hull.push_back(p);
    });
    if (br.dimension < 2) {
      // All centres collinear (or fewer than three): no 2-D faces exist, and the regular
      // triangulation is the chain of visible vertices in lexicographic order.
      std::vector<tri::VertexId> chain;
      for (tri::VertexId v = 0; v < discs.size(); ++v)
        if (!std::binary_search(br.hidden.begin(), br.hidden.end(), v)) chain.push_back(v);
      std::sort(chain.begin(), chain.end(), [&](auto a, auto b) { return geom.less_xy(a, b); });
      for (std::size_t k = 1; k < chain.size(); ++k)
        edges.push_back({std::min(chain[k - 1], chain[k]), std::max(chain[k - 1], chain[k])});
      hull = edges;
    }
    std::sort(edges.begin(), edges.end());
    std::sort(hull.begin(), hull.end());
  }

  bool cgal_ok = true;
  std::string cgal_line;
  if (o.check && br.ok) {
    const auto ref = verify::cgal_regular_triangulation(discs);
    std::vector<Pair> only_ours, only_cgal;
    std::set_difference(edges.begin(), edges.end(), ref.edges.begin(), ref.edges.end(),
                        std::back_inserter(only_ours));
    std::set_difference(ref.edges.begin(), ref.edges.end(), edges.begin(), edges.end(),
                        std::back_inserter(only_cgal));
    // Where four discs are co-power-circular both diagonals are regular and CGAL may pick
    // the other one; such an edge has conflict exactly zero. Anything else is a real
    // disagreement.
    std::size_t degenerate = 0;
    for (const auto& p : only_ours)
      if (edge_of.count(p) && tri::edge_conflict(tds, geom, edge_of[p]) == Sign::zero) ++degenerate;
    std::vector<tri::VertexId> hidden(br.hidden.begin(), br.hidden.end());
    const bool same_hidden = std::vector<std::uint32_t>(hidden.begin(), hidden.end()) == ref.hidden;
    const bool same_dim = std::min(br.dimension, 2) == ref.dimension ||
                          (discs.empty() && ref.dimension < 0);
    cgal_ok = same_dim && same_hidden && only_ours.size() == only_cgal.size() &&
              degenerate == only_ours.size();
    char buf[256];
    if (!same_dim)
      std::snprintf(buf, sizeof buf, "DISAGREES: dimension %d here, %d in CGAL", br.dimension, ref.dimension);
    else if (only_ours.empty() && only_cgal.empty() && same_hidden)
      std::snprintf(buf, sizeof buf, "agrees (%zu edges, %zu hidden)", ref.edges.size(), ref.hidden.size());
    else
      std::snprintf(buf, sizeof buf,
                    "%s: %zu edges only here, %zu only in CGAL (%zu of ours co-power-circular), hidden %s",
                    cgal_ok ? "agrees up to co-power-circular diagonals" : "DISAGREES", only_ours.size(),
                    only_cgal.size(), degenerate, same_hidden ? "equal" : "differ");
    cgal_line = buf;
  }

  std::string svg_error;
  if (!o.svg.empty()) {
    io::SvgOptions so;
    so.edges = edges;
    so.hull = hull;
    so.title = (sc->name.empty() ? o.scene : sc->name) + " (" + o.method + ")";
    svg_error = io::write_svg(o.svg, *sc, so);
  }

  if (!o.quiet) {
    std::size_t vertices = 0;
    for (std::size_t v = 0; v < discs.size(); ++v) vertices += tds.contains(static_cast<tri::VertexId>(v));
    if (br.ok && br.dimension < 2) vertices = discs.size() - br.hidden.size();  // no faces to hold them
    std::printf("scene     %s (%s)\n", o.scene.c_str(), sc->name.c_str());
    std::printf("method    %s\n", o.method.c_str());
    std::printf("dimension %d\n", br.dimension);
    std::printf("discs     %zu\nvertices  %zu\nhidden    %zu\nedges     %zu\nhull      %zu\n", discs.size(),
                vertices, br.hidden.size(), edges.size(), hull.size());
    std::printf("flips     %llu (2-2), %llu removals (3-1)\n", static_cast<unsigned long long>(br.flips),
                static_cast<unsigned long long>(br.removals));
    std::printf("build     %.3f ms\n", ms);
    std::printf("filter    orient %llu calls, %llu exact; power %llu calls, %llu exact\n",
                static_cast<unsigned long long>(fs.orient_calls), static_cast<unsigned long long>(fs.orient_exact),
                static_cast<unsigned long long>(fs.power_calls), static_cast<unsigned long long>(fs.power_exact));
    std::printf("valid     %s\n", valid ? "yes" : "no");
    if (o.check) std::printf("cgal      %s\n", br.ok ? cgal_line.c_str() : "not compared (build failed)");
    if (!o.svg.empty() && svg_error.empty()) std::printf("svg       %s\n", o.svg.c_str());
  }
  if (!br.ok) std::cerr << o.scene << ": " << o.method << " construction failed: " << br.error << "\n";
  else if (!valid) std::cerr << o.scene << ": triangulation is not valid: " << why.str() << "\n";
  if (!cgal_ok) std::cerr << o.scene << ": CGAL comparison: " << cgal_line << "\n";
  if (!svg_error.empty()) {
    std::cerr << svg_error << "\n";
    return kExitBadInput;
  }
  return valid && cgal_ok ? kExitOk : kExitInvariant;
}

}  // namespace

void add_triangulate(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<TriangulateOptions>();
  auto* cmd = app.add_subcommand(
      "triangulate", "Build the regular triangulation of a scene, print a summary, write an SVG");
  cmd->add_option("scene", opt->scene, "Scene file (JSON, docs/scene-format.md)")->required();
  cmd->add_option("--method", opt->method, "Construction: incremental (Edelsbrunner-Shah) or sweep (seed paper)")
      ->check(CLI::IsMember({"incremental", "sweep"}));
  cmd->add_option("--svg", opt->svg, "SVG output file (empty: none)")->capture_default_str();
  cmd->add_flag("--check", opt->check, "Compare the edge set with CGAL's Regular_triangulation_2");
  cmd->add_flag("--quiet", opt->quiet, "Print nothing but errors");
  cmd->callback([opt, &exit_code] { exit_code = run_triangulate(*opt); });
}

}  // namespace kinetri::cli
