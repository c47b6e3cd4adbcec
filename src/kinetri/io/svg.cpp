#include "kinetri/io/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kinetri/io/atomic_file.hpp"

namespace kinetri::io {
namespace {

// 10 significant digits: sub-micrometre detail in a metre box, and files stay small.
void put(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  s += buf;
}

}  // namespace

std::string svg_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svg_open(double px_w, double px_h, double x, double y, double w, double h, const std::string& title) {
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"";
  put(s, px_w);
  s += "\" height=\"";
  put(s, px_h);
  s += "\" viewBox=\"";
  for (double v : {x, y, w}) {
    put(s, v);
    s += " ";
  }
  put(s, h);
  s += "\">\n<title>" + svg_escape(title) + "</title>\n<rect x=\"";
  put(s, x);
  s += "\" y=\"";
  put(s, y);
  s += "\" width=\"";
  put(s, w);
  s += "\" height=\"";
  put(s, h);
  s += "\" fill=\"white\"/>\n";
  return s;
}

std::string svg_circle(double cx, double cy, double r, std::uint32_t rgb) {
  std::string s = "<circle cx=\"";
  put(s, cx);
  s += "\" cy=\"";
  put(s, cy);
  s += "\" r=\"";
  put(s, r);
  s += "\" fill=\"" + scene::colour_hex(rgb) + "\"/>\n";
  return s;
}

std::string svg_text(double x, double y, double size, const std::string& text, const std::string& attributes) {
  std::string s = "<text transform=\"translate(";
  put(s, x);
  s += " ";
  put(s, y);
  s += ") scale(";
  put(s, size / 100);
  s += ")\" font-family=\"sans-serif\" font-size=\"100\"";
  if (!attributes.empty()) s += " " + attributes;
  s += '>';  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on ">" + string
  s += svg_escape(text);
  s += "</text>\n";
  return s;
}

namespace {

void lines(std::string& s, const scene::Scene& sc, const std::vector<IndexPair>& pairs) {
  for (const auto& [a, b] : pairs) {
    if (a >= sc.discs.size() || b >= sc.discs.size()) continue;
    s += "<line x1=\"";
    put(s, sc.discs[a].x);
    s += "\" y1=\"";
    put(s, sc.discs[a].y);
    s += "\" x2=\"";
    put(s, sc.discs[b].x);
    s += "\" y2=\"";
    put(s, sc.discs[b].y);
    s += "\"/>\n";
  }
}

}  // namespace

std::string render_svg(const scene::Scene& sc, const SvgOptions& opt) {
  const double W = sc.width, H = sc.height, L = std::max(W, H);
  const double margin = 0.02 * L + std::max(0.0, opt.reach);
  const double band = opt.caption.empty() ? 0 : 0.06 * L;  // caption band above the box
  // Strokes scale with the scene: the box outline is 1/400 of its size, triangulation
  // lines a fifth of the smallest radius (so they never hide a disc), capped by the box.
  double rmin = L;
  for (const auto& d : sc.discs) rmin = std::min(rmin, d.r);
  const double box_w = L / 400, edge_w = std::min(L / 800, 0.2 * rmin), hull_w = 2 * edge_w;
  const double vw = W + 2 * margin, vh = H + 2 * margin + band, vl = std::max(vw, vh);
  const double px_w = std::max(1.0, opt.pixels * vw / vl), px_h = std::max(1.0, opt.pixels * vh / vl);

  std::string s;
  s.reserve(400 + 90 * sc.discs.size() + 70 * (opt.edges.size() + opt.hull.size()));
  s += svg_open(std::round(px_w), std::round(px_h), -margin, -margin - band, vw, vh,
                opt.title.empty() ? sc.name : opt.title);
  if (!opt.caption.empty()) {
    // Outside the flipped group, so the text reads upright; SVG y grows downwards here.
    s += svg_text(0, -margin - 0.25 * band, 0.6 * band, opt.caption, "id=\"caption\" fill=\"black\"");
  }
  // y up: scene point (x, y) is drawn at (x, H - y).
  s += "<g transform=\"matrix(1 0 0 -1 0 ";
  put(s, H);
  s += ")\">\n<g id=\"discs\" stroke=\"none\">\n";
  for (const auto& d : sc.discs) s += svg_circle(d.x, d.y, d.r, d.colour);
  s += "</g>\n";
  if (!opt.edges.empty()) {
    s += "<g id=\"edges\" stroke=\"#202020\" stroke-opacity=\"0.6\" stroke-linecap=\"round\" stroke-width=\"";
    put(s, edge_w);
    s += "\">\n";
    lines(s, sc, opt.edges);
    s += "</g>\n";
  }
  if (!opt.hull.empty()) {
    s += "<g id=\"hull\" stroke=\"#d04000\" stroke-linecap=\"round\" stroke-width=\"";
    put(s, hull_w);
    s += "\">\n";
    lines(s, sc, opt.hull);
    s += "</g>\n";
  }
  s += "<rect id=\"box\" x=\"0\" y=\"0\" width=\"";
  put(s, W);
  s += "\" height=\"";
  put(s, H);
  if (opt.walls) {
    // The box at rest as a reference, then the walls where they are.
    s += "\" fill=\"none\" stroke=\"#909090\" stroke-dasharray=\"";
    put(s, 4 * box_w);
    s += " ";
    put(s, 4 * box_w);
    s += "\" stroke-width=\"";
    put(s, 0.5 * box_w);
    s += "\"/>\n<rect id=\"walls\" x=\"";
    put(s, opt.walls->left);
    s += "\" y=\"";
    put(s, opt.walls->bottom);
    s += "\" width=\"";
    put(s, opt.walls->right - opt.walls->left);
    s += "\" height=\"";
    put(s, opt.walls->top - opt.walls->bottom);
    s += "\" fill=\"none\" stroke=\"black\" stroke-width=\"";
    put(s, 1.5 * box_w);
  } else {
    s += "\" fill=\"none\" stroke=\"black\" stroke-width=\"";
    put(s, box_w);
  }
  s += "\"/>\n</g>\n</svg>\n";
  return s;
}

std::string write_svg(const std::string& file, const scene::Scene& scene, const SvgOptions& options) {
  return atomic_write(file, render_svg(scene, options));
}

}  // namespace kinetri::io
