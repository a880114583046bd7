// PNG picture of a 2D frame field, drawn with cairo: facets (tinted where directions
// are fixed), the boundary, a skewed cross per facet of a uniform subsample, the
// singularities as coloured dots, and a legend. Output is deterministic.
#include <cairo.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <unordered_map>

#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/png_canvas.h"

namespace skewframe {
namespace {

struct Rgb {
  double r, g, b;
};
constexpr Rgb kFacet{0.90, 0.90, 0.90}, kFixed1{0.76, 0.86, 0.98}, kFixed2{1.00, 0.84, 0.64},
    kWire{0.78, 0.78, 0.78}, kU{0.05, 0.15, 0.60}, kV{0.65, 0.05, 0.05};

void set_colour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

Rgb singularity_colour(double index) {
  switch (static_cast<int>(std::lround(4 * index))) {
    case 1: return {0.90, 0.08, 0.08};   // +1/4 red
    case -1: return {0.10, 0.30, 0.95};  // -1/4 blue
    case 2: return {0.85, 0.10, 0.85};   // +1/2 magenta
    case -2: return {0.10, 0.80, 0.85};  // -1/2 cyan
    default: return {0.15, 0.70, 0.20};  // other green
  }
}

// Maps plane coordinates to pixels: the vertex bounding box fitted into the image with
// a margin, centred, y axis up.
struct PixelMap {
  Vec2 lo;
  double scale = 1, ox = 0, oy = 0;
  int width = 0, height = 0, margin = 0;

  PixelMap(const TriMesh2D& mesh, int long_side) {
    lo = mesh.vertices.empty() ? Vec2(0, 0) : mesh.vertices[0];
    Vec2 hi = lo;
    for (const Vec2& p : mesh.vertices) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    const Vec2 ext = hi - lo;
    margin = static_cast<int>(std::lround(0.05 * long_side));
    const double big = std::max(ext.x(), ext.y());
    scale = big > 0 ? (long_side - 2.0 * margin) / big : 1.0;
    const int short_side = std::min(
        long_side, 2 * margin + 1 + static_cast<int>(std::ceil(std::min(ext.x(), ext.y()) * scale)));
    width = ext.x() >= ext.y() ? long_side : short_side;
    height = ext.x() >= ext.y() ? short_side : long_side;
    ox = 0.5 * (width - ext.x() * scale);
    oy = 0.5 * (height - ext.y() * scale);
  }
  Vec2 operator()(const Vec2& p) const {
    return {ox + (p.x() - lo.x()) * scale, height - (oy + (p.y() - lo.y()) * scale)};
  }
};

void triangle_path(cairo_t* cr, const TriMesh2D& mesh, const PixelMap& px, int t) {
  for (int k = 0; k < 3; ++k) {
    const Vec2 p = px(mesh.vertices[mesh.triangles[t][k]]);
    k == 0 ? cairo_move_to(cr, p.x(), p.y()) : cairo_line_to(cr, p.x(), p.y());
  }
  cairo_close_path(cr);
}

void segment(cairo_t* cr, const Vec2& a, const Vec2& b) {
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
}

void draw_facets(cairo_t* cr, const FieldView2D& view, const PixelMap& px) {
  const TriMesh2D& mesh = view.mesh;
  const auto& fc = view.constraints.facets;
  // One path per colour, filled once: the triangles of a colour are one region to
  // cairo, so no seam shows between them (filling and stroking each triangle on its own
  // hid the seams; the 36k-triangle plate's write phase went 0.71 -> 0.47 s on one
  // thread, docs/benchmarks.md). The whole domain first, then the fixed facets over it.
  auto fill = [&](const Rgb& colour, auto&& take) {
    bool any = false;
    for (int t = 0; t < mesh.num_facets(); ++t) {
      if (!take(t)) continue;
      triangle_path(cr, mesh, px, t);
      any = true;
    }
    if (!any) return;
    set_colour(cr, colour);
    cairo_fill(cr);
  };
  auto kind = [&](int t) {  // 0 free, 1 one fixed direction, 2 two / corner / user
    const FacetConstraint2D c = fc.empty() ? FacetConstraint2D{} : fc[t];
    const bool strong = c.count >= 2 || c.source == ConstraintSource::Corner || c.source == ConstraintSource::User;
    return c.count == 0 ? 0 : strong ? 2 : 1;
  };
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  fill(kFacet, [](int) { return true; });
  fill(kFixed1, [&](int t) { return kind(t) == 1; });
  fill(kFixed2, [&](int t) { return kind(t) == 2; });
  // The mesh edges, when the mesh is coarse enough for them to be seen.
  const auto& topo = view.topo;
  double len = 0;
  for (const Seg& e : topo.edges)
    len += (mesh.vertices[e[0]] - mesh.vertices[e[1]]).norm() * px.scale;
  if (!topo.edges.empty() && len / topo.edges.size() >= 24) {
    set_colour(cr, kWire);
    cairo_set_line_width(cr, 0.7);
    for (int e : topo.pairs)
      segment(cr, px(mesh.vertices[topo.edges[e][0]]), px(mesh.vertices[topo.edges[e][1]]));
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  for (int e : topo.boundary_edges)
    segment(cr, px(mesh.vertices[topo.edges[e][0]]), px(mesh.vertices[topo.edges[e][1]]));
  cairo_stroke(cr);
}

void draw_crosses(cairo_t* cr, const FieldView2D& view, const PixelMap& px, int max_crosses) {
  double spacing = 0;
  const std::vector<int> facets = render_cross_facets_2d(view.mesh, max_crosses, &spacing);
  const double half = 0.4 * spacing * px.scale;  // half length in pixels
  cairo_set_line_width(cr, std::clamp(0.1 * half, 1.2, 2.5));
  const std::vector<Vec2>* dirs[2] = {&view.field.ub, &view.field.vb};
  for (int k = 0; k < 2; ++k) {
    set_colour(cr, k == 0 ? kU : kV);
    for (int t : facets) {
      const Vec2 c = px(view.mesh.centroid(t));
      Vec2 d = line_direction((*dirs[k])[t]);
      d = Vec2(d.x(), -d.y()) * half;  // y axis points down in the image
      segment(cr, c - d, c + d);
    }
    cairo_stroke(cr);
  }
}

void dot(cairo_t* cr, const Vec2& p, double radius, const Rgb& fill) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, p.x(), p.y(), radius, 0, 2 * kPi);
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, std::max(1.0, 0.2 * radius));
  cairo_stroke(cr);
}

