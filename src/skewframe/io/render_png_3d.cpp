// PNG picture of a 3D frame field, drawn with cairo: two panels side by side showing
// the boundary surface from one fixed oblique orthographic view (rotation about z by
// -35 deg, then a tilt about x by -62 deg: z up on screen, the viewer above the +x, -y
// side), with back faces culled and the triangles painted back to front.
//  - left: the surface in flat Lambert grey, semi-transparent so that the (interior)
//    singular edges drawn on top of it are seen through it; feature edges and the
//    silhouette outlined, hidden feature edges lighter; a legend of edge colours;
//  - right: the surface opaque, each boundary triangle coloured by the smallest frame
//    angle of its tet (angle_colour_3d), feature edges and silhouette outlined where
//    visible, and a colour bar 0-90 deg.
// Output is deterministic.
#include <cairo.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <unordered_map>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/png_canvas.h"

namespace skewframe {
namespace {

struct Rgb {
  double r, g, b;
};
constexpr Rgb kValence3{0.88, 0.06, 0.06}, kValence5{0.08, 0.28, 0.92},
    kOther{0.10, 0.68, 0.18}, kFeature{0.12, 0.12, 0.12}, kSilhouette{0.30, 0.30, 0.30},
    kHiddenFeature{0.62, 0.62, 0.62};
constexpr double kSurfaceAlpha = 0.45;

void set_colour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

Rgb edge_colour(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::Valence3: return kValence3;
    case EdgeKind::Valence5: return kValence5;
    default: return kOther;
  }
}

// Stops of the angle colour ramp (piecewise linear in RGB), from dark red at 0 deg
// through light tones to light blue at 90 deg.
struct Stop {
  double deg;
  Rgb c;
};
constexpr Stop kRamp[] = {
    {0, {0.40, 0.00, 0.12}},  {20, {0.70, 0.09, 0.17}}, {40, {0.84, 0.38, 0.30}},
    {55, {0.96, 0.65, 0.51}}, {70, {0.99, 0.86, 0.78}}, {80, {0.90, 0.91, 0.92}},
    {90, {0.57, 0.77, 0.87}},
};

Rgb ramp(double deg) {
  const std::array<double, 3> c = angle_colour_3d(deg);
  return {c[0], c[1], c[2]};
}

// One boundary triangle as seen from the view.
struct ViewTri {
  std::array<Vec2, 3> p;  // pixel coordinates inside a panel
  double depth = 0;       // mean view z (larger is nearer)
  double light = 0;       // Lambert term in [0, 1]
  bool front = false;
};

// Boundary triangles, their edges and the projection, shared by both panels.
struct Scene {
  std::vector<ViewTri> tris;
  std::vector<int> order;  // front triangles, back to front
  // Outlined boundary edges (vertex pairs), each with its kind and the painter index
  // (position in `order`) after which it is drawn: the last of its front triangles.
  struct Outline {
    Seg v;
    bool feature;
    int slot;  // -1: hidden (no front triangle)
  };
  std::vector<Outline> outlines;
  double scale = 1;
  Vec2 lo{0, 0};           // view bbox corner (x min, y max) mapped to (ox, oy)
  double ox = 0, oy = 0;   // pixel offset of the drawing inside a panel
  Eigen::Matrix3d rot = fixed_view_rotation();

