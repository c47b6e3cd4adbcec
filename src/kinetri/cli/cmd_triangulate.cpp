// `kinetri triangulate SCENE.json`: the regular triangulation of the discs at t = 0 by one
// of the two constructions, checked by is_valid (exact predicates), optionally compared
// with CGAL, summarised on stdout and drawn as SVG. A periodic scene (docs/periodic.md)
// gets the engine's own triangulation of the torus (a cylinder's walled direction padded),
// checked by the exact torus check, compared with CGAL's triangulation of the 3 x 3
// copies (verify/periodic_checks), and drawn with the edges across the seam.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "kinetri/cli/cli_util.hpp"
#include "kinetri/cli/commands.hpp"
#include "kinetri/geometry/filtered_predicates.hpp"
#include "kinetri/io/atomic_file.hpp"
#include "kinetri/io/svg.hpp"
#include "kinetri/kinetic/engine.hpp"
#include "kinetri/kinetic/from_scene.hpp"
#include "kinetri/triangulation/regular_triangulation.hpp"
#include "verify/cgal_oracle.hpp"
#include "verify/periodic_checks.hpp"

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

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

using Segment = std::array<double, 4>;  // x1, y1, x2, y2

/// The picture of a torus triangulation: render_svg's discs and the edges inside the box,
/// plus each edge across the seam drawn from both of its ends towards the other end's
/// image, clipped to the box (so it leaves through one side and comes back through the
/// opposite one), in its own group ("seam", orange); a cylinder's edges across the padded
/// seam (beyond its walls) likewise, grey and dashed ("padded-seam").
std::string periodic_svg(const scene::Scene& sc, const io::SvgOptions& so, const std::vector<Segment>& seam,
                         const std::vector<Segment>& padded) {
  std::string s = io::render_svg(sc, so);
  double rmin = std::max(sc.width, sc.height);
  for (const auto& d : sc.discs) rmin = std::min(rmin, d.r);
  const double edge_w = std::min(std::max(sc.width, sc.height) / 800, 0.2 * rmin);
  std::string g = "<clipPath id=\"torus-box\"><rect x=\"0\" y=\"0\" width=\"" + num(sc.width) +
                  "\" height=\"" + num(sc.height) + "\"/></clipPath>\n";
  const auto group = [&](const char* id, const std::string& style, const std::vector<Segment>& lines) {
    if (lines.empty()) return;
    g += std::string("<g id=\"") + id + "\" clip-path=\"url(#torus-box)\" stroke-linecap=\"round\" " + style + ">\n";
    for (const auto& l : lines)
      g += "<line x1=\"" + num(l[0]) + "\" y1=\"" + num(l[1]) + "\" x2=\"" + num(l[2]) + "\" y2=\"" +
           num(l[3]) + "\"/>\n";
    g += "</g>\n";
  };
  group("seam", "stroke=\"#e07000\" stroke-width=\"" + num(2 * edge_w) + "\"", seam);
  group("padded-seam",
        "stroke=\"#808080\" stroke-width=\"" + num(edge_w) + "\" stroke-dasharray=\"" + num(4 * edge_w) + " " +
            num(4 * edge_w) + "\"",
        padded);
  // Inside render_svg's flipped (y up) group, before the box outline.
  const std::size_t at = s.find("<rect id=\"box\"");
  s.insert(at == std::string::npos ? s.rfind("</svg>") : at, g);
  return s;
}

