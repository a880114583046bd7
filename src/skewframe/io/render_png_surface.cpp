// PNG picture of a 2D field on a curved surface, drawn with cairo from the fixed oblique
// orthographic view of the 3D pictures (render_png_3d.cpp: rotation about z by -35 deg,
// then a tilt about x by -62 deg): the triangles shaded (Lambert, both sides lit, back
// faces darker) and painted back to front; on a subsample of facets (render_cross_facets
// _surface) a short frame cross, u blue and v red, drawn right after its triangle so that
// nearer triangles hide it (none on triangles seen from behind or at a grazing angle); then the feature curves and boundary edges, and the
// singularities as dots coloured by index (+1/4 red, -1/4 blue, others green), both
// only where the surface in front of them does not hide them (tested against the
// depth of the nearest triangle under the point). Output is deterministic.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/png_canvas.h"

namespace skewframe {

std::vector<int> render_cross_facets_surface(const TriMesh2D& mesh, int max_crosses) {
  // On a cubic grid over the bounding box, sized so that about max_crosses cells hold
  // a centroid: per cell, the facet whose centroid is nearest to the cell's centre.
  const int nf = mesh.num_facets();
  if (nf == 0 || max_crosses <= 0) return {};
  Vec3 lo = mesh.centroid3d(0), hi = lo;
  for (int t = 0; t < nf; ++t) { lo = lo.cwiseMin(mesh.centroid3d(t)); hi = hi.cwiseMax(mesh.centroid3d(t)); }
  double area = mesh.total_area();
  double h = std::sqrt(area / std::max(1, max_crosses));
  std::map<std::array<long long, 3>, std::pair<double, int>> best;
  for (int pass = 0; pass < 8; ++pass) {
    best.clear();
    for (int t = 0; t < nf; ++t) {
      const Vec3 c = mesh.centroid3d(t);
      std::array<long long, 3> key;
      Vec3 centre;
      for (int k = 0; k < 3; ++k) {
        key[k] = static_cast<long long>(std::floor((c[k] - lo[k]) / h));
        centre[k] = lo[k] + (key[k] + 0.5) * h;
      }
      const double d = (c - centre).squaredNorm();
      auto [it, inserted] = best.try_emplace(key, d, t);
      if (!inserted && d < it->second.first) it->second = {d, t};
    }
    if (static_cast<int>(best.size()) <= max_crosses) break;
    h *= 1.25;
  }
  std::vector<int> out;
  for (const auto& [key, v] : best) out.push_back(v.second);
  std::sort(out.begin(), out.end());
  if (static_cast<int>(out.size()) > max_crosses) out.resize(max_crosses);
  return out;
}

void render_field_png_surface(const std::string& path, const FieldView2D& view, const RenderOptions2D& opt) {
  const TriMesh2D& mesh = view.mesh;
  SKEWFRAME_CHECK(mesh.is_surface() && view.field.size() == mesh.num_facets());
  const int nf = mesh.num_facets();
  ViewProjection P;
  P.R = fixed_view_rotation();
  Vec3 lo = P.R * mesh.points[0], hi = lo;
  for (const Vec3& p : mesh.points) { lo = lo.cwiseMin(P.R * p); hi = hi.cwiseMax(P.R * p); }
  const int side = std::clamp(opt.long_side_px, 1000, 16384);
  const double ext_x = std::max(hi.x() - lo.x(), 1e-300), ext_y = std::max(hi.y() - lo.y(), 1e-300);
  const double margin = 0.06 * side;
  const double scale = (side - 2 * margin) / std::max(ext_x, ext_y);
  const int width = ext_x >= ext_y ? side : std::max(200, int(std::ceil(ext_x * scale + 2 * margin)));
  const int height = ext_x >= ext_y ? std::max(200, int(std::ceil(ext_y * scale + 2 * margin))) : side;
  P.scale = scale;
  P.ox = margin - scale * lo.x();
  P.oy = height - margin + scale * lo.y();

  const PngCanvas canvas(path, width, height);
  cairo_t* cr = canvas.cr();
  std::vector<int> order(nf);
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> depth(nf);
  for (int t = 0; t < nf; ++t) depth[t] = P.depth(mesh.centroid3d(t));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  std::vector<char> cross(nf, 0);
  for (int t : render_cross_facets_surface(mesh, opt.max_crosses)) cross[t] = 1;
  double h = 0;
  for (int t = 0; t < nf; ++t) h += std::sqrt(mesh.area(t));
  h = 0.45 * h / nf;  // half a cross arm, in model units
  // Cross arms: the subsample's spacing, at most three times the mean edge.
  const double arm = std::min(3 * h, 0.4 * std::sqrt(mesh.total_area() / std::max<std::size_t>(1, std::count(cross.begin(), cross.end(), 1))));
  const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();
  DepthGrid grid(width, height, 3);
  const double lw = std::max(1.0, side / 1400.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int t : order) {
    const auto& f = mesh.triangles[t];
    std::array<Vec2, 3> p;
    std::array<double, 3> z;
    for (int k = 0; k < 3; ++k) { p[k] = P.px(mesh.points[f[k]]); z[k] = P.depth(mesh.points[f[k]]); }
    grid.add(p, z);
    const Vec3 n = P.R * mesh.basis[t].n;
    const bool front = n.z() >= 0;
    const double lambert = std::abs(n.dot(light));
    const double g = front ? 0.45 + 0.5 * lambert : 0.30 + 0.3 * lambert;
    cairo_set_source_rgb(cr, g, g, g * 1.02);
    cairo_move_to(cr, p[0].x(), p[0].y());
    cairo_line_to(cr, p[1].x(), p[1].y());
    cairo_line_to(cr, p[2].x(), p[2].y());
    cairo_close_path(cr);
    fill_seamless(cr);
    if (!cross[t] || n.z() < 0.2) continue;  // back faces and grazing views: no cross
    cairo_set_line_width(cr, 1.4 * lw);
    for (int i = 0; i < 2; ++i) {
      const Vec2 d = line_direction(i == 0 ? view.field.ub[t] : view.field.vb[t]);
      const Vec2 a = P.px(mesh.at3d(t, -arm * d)), b = P.px(mesh.at3d(t, arm * d));
      if (i == 0) cairo_set_source_rgb(cr, 0.10, 0.30, 0.85);
      else cairo_set_source_rgb(cr, 0.85, 0.15, 0.12);
      cairo_move_to(cr, a.x(), a.y());
      cairo_line_to(cr, b.x(), b.y());
      cairo_stroke(cr);
    }
  }
  // Curves and dots on top, where the surface does not hide them.
  const double tol = 0.01 * std::max(ext_x, ext_y);
  cairo_set_source_rgb(cr, 0.05, 0.05, 0.05);
  cairo_set_line_width(cr, 2.2 * lw);
  auto draw_edge = [&](int e) {
    const Vec3 a = mesh.points[view.topo.edges[e][0]], b = mesh.points[view.topo.edges[e][1]];
    const Vec3 m = 0.5 * (a + b);
    if (!grid.visible(P.px(m), P.depth(m), tol)) return;
    const Vec2 pa = P.px(a), pb = P.px(b);
    cairo_move_to(cr, pa.x(), pa.y());
    cairo_line_to(cr, pb.x(), pb.y());
    cairo_stroke(cr);
  };
  for (int e : view.constraints.feature_edges) draw_edge(e);
  for (int e : view.topo.boundary_edges) draw_edge(e);
  const double r = std::max(4.0, side / 180.0);
  for (const Singularity2D& s : view.singularities) {
    const Vec3 q = singularity_point_3d(mesh, s);
    const Vec2 c = P.px(q);
    if (!grid.visible(c, P.depth(q), tol)) continue;
    if (s.index > 0) cairo_set_source_rgb(cr, 0.88, 0.06, 0.06);
    else if (s.index < 0) cairo_set_source_rgb(cr, 0.08, 0.28, 0.92);
    else cairo_set_source_rgb(cr, 0.10, 0.68, 0.18);
    cairo_arc(cr, c.x(), c.y(), s.index == 0.25 || s.index == -0.25 ? r : 1.4 * r, 0, 2 * kPi);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
  }
  canvas.save();
}

}  // namespace skewframe