  Vec2 pixel(const Vec3& world) const {
    const Vec3 q = rot * world;
    return {ox + (q.x() - lo.x()) * scale, oy + (lo.y() - q.y()) * scale};
  }
};

std::uint64_t pair_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// Fills the triangles and outlines of `scene` (projection already set).
void build_scene(const FieldView3D& view, Scene& scene) {
  const TetMesh& mesh = view.mesh;
  const TetTopology& topo = view.topo;
  const int nb = static_cast<int>(topo.boundary_tri.size());
  // Light from above the viewer's left shoulder: top faces bright, front (-y) faces
  // medium, right (+x) faces darker.
  const Vec3 light = scene.rot * Vec3(0.35, -0.6, 0.9).normalized();
  scene.tris.resize(nb);
  for (int j = 0; j < nb; ++j) {
    ViewTri& t = scene.tris[j];
    std::array<Vec3, 3> q;
    for (int k = 0; k < 3; ++k) {
      const Vec3& w = mesh.vertices[topo.boundary_tri[j][k]];
      q[k] = scene.rot * w;
      t.p[k] = scene.pixel(w);
    }
    const Vec3 n = (q[1] - q[0]).cross(q[2] - q[0]);  // outward normal in view space
    t.front = n.z() > 0;
    t.depth = (q[0].z() + q[1].z() + q[2].z()) / 3;
    t.light = n.norm() > 0 ? std::max(0.0, n.normalized().dot(light)) : 0;
  }
  for (int j = 0; j < nb; ++j)
    if (scene.tris[j].front) scene.order.push_back(j);
  std::stable_sort(scene.order.begin(), scene.order.end(),
                   [&](int a, int b) { return scene.tris[a].depth < scene.tris[b].depth; });
  std::vector<int> rank(nb, -1);
  for (int i = 0; i < static_cast<int>(scene.order.size()); ++i) rank[scene.order[i]] = i;

  // Boundary edges: their triangles' ranks (max over front ones) and front/back counts.
  struct EdgeInfo {
    int slot = -1, front = 0, back = 0;
  };
  std::unordered_map<std::uint64_t, EdgeInfo> info;
  info.reserve(3 * std::size_t(nb) / 2 + 1);
  for (int j = 0; j < nb; ++j)
    for (int k = 0; k < 3; ++k) {
      EdgeInfo& e = info[pair_key(topo.boundary_tri[j][k], topo.boundary_tri[j][(k + 1) % 3])];
      if (scene.tris[j].front) {
        ++e.front;
        e.slot = std::max(e.slot, rank[j]);
      } else {
        ++e.back;
      }
    }
  for (int e : view.constraints.feature_edges) {
    SKEWFRAME_CHECK(e >= 0 && e < static_cast<int>(topo.edges.size()));
    const Seg& s = topo.edges[e];
    const auto it = info.find(pair_key(s[0], s[1]));
    scene.outlines.push_back({s, true, it == info.end() ? -1 : it->second.slot});
  }
  // Silhouette: edges between a front and a back triangle (or on one front triangle
  // only), in the order of the boundary triangles; feature edges are not repeated.
  std::unordered_map<std::uint64_t, char> done;
  for (const Scene::Outline& o : scene.outlines) done[pair_key(o.v[0], o.v[1])] = 1;
  for (int j = 0; j < nb; ++j)
    for (int k = 0; k < 3; ++k) {
      const int a = topo.boundary_tri[j][k], b = topo.boundary_tri[j][(k + 1) % 3];
      const std::uint64_t key = pair_key(a, b);
      const EdgeInfo& e = info[key];
      const bool silhouette = e.front > 0 && (e.back > 0 || e.front == 1);
      if (!silhouette) continue;
      if (!done.emplace(key, 1).second) continue;
      scene.outlines.push_back({Seg{std::min(a, b), std::max(a, b)}, false, e.slot});
    }
}

void triangle_path(cairo_t* cr, const ViewTri& t, double dx) {
  for (int k = 0; k < 3; ++k)
    k == 0 ? cairo_move_to(cr, t.p[k].x() + dx, t.p[k].y()) : cairo_line_to(cr, t.p[k].x() + dx, t.p[k].y());
  cairo_close_path(cr);
}

void segment(cairo_t* cr, const Vec2& a, const Vec2& b, double dx) {
  cairo_move_to(cr, a.x() + dx, a.y());
  cairo_line_to(cr, b.x() + dx, b.y());
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  return ext.x_advance;
}

void centred_text(cairo_t* cr, const std::string& s, double cx, double baseline) {
  cairo_move_to(cr, cx - 0.5 * text_width(cr, s), baseline);
  cairo_show_text(cr, s.c_str());
}

// Legend items of the left panel: a line sample and a label.
struct LegendItem {
  Rgb colour;
  double width;  // line width of the sample
  std::string label;
};

std::vector<LegendItem> legend_items(const FieldView3D& view, double unit) {
  int n3 = 0, n5 = 0, other = 0;
  for (const SingularEdge& s : view.singular.edges) {
    if (s.kind == EdgeKind::Valence3) ++n3;
    else if (s.kind == EdgeKind::Valence5) ++n5;
    else ++other;
  }
  const double thick = 4.0 * unit;
  std::vector<LegendItem> items{
      {kValence3, thick, "valence 3 (" + std::to_string(n3) + ")"},
      {kValence5, thick, "valence 5 (" + std::to_string(n5) + ")"}};
  if (other > 0) items.push_back({kOther, thick, "other (" + std::to_string(other) + ")"});
  items.push_back({kFeature, 1.5 * unit, "feature edges"});
  return items;
}

// Rows of legend items fitting in `width` pixels: item indices per row.
std::vector<std::vector<int>> legend_rows(cairo_t* cr, const std::vector<LegendItem>& items,
                                          double font, double width) {
  std::vector<std::vector<int>> rows(1);
  double x = 0;
  for (int i = 0; i < static_cast<int>(items.size()); ++i) {
    const double w = 2.0 * font + text_width(cr, items[i].label) + 1.5 * font;
    if (x > 0 && x + w > width) {
      rows.emplace_back();
      x = 0;
    }
    rows.back().push_back(i);
    x += w;
  }
  return rows;
}

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

void select_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// Sizes of the picture: two panels of width W/2, each with a title band, the drawing
// and a bottom band for the legend / colour bar. Lines and fonts scale with W.
struct Layout {
  int width = 0, height = 0;
  double unit = 1;  // W / 1600
  double panel = 0, font = 12, margin = 0, title_h = 0, bottom_h = 0, row_h = 0;
  std::vector<LegendItem> items;
  std::vector<std::vector<int>> rows;  // legend rows (item indices)
  double band_top() const { return height - margin - bottom_h + 0.8 * font; }
};

// The layout, and the projection of `scene` fitted to a panel: the height follows the
// drawing's aspect, at most W.
Layout make_layout(const FieldView3D& view, const RenderOptions3D& opt, Scene& scene) {
  Layout l;
  l.width = std::clamp(opt.long_side_px, 1000, 16384);
  l.unit = l.width / 1600.0;
  l.panel = 0.5 * l.width;
  l.font = std::max(12.5, 17.0 * l.unit);
  l.margin = std::round(0.025 * l.width);
  l.title_h = 2.4 * l.font;
  l.row_h = 1.8 * l.font;
  l.items = legend_items(view, l.unit);
  {
    Surface probe(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1), &cairo_surface_destroy);
    Context pc(cairo_create(probe.get()), &cairo_destroy);
    select_font(pc.get(), l.font, false);
    l.rows = legend_rows(pc.get(), l.items, l.font, l.panel - 2 * l.margin);
  }
  const double bar_band = 4.0 * l.font;  // colour bar and its tick labels
  l.bottom_h = std::max(l.rows.size() * l.row_h + 0.8 * l.font, bar_band);