/// `kinetri triangulate` of a periodic scene: the triangulation the engine builds.
int run_triangulate_periodic(const TriangulateOptions& o, const scene::Scene& sc) {
  namespace tri = triangulation;
  const std::string where = sc.periodic_x && sc.periodic_y ? "x and y" : sc.periodic_x ? "x" : "y";
  if (o.method != "incremental") {
    std::cerr << o.scene << ": periodic: the scene is periodic in " << where << ", and --method " << o.method
              << " builds planar triangulations only; the torus's is built from the 3 x 3 periodic copies "
                 "(--method incremental, the default)\n";
    return kExitBadInput;
  }
  std::optional<kinetic::Engine<double>> engine;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    engine.emplace(kinetic::engine_config(sc));
  } catch (const kinetic::UnsupportedScene& e) {
    std::cerr << o.scene << ": periodic: cannot triangulate the scene periodic in " << where << ": " << e.what()
              << "\n";
    return kExitBadInput;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const tri::Tds& tds = engine->tds();
  const tri::Corners& cells = engine->corner_cells();
  const double lx = engine->period_x(), ly = engine->period_y();
  std::ostringstream why;
  const bool valid = engine->triangulation_is_valid(&why);
  const bool cylinder = sc.periodic_x != sc.periodic_y;
  const tri::Cell padded = !cylinder ? tri::Cell{0, 0} : sc.periodic_x ? tri::Cell{0, 1} : tri::Cell{1, 0};

  // Edges inside the box (offset 0: the scene's positions at t = 0 are in the box) and the
  // seam's, each from both ends.
  std::vector<Pair> inside;
  std::vector<Segment> seam_lines, padded_lines;
  std::size_t edges = 0, seam = 0, padded_seam = 0;
  tds.for_each_edge([&](tri::HalfEdge h) {
    ++edges;
    const auto u = tds.origin(h), w = tds.target(h);
    const tri::Cell c = tri::edge_offset(cells, h);
    if (c == tri::Cell{0, 0}) {
      inside.emplace_back(std::min(u, w), std::max(u, w));
      return;
    }
    ++seam;
    const bool beyond_walls = c.x * padded.x + c.y * padded.y != 0;
    padded_seam += beyond_walls;
    const auto& a = sc.discs[u];
    const auto& b = sc.discs[w];
    const double sx = c.x * lx, sy = c.y * ly;
    std::vector<Segment>& to = beyond_walls ? padded_lines : seam_lines;
    to.push_back({a.x, a.y, b.x + sx, b.y + sy});
    to.push_back({b.x, b.y, a.x - sx, a.y - sy});
  });
  std::sort(inside.begin(), inside.end());

  bool cgal_ok = true;
  std::string cgal_line;
  if (o.check) {
    const verify::PeriodicOracleComparison cmp =
        verify::compare_with_cgal_periodic(tds, cells, engine->discs_exact(), lx, ly);
    cgal_ok = cmp.mismatched.empty() && cmp.missing.empty() && cmp.uncertified == 0 && cmp.hidden.empty();
    char buf[320];
    if (cgal_ok)
      std::snprintf(buf, sizeof buf,
                    "agrees (%llu edges at the central copies, %llu co-power-circular diagonals differ; "
                    "%llu weighted points of the 3 x 3 copies)",
                    static_cast<unsigned long long>(cmp.cgal_edges),
                    static_cast<unsigned long long>(cmp.degenerate_differences),
                    static_cast<unsigned long long>(cmp.copies));
    else
      std::snprintf(buf, sizeof buf,
                    "DISAGREES: %zu edges only here, %zu only in CGAL, %zu hidden, %llu faces not certified",
                    cmp.mismatched.size(), cmp.missing.size(), cmp.hidden.size(),
                    static_cast<unsigned long long>(cmp.uncertified));
    cgal_line = buf;
  }

  std::string svg_error;
  if (!o.svg.empty()) {
    io::SvgOptions so;
    so.edges = inside;
    so.title = (sc.name.empty() ? o.scene : sc.name) + " (periodic in " + where + ")";
    so.caption = "periodic in " + where + ": seam edges orange" + (cylinder ? ", padded seam grey" : "");
    svg_error = io::atomic_write(o.svg, periodic_svg(sc, so, seam_lines, padded_lines));
  }

  if (!o.quiet) {
    std::size_t vertices = 0;
    for (std::size_t v = 0; v < sc.discs.size(); ++v) vertices += tds.contains(static_cast<tri::VertexId>(v));
    std::printf("scene     %s (%s)\n", o.scene.c_str(), sc.name.c_str());
    std::printf("method    periodic (3 x 3 copies, incremental)\n");
    if (cylinder)
      std::printf("periodic  %s (walls %s; period %s padded to %.17g)\n", where.c_str(),
                  sc.periodic_x ? "bottom and top" : "left and right", sc.periodic_x ? "y" : "x",
                  sc.periodic_x ? ly : lx);
    else
      std::printf("periodic  x and y (torus %.17g x %.17g)\n", lx, ly);
    std::printf("dimension 2\n");
    std::printf("discs     %zu\nvertices  %zu\nhidden    0\nedges     %zu\nfaces     %llu\n", sc.discs.size(),
                vertices, edges, static_cast<unsigned long long>(tds.num_faces()));
    std::printf("seam      %zu", seam);
    if (cylinder) std::printf(" (%zu across the padded seam)", padded_seam);
    std::printf("\n");
    std::printf("build     %.3f ms (the engine's construction)\n", ms);
    std::printf("valid     %s\n", valid ? "yes" : "no");
    if (o.check) std::printf("cgal      %s\n", cgal_line.c_str());
    if (!o.svg.empty() && svg_error.empty()) std::printf("svg       %s\n", o.svg.c_str());
  }
  if (!valid) std::cerr << o.scene << ": periodic triangulation is not valid: " << why.str() << "\n";
  if (!cgal_ok) std::cerr << o.scene << ": CGAL comparison: " << cgal_line << "\n";
  if (!svg_error.empty()) {
    std::cerr << svg_error << "\n";
    return kExitBadInput;
  }
  return valid && cgal_ok ? kExitOk : kExitInvariant;
}

int run_triangulate(const TriangulateOptions& o) {
  namespace tri = triangulation;
  auto sc = load_scene_or_report(o.scene);
  if (!sc) return kExitBadInput;
  if (sc->periodic_x || sc->periodic_y) return run_triangulate_periodic(o, *sc);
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
