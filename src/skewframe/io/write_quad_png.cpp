// PNG of 2D quad meshes over their domain, drawn with cairo (see quad_outputs_2d.h).
// Output is deterministic.
#include <cairo.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "skewframe/io/png_canvas.h"
#include "skewframe/io/quad_outputs_2d.h"

namespace skewframe {

namespace {

struct PanelMap {
  Vec2 lo;
  double scale = 1, ox = 0, oy = 0;
  int width = 0, height = 0;
  Vec2 operator()(const Vec2& p) const {
    return {ox + (p.x() - lo.x()) * scale, height - (oy + (p.y() - lo.y()) * scale)};
  }
};

PanelMap panel_map(const TriMesh2D& mesh, int long_side) {
  PanelMap m;
  m.lo = mesh.vertices.empty() ? Vec2(0, 0) : mesh.vertices[0];
  Vec2 hi = m.lo;
  for (const Vec2& p : mesh.vertices) { m.lo = m.lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  const Vec2 ext = hi - m.lo;
  const double margin = 0.05 * long_side + 30;  // room for the title
  const double big = std::max({ext.x(), ext.y(), 1e-300});
  m.scale = (long_side - 2 * margin) / big;
  m.width = ext.x() >= ext.y() ? long_side : static_cast<int>(2 * margin + ext.x() * m.scale);
  m.height = ext.x() >= ext.y() ? static_cast<int>(2 * margin + ext.y() * m.scale) : long_side;
  m.ox = 0.5 * (m.width - ext.x() * m.scale);
  m.oy = 0.5 * (m.height - ext.y() * m.scale);
  return m;
}

void seg(cairo_t* cr, const Vec2& a, const Vec2& b) {
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
}

void draw_panel(cairo_t* cr, const TriMesh2D& mesh, const TriTopology& topo,
                const std::vector<int>& corners, const QuadPanel& panel, const PanelMap& px,
                double x0) {
  cairo_save(cr);
  cairo_translate(cr, x0, 0);
  cairo_set_source_rgb(cr, 0.93, 0.93, 0.93);
  cairo_set_line_width(cr, 0.8);
  for (const Tri& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = px(mesh.vertices[t[k]]);
      k == 0 ? cairo_move_to(cr, p.x(), p.y()) : cairo_line_to(cr, p.x(), p.y());
    }
    cairo_close_path(cr);
    cairo_fill_preserve(cr);
    cairo_stroke(cr);
  }
  const QuadMesh2D& Q = *panel.quads;
  cairo_set_source_rgb(cr, 0.75, 0.85, 1.0);
  for (const auto& q : Q.quads) {
    for (int k = 0; k < 4; ++k) {
      const Vec2 p = px(Q.vertices[q[k]]);
      k == 0 ? cairo_move_to(cr, p.x(), p.y()) : cairo_line_to(cr, p.x(), p.y());
    }
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.35);
  cairo_set_line_width(cr, 1.2);
  for (const auto& q : Q.quads)
    for (int k = 0; k < 4; ++k) seg(cr, px(Q.vertices[q[k]]), px(Q.vertices[q[(k + 1) % 4]]));
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.5);
  for (int e : topo.boundary_edges) seg(cr, px(mesh.vertices[topo.edges[e][0]]), px(mesh.vertices[topo.edges[e][1]]));
  cairo_stroke(cr);
  const double r = std::max(4.0, 0.006 * std::max(px.width, px.height));
  for (int c : corners) {
    const Vec2 p = px(mesh.vertices[c]);
    cairo_rectangle(cr, p.x() - r, p.y() - r, 2 * r, 2 * r);
  }
  cairo_fill(cr);
  const auto val = quad_valences(Q);
  const auto bnd = quad_boundary_vertices(Q);
  for (int v = 0; v < Q.num_vertices(); ++v) {
    if (bnd[v] || val[v] == 4 || val[v] == 0) continue;
    if (val[v] == 3) cairo_set_source_rgb(cr, 0.9, 0.1, 0.1);
    else if (val[v] == 5) cairo_set_source_rgb(cr, 0.1, 0.3, 0.95);
    else cairo_set_source_rgb(cr, 0.15, 0.7, 0.2);
    const Vec2 p = px(Q.vertices[v]);
    cairo_arc(cr, p.x(), p.y(), r, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, std::max(14.0, 0.018 * std::max(px.width, px.height)));
  cairo_move_to(cr, 12, 28);
  cairo_show_text(cr, panel.title.c_str());
  cairo_restore(cr);
}


}  // namespace

void render_quads_png_2d(const std::string& path, const TriMesh2D& domain, const TriTopology& topo,
                         const std::vector<int>& corners, const std::vector<QuadPanel>& panels,
                         int long_side_px) {
  const int long_side = std::clamp(long_side_px, 200, 16384);
  const PanelMap px = panel_map(domain, long_side);
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const PngCanvas canvas(path, px.width * n, px.height);
  for (std::size_t i = 0; i < panels.size(); ++i)
    if (panels[i].quads) draw_panel(canvas.cr(), domain, topo, corners, panels[i], px, double(i) * px.width);
  canvas.save();
}

}  // namespace skewframe