  const TetMesh& mesh = view.mesh;
  Vec2 lo(0, 0), hi(0, 0);
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3 q = scene.rot * mesh.vertices[v];
    const Vec2 p(q.x(), q.y());
    if (v == 0) lo = hi = p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 ext = hi - lo;
  const double avail_w = l.panel - 2 * l.margin;
  const double avail_h = l.width - 2 * l.margin - l.title_h - l.bottom_h;
  double scale = 1;
  if (ext.x() > 0 || ext.y() > 0)
    scale = std::min(ext.x() > 0 ? avail_w / ext.x() : 1e300,
                     ext.y() > 0 ? avail_h / ext.y() : 1e300);
  l.height = std::min(l.width, static_cast<int>(std::ceil(
                                   2 * l.margin + l.title_h + l.bottom_h + ext.y() * scale - 1e-6)));
  scene.scale = scale;
  scene.lo = Vec2(lo.x(), hi.y());
  scene.ox = 0.5 * (l.panel - ext.x() * scale);
  scene.oy = l.margin + l.title_h;
  return l;
}

// Draws the surface panels; `dx` is the panel's left edge.
class PanelPainter {
 public:
  PanelPainter(cairo_t* cr, const FieldView3D& view, const Scene& scene, const Layout& layout)
      : cr_(cr), view_(view), scene_(scene), unit_(layout.unit), by_slot_(scene.order.size()) {
    // Mesh edges of the surface are drawn faintly when the mesh is coarse enough.
    double len = 0;
    for (int j : scene.order)
      for (int k = 0; k < 3; ++k) len += (scene.tris[j].p[k] - scene.tris[j].p[(k + 1) % 3]).norm();
    wire_ = !scene.order.empty() && len / (3.0 * scene.order.size()) >= 24;
    for (int i = 0; i < static_cast<int>(scene.outlines.size()); ++i)
      if (scene.outlines[i].slot >= 0) by_slot_[scene.outlines[i].slot].push_back(i);
  }