// One row of legend items in the top margin.
void draw_legend(cairo_t* cr, const FieldView2D& view, const PixelMap& px, double radius) {
  const double font = std::max(12.0, 0.014 * std::max(px.width, px.height));
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, font);
  const double y = 0.5 * px.margin;
  double x = px.margin;
  auto label = [&](const char* text) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x, y + 0.35 * font);
    cairo_show_text(cr, text);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, text, &ext);
    x += ext.x_advance + 1.5 * font;
  };
  auto line_item = [&](const Rgb& c, const char* text) {
    set_colour(cr, c);
    cairo_set_line_width(cr, 2.5);
    segment(cr, {x, y}, {x + 1.6 * font, y});
    cairo_stroke(cr);
    x += 2.0 * font;
    label(text);
  };
  auto dot_item = [&](double index, const char* text) {
    dot(cr, {x + radius, y}, radius, singularity_colour(index));
    x += 2 * radius + 0.4 * font;
    label(text);
  };
  auto box_item = [&](const Rgb& c, const char* text) {
    cairo_rectangle(cr, x, y - 0.5 * font, font, font);
    set_colour(cr, c);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    x += 1.4 * font;
    label(text);
  };
  line_item(kU, "u");
  line_item(kV, "v");
  dot_item(0.25, "+1/4");
  dot_item(-0.25, "-1/4");
  bool half_plus = false, half_minus = false, other = false;
  for (const Singularity2D& s : view.singularities) {
    const long q = std::lround(4 * s.index);
    half_plus |= q == 2, half_minus |= q == -2, other |= std::abs(q) > 2;
  }
  if (half_plus) dot_item(0.5, "+1/2");
  if (half_minus) dot_item(-0.5, "-1/2");
  if (other) dot_item(1.0, "other");
  box_item(kFixed1, "1 fixed");
  box_item(kFixed2, "2 fixed / corner / user");
}

}  // namespace

// The grid spacing starts from the area per cross and grows by 10% until at most
// max_crosses cells are occupied; it never goes below the mean facet size (about one
// cross per facet on coarse meshes).
std::vector<int> render_cross_facets_2d(const TriMesh2D& mesh, int max_crosses,
                                        double* spacing) {
  const int nf = mesh.num_facets();
  if (spacing) *spacing = 0;
  if (nf == 0 || max_crosses <= 0) return {};
  const double area = mesh.total_area();
  double h = std::sqrt(area / std::min(nf, max_crosses));
  Vec2 lo = mesh.vertices[0];
  for (const Vec2& p : mesh.vertices) lo = lo.cwiseMin(p);
  for (;;) {
    struct Best { int facet; double d2; };
    std::unordered_map<long long, Best> cells;
    for (int t = 0; t < nf; ++t) {
      const Vec2 c = mesh.centroid(t);
      const long long i = static_cast<long long>(std::floor((c.x() - lo.x()) / h));
      const long long j = static_cast<long long>(std::floor((c.y() - lo.y()) / h));
      const Vec2 centre = lo + h * Vec2(i + 0.5, j + 0.5);
      const double d2 = (c - centre).squaredNorm();
      auto [it, fresh] = cells.try_emplace((i << 31) + j, Best{t, d2});
      if (!fresh && d2 < it->second.d2) it->second = {t, d2};
    }
    if (static_cast<int>(cells.size()) <= max_crosses) {
      std::vector<int> out;
      for (const auto& [key, best] : cells) out.push_back(best.facet);
      std::sort(out.begin(), out.end());
      if (spacing) *spacing = h;
      return out;
    }
    h *= 1.1;
  }
}

void render_field_png_2d(const std::string& path, const FieldView2D& view,
                         const RenderOptions2D& opt) {
  if (view.mesh.is_surface()) return render_field_png_surface(path, view, opt);
  const int long_side = std::clamp(opt.long_side_px, 1000, 16384);
  const PixelMap px(view.mesh, long_side);
  const PngCanvas canvas(path, px.width, px.height);
  cairo_t* cr = canvas.cr();
  draw_facets(cr, view, px);
  draw_crosses(cr, view, px, opt.max_crosses);
  const double radius = 0.01 * long_side;
  for (const Singularity2D& s : view.singularities)
    dot(cr, px(s.position), radius, singularity_colour(s.index));
  draw_legend(cr, view, px, 0.6 * radius);
  canvas.save();
}

}  // namespace skewframe
