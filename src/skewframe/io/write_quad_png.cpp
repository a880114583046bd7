// PNG of 2D quad meshes over their domain, drawn with cairo (see quad_outputs_2d.h).
// Output is deterministic.
#include <cairo.h>

#include <algorithm>
#include <array>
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


// A quad mesh of a curved surface in the fixed 3D view of the surface pictures
// (png_canvas.h): the quads painted back to front, shaded by their normal (back faces
// darker) with their edges, then the domain's boundary edges and the irregular interior
// vertices where the quads in front do not hide them.
void draw_surface_panel(cairo_t* cr, const TriMesh2D& mesh, const TriTopology& topo, const QuadPanel& panel,
                        ViewProjection P, double x0, int width, int height, double side) {
  const QuadMesh2D& Q = *panel.quads;
  P.ox += x0;
  const int nq = Q.num_quads();
  std::vector<int> order(nq);
  std::vector<double> depth(nq);
  for (int i = 0; i < nq; ++i) {
    order[i] = i;
    Vec3 c = Vec3::Zero();
    for (int v : Q.quads[i]) c += 0.25 * Q.point3d(v);
    depth[i] = P.depth(c);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  DepthGrid grid(static_cast<int>(x0) + width, height, 3);
  const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();
  const double lw = std::max(1.0, side / 1400.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int i : order) {
    const auto& q = Q.quads[i];
    std::array<Vec2, 4> p;
    std::array<double, 4> z;
    for (int k = 0; k < 4; ++k) { p[k] = P.px(Q.point3d(q[k])); z[k] = P.depth(Q.point3d(q[k])); }
    grid.add({p[0], p[1], p[2]}, {z[0], z[1], z[2]});
    grid.add({p[0], p[2], p[3]}, {z[0], z[2], z[3]});
    const Vec3 va = (Q.point3d(q[2]) - Q.point3d(q[0])).cross(Q.point3d(q[3]) - Q.point3d(q[1]));
    const Vec3 n = P.R * (va.norm() > 0 ? Vec3(va.normalized()) : Vec3::UnitZ());
    const bool front = n.z() >= 0;
    const double lambert = std::abs(n.dot(light));
    const double g = front ? 0.55 + 0.4 * lambert : 0.35 + 0.25 * lambert;
    cairo_set_source_rgb(cr, 0.80 * g, 0.88 * g, 1.0 * g);
    for (int k = 0; k < 4; ++k) k == 0 ? cairo_move_to(cr, p[k].x(), p[k].y()) : cairo_line_to(cr, p[k].x(), p[k].y());
    cairo_close_path(cr);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.35);
    cairo_set_line_width(cr, 1.0 * lw);
    cairo_stroke(cr);
  }
  Vec3 lo = P.R * mesh.points[0], hi = lo;
  for (const Vec3& x : mesh.points) { lo = lo.cwiseMin(P.R * x); hi = hi.cwiseMax(P.R * x); }
  const double tol = 0.01 * std::max(hi.x() - lo.x(), hi.y() - lo.y());
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.2 * lw);
  for (int e : topo.boundary_edges) {
    const Vec3 a = mesh.points[topo.edges[e][0]], b = mesh.points[topo.edges[e][1]];
    const Vec3 m = 0.5 * (a + b);
    if (!grid.visible(P.px(m), P.depth(m), tol)) continue;
    seg(cr, P.px(a), P.px(b));
    cairo_stroke(cr);
  }
  const auto val = quad_valences(Q);
  const auto bnd = quad_boundary_vertices(Q);
  const double r = std::max(4.0, side / 180.0);
  for (int v = 0; v < Q.num_vertices(); ++v) {
    if (bnd[v] || val[v] == 4 || val[v] == 0) continue;
    const Vec2 c = P.px(Q.point3d(v));
    if (!grid.visible(c, P.depth(Q.point3d(v)), tol)) continue;
    if (val[v] == 3) cairo_set_source_rgb(cr, 0.9, 0.1, 0.1);
    else if (val[v] == 5) cairo_set_source_rgb(cr, 0.1, 0.3, 0.95);
    else cairo_set_source_rgb(cr, 0.15, 0.7, 0.2);
    cairo_arc(cr, c.x(), c.y(), r, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, std::max(14.0, 0.018 * side));
  cairo_move_to(cr, x0 + 12, 28);
  cairo_show_text(cr, panel.title.c_str());
}

void render_quads_png_surface(const std::string& path, const TriMesh2D& mesh, const TriTopology& topo,
                              const std::vector<QuadPanel>& panels, int long_side_px) {
  ViewProjection P;
  P.R = fixed_view_rotation();
  Vec3 lo = P.R * mesh.points[0], hi = lo;
  for (const Vec3& p : mesh.points) { lo = lo.cwiseMin(P.R * p); hi = hi.cwiseMax(P.R * p); }
  const int side = std::clamp(long_side_px, 200, 16384);
  const double ext_x = std::max(hi.x() - lo.x(), 1e-300), ext_y = std::max(hi.y() - lo.y(), 1e-300);
  const double margin = 0.06 * side + 30;  // room for the title
  const double scale = (side - 2 * margin) / std::max(ext_x, ext_y);
  const int width = ext_x >= ext_y ? side : std::max(200, int(std::ceil(ext_x * scale + 2 * margin)));
  const int height = ext_x >= ext_y ? std::max(200, int(std::ceil(ext_y * scale + 2 * margin))) : side;
  P.scale = scale;
  P.ox = margin - scale * lo.x();
  P.oy = height - margin + scale * lo.y();
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const PngCanvas canvas(path, width * n, height);
  for (std::size_t i = 0; i < panels.size(); ++i)
    if (panels[i].quads) draw_surface_panel(canvas.cr(), mesh, topo, panels[i], P, double(i) * width, width, height, side);
  canvas.save();
}

}  // namespace

void render_quads_png_2d(const std::string& path, const TriMesh2D& domain, const TriTopology& topo,
                         const std::vector<int>& corners, const std::vector<QuadPanel>& panels,
                         int long_side_px) {
  if (domain.is_surface()) {
    render_quads_png_surface(path, domain, topo, panels, long_side_px);
    return;
  }
  const int long_side = std::clamp(long_side_px, 200, 16384);
  const PanelMap px = panel_map(domain, long_side);
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const PngCanvas canvas(path, px.width * n, px.height);
  for (std::size_t i = 0; i < panels.size(); ++i)
    if (panels[i].quads) draw_panel(canvas.cr(), domain, topo, corners, panels[i], px, double(i) * px.width);
  canvas.save();
}

}  // namespace skewframe