  // Left: hidden feature edges light, the grey surface semi-transparent over them, the
  // visible outlines on top, then the singular edges on top of everything.
  void grey_panel(double dx) {
    cairo_set_line_width(cr_, std::max(1.0, 0.5 * unit_));
    set_colour(cr_, kHiddenFeature);
    for (const Scene::Outline& o : scene_.outlines)
      if (o.feature && o.slot < 0) edge_path(o.v, dx);
    cairo_stroke(cr_);

    cairo_push_group(cr_);
    for (int j : scene_.order) {
      const double g = 0.22 + 0.70 * scene_.tris[j].light;
      fill_triangle(scene_.tris[j], {g, g, g}, 0.25, dx);
    }
    cairo_pop_group_to_source(cr_);
    cairo_paint_with_alpha(cr_, kSurfaceAlpha);

    for (const Scene::Outline& o : scene_.outlines)
      if (o.slot >= 0) stroke_outline(o, dx);
    singular_edges(dx);
  }

  // Right: the opaque surface coloured by angle, each outline drawn right after the
  // last of its front triangles so that nearer triangles hide it.
  void angle_panel(double dx) {
    const TetTopology& topo = view_.topo;
    for (int i = 0; i < static_cast<int>(scene_.order.size()); ++i) {
      const int j = scene_.order[i];
      const int k = topo.face_tets[topo.boundary_faces[j]][0];
      fill_triangle(scene_.tris[j], ramp(min_frame_angle_deg_3d(view_.field.dirs[k])), 0.15, dx);
      for (int o : by_slot_[i]) stroke_outline(scene_.outlines[o], dx);
    }
  }

 private:
  void edge_path(const Seg& e, double dx) {
    segment(cr_, scene_.pixel(view_.mesh.vertices[e[0]]), scene_.pixel(view_.mesh.vertices[e[1]]), dx);
  }

  void fill_triangle(const ViewTri& t, const Rgb& c, double wire_alpha, double dx) {
    set_colour(cr_, c);
    triangle_path(cr_, t, dx);
    fill_seamless(cr_);
    if (wire_) {
      cairo_set_source_rgba(cr_, 0, 0, 0, wire_alpha);
      cairo_set_line_width(cr_, 0.7 * unit_);
      triangle_path(cr_, t, dx);
      cairo_stroke(cr_);
    }
  }

  void stroke_outline(const Scene::Outline& o, double dx) {
    set_colour(cr_, o.feature ? kFeature : kSilhouette);
    cairo_set_line_width(cr_, (o.feature ? 1.5 : 1.1) * unit_);
    edge_path(o.v, dx);
    cairo_stroke(cr_);
  }

  // A white halo under all of them, then the colours: other, valence 5, valence 3.
  void singular_edges(double dx) {
    const TetTopology& topo = view_.topo;
    auto path = [&](auto keep) {
      for (const SingularEdge& s : view_.singular.edges) {
        if (!keep(s.kind)) continue;
        SKEWFRAME_CHECK(s.edge >= 0 && s.edge < static_cast<int>(topo.edges.size()));
        edge_path(topo.edges[s.edge], dx);
      }
    };
    const double w = 4.0 * unit_;
    cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
    cairo_set_line_width(cr_, w + 3.0 * unit_);
    path([](EdgeKind) { return true; });
    cairo_stroke(cr_);
    cairo_set_line_width(cr_, w);
    auto is_other = [](EdgeKind k) { return k != EdgeKind::Valence3 && k != EdgeKind::Valence5; };
    set_colour(cr_, kOther);
    path(is_other);
    cairo_stroke(cr_);
    for (EdgeKind kind : {EdgeKind::Valence5, EdgeKind::Valence3}) {
      set_colour(cr_, edge_colour(kind));
      path([kind](EdgeKind k) { return k == kind; });
      cairo_stroke(cr_);
    }
  }

  cairo_t* cr_;
  const FieldView3D& view_;
  const Scene& scene_;
  double unit_;
  bool wire_ = false;
  std::vector<std::vector<int>> by_slot_;  // outlines by painter slot
};

// Separator, titles, the legend under the left panel, the colour bar under the right.
void draw_annotations(cairo_t* cr, const Layout& l) {
  const double panel = l.panel, font = l.font;
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, std::floor(panel) + 0.5, l.margin);
  cairo_line_to(cr, std::floor(panel) + 0.5, l.height - l.margin);
  cairo_stroke(cr);

  cairo_set_source_rgb(cr, 0, 0, 0);
  select_font(cr, 1.2 * font, true);
  const double title_y = l.margin + 1.2 * font;
  centred_text(cr, "boundary, features, singular edges", 0.5 * panel, title_y);
  centred_text(cr, "smallest frame angle", 1.5 * panel, title_y);

  select_font(cr, font, false);
  for (std::size_t r = 0; r < l.rows.size(); ++r) {
    double row_w = -1.5 * font;
    for (int i : l.rows[r]) row_w += 2.0 * font + text_width(cr, l.items[i].label) + 1.5 * font;
    double x = 0.5 * (panel - row_w);
    const double y = l.band_top() + (r + 0.5) * l.row_h;
    for (int i : l.rows[r]) {
      const LegendItem& item = l.items[i];
      set_colour(cr, item.colour);
      cairo_set_line_width(cr, item.width);
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x + 1.6 * font, y);
      cairo_stroke(cr);
      x += 2.0 * font;
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_move_to(cr, x, y + 0.35 * font);
      cairo_show_text(cr, item.label.c_str());
      x += text_width(cr, item.label) + 1.5 * font;
    }
  }

  const double bar_w = std::round(0.6 * panel), bar_h = std::round(font);
  const double x0 = std::round(panel + 0.5 * (panel - bar_w)), y0 = std::round(l.band_top());
  cairo_pattern_t* grad = cairo_pattern_create_linear(x0, 0, x0 + bar_w, 0);
  for (const Stop& s : kRamp)
    cairo_pattern_add_color_stop_rgb(grad, s.deg / 90.0, s.c.r, s.c.g, s.c.b);
  cairo_rectangle(cr, x0, y0, bar_w, bar_h);
  cairo_set_source(cr, grad);
  cairo_fill(cr);
  cairo_pattern_destroy(grad);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0 + 0.5, y0 + 0.5, bar_w - 1, bar_h - 1);
  cairo_stroke(cr);
  const char* labels[] = {"0\u00b0", "45\u00b0", "90\u00b0"};
  for (int i = 0; i < 3; ++i) {
    const double x = x0 + 0.5 + i * 0.5 * (bar_w - 1);
    cairo_move_to(cr, x, y0 + bar_h);
    cairo_line_to(cr, x, y0 + bar_h + 0.4 * font);
    cairo_stroke(cr);
    centred_text(cr, labels[i], x, y0 + bar_h + 1.5 * font);
  }
}

}  // namespace

std::array<double, 3> angle_colour_3d(double angle_deg) {
  constexpr int n = sizeof(kRamp) / sizeof(kRamp[0]);
  const double d = std::isnan(angle_deg) ? 0.0 : std::clamp(angle_deg, 0.0, 90.0);
  int i = 0;
  while (i + 2 < n && d > kRamp[i + 1].deg) ++i;
  const Stop &a = kRamp[i], &b = kRamp[i + 1];
  const double t = (d - a.deg) / (b.deg - a.deg);
  return {a.c.r + t * (b.c.r - a.c.r), a.c.g + t * (b.c.g - a.c.g), a.c.b + t * (b.c.b - a.c.b)};
}

void render_field_png_3d(const std::string& path, const FieldView3D& view,
                         const RenderOptions3D& opt) {
  SKEWFRAME_CHECK(view.field.size() == view.mesh.num_facets());
  SKEWFRAME_CHECK(view.topo.boundary_tri.size() == view.topo.boundary_faces.size());
  Scene scene;
  const Layout layout = make_layout(view, opt, scene);
  build_scene(view, scene);

  const PngCanvas canvas(path, layout.width, layout.height);
  PanelPainter painter(canvas.cr(), view, scene, layout);
  painter.grey_panel(0);
  painter.angle_panel(layout.panel);
  draw_annotations(canvas.cr(), layout);
  canvas.save();
}

}  // namespace skewframe
