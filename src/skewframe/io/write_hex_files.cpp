// MEDIT, gmsh, VTU and PNG writers of a hex mesh (see hex_outputs_3d.h).
#include <cairo.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "skewframe/io/gmsh_field_writer.h"
#include "skewframe/io/hex_outputs_3d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/png_canvas.h"
#include "skewframe/io/vtk_xml.h"
#include "skewframe/meshing/hex_quality.h"

namespace skewframe {

std::vector<std::array<int, 4>> hex_boundary_quads(const HexMesh& M) {
  std::map<std::array<int, 4>, int> count;
  for (const Hex& x : M.hexes)
    for (const auto& f : hex_faces()) {
      std::array<int, 4> s = {x[f[0]], x[f[1]], x[f[2]], x[f[3]]};
      std::sort(s.begin(), s.end());
      ++count[s];
    }
  std::vector<std::array<int, 4>> out;
  for (const Hex& x : M.hexes)
    for (const auto& f : hex_faces()) {
      std::array<int, 4> q = {x[f[0]], x[f[1]], x[f[2]], x[f[3]]}, s = q;
      std::sort(s.begin(), s.end());
      if (count[s] == 1) out.push_back(q);
    }
  return out;
}

std::vector<std::array<int, 3>> hex_irregular_edges(const HexMesh& M) {
  std::set<std::pair<int, int>> boundary;
  for (const auto& q : hex_boundary_quads(M))
    for (int i = 0; i < 4; ++i) boundary.insert({std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4])});
  std::map<std::pair<int, int>, int> val;
  for (const Hex& x : M.hexes)
    for (const auto& e : hex_edges()) ++val[{std::min(x[e[0]], x[e[1]]), std::max(x[e[0]], x[e[1]])}];
  std::vector<std::array<int, 3>> out;
  for (const auto& [e, n] : val)
    if (n != 4 && !boundary.count(e)) out.push_back({e.first, e.second, n});
  return out;
}

void write_hex_medit(const std::string& path, const HexMesh& M) {
  std::ofstream out = open_output_file(path);
  out.precision(17);
  std::vector<char> bnd(M.num_vertices(), 0);
  for (const auto& q : hex_boundary_quads(M))
    for (int v : q) bnd[v] = 1;
  out << "MeshVersionFormatted 2\nDimension 3\n\nVertices\n" << M.num_vertices() << "\n";
  for (int v = 0; v < M.num_vertices(); ++v) {
    const Vec3& p = M.vertices[v];
    out << p.x() << ' ' << p.y() << ' ' << p.z() << ' ' << int(bnd[v]) << '\n';
  }
  out << "\nHexahedra\n" << M.num_hexes() << "\n";
  for (const Hex& h : M.hexes) {
    for (int v : h) out << v + 1 << ' ';
    out << "0\n";
  }
  out << "\nEnd\n";
  close_output_file(out, path);
}

void write_hex_msh(const std::string& path, const HexMesh& M) {
  detail::MshField msh;
  msh.dim = 3;
  msh.element_type = 5;  // 8-node hexahedron
  for (const Vec3& p : M.vertices) msh.coords.insert(msh.coords.end(), {p.x(), p.y(), p.z()});
  for (const Hex& h : M.hexes)
    for (int v : h) msh.element_nodes.push_back(static_cast<std::size_t>(v) + 1);
  msh.num_elements = M.num_hexes();
  msh.views.push_back({"scaled_jacobian", 1, [&M](int i) { return std::vector<double>{hex_scaled_jacobian(M, i)}; }});
  detail::write_field_msh(path, msh);
}

void write_hex_vtu(const std::string& path, const HexMesh& M, VtkEncoding encoding) {
  using namespace vtk;
  const int nv = M.num_vertices(), nh = M.num_hexes();
  std::vector<char> bnd(nv, 0);
  for (const auto& q : hex_boundary_quads(M))
    for (int v : q) bnd[v] = 1;
  Document doc("UnstructuredGrid", {{"NumberOfPoints", nv}, {"NumberOfCells", nh}});
  doc.section("PointData");
  doc.add(scalars(Type::UInt8, "boundary", nv, [&](int i) { return int(bnd[i]); }));
  doc.section("CellData");
  doc.add(scalars(Type::Float64, "scaled_jacobian", nh, [&](int i) { return hex_scaled_jacobian(M, i); }));
  add_points(doc, nv, [&](int i) { return M.vertices[i]; });
  add_cells(doc, nh, 8, 12 /* VTK_HEXAHEDRON */, [&](int c, int k) { return M.hexes[c][k]; });
  doc.write(path, encoding);
}

void render_hexes_png(const std::string& path, const std::vector<HexPanel>& panels, int long_side_px) {
  const Eigen::Matrix3d R = fixed_view_rotation();
  const int np = std::max<int>(1, static_cast<int>(panels.size()));
  // Common scale: every panel fitted in a square of side long_side_px / np... the panel
  // side is long_side_px / np for several panels, long_side_px for one.
  const int side = np == 1 ? long_side_px : std::max(200, long_side_px / np);
  const double title_h = 0.05 * side, margin = 0.04 * side;
  const int W = side * np, Hpx = side + static_cast<int>(title_h);
  PngCanvas canvas(path, W, Hpx);
  cairo_t* cr = canvas.cr();
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const Vec3 light = Vec3(0.3, 0.5, 1.0).normalized();
  for (int p = 0; p < static_cast<int>(panels.size()); ++p) {
    const HexMesh& M = *panels[p].hexes;
    const double x0 = p * side;
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, std::max(10.0, 0.022 * side));
    cairo_move_to(cr, x0 + margin * 0.5, title_h * 0.7);
    cairo_show_text(cr, panels[p].title.c_str());
    if (M.num_vertices() == 0) continue;
    std::vector<Vec3> v(M.num_vertices());
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int i = 0; i < M.num_vertices(); ++i) {
      v[i] = R * M.vertices[i];
      lo = lo.cwiseMin(v[i]);
      hi = hi.cwiseMax(v[i]);
    }
    const double ext = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-300});
    const double scale = (side - 2 * margin) / ext;
    const double ox = x0 + 0.5 * (side - (hi.x() - lo.x()) * scale), oy = title_h + 0.5 * (side - (hi.y() - lo.y()) * scale);
    auto px = [&](const Vec3& a) { return Eigen::Vector2d(ox + (a.x() - lo.x()) * scale, oy + (hi.y() - a.y()) * scale); };
    // Front-facing boundary quads, back to front.
    std::vector<std::pair<double, std::array<int, 4>>> quads;
    for (const auto& q : hex_boundary_quads(M)) {
      const Vec3 n = (v[q[2]] - v[q[0]]).cross(v[q[3]] - v[q[1]]);
      if (n.z() <= 0) continue;
      quads.push_back({v[q[0]].z() + v[q[1]].z() + v[q[2]].z() + v[q[3]].z(), q});
    }
    std::stable_sort(quads.begin(), quads.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    cairo_push_group(cr);
    for (const auto& [depth, q] : quads) {
      const Vec3 n = (v[q[2]] - v[q[0]]).cross(v[q[3]] - v[q[1]]).normalized();
      const double shade = 0.35 + 0.6 * std::max(0.0, n.dot(light));
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d a = px(v[q[i]]);
        if (i == 0) cairo_move_to(cr, a.x(), a.y());
        else cairo_line_to(cr, a.x(), a.y());
      }
      cairo_close_path(cr);
      cairo_set_source_rgb(cr, 0.55 * shade + 0.2, 0.62 * shade + 0.2, 0.75 * shade + 0.2);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.15, 0.15, 0.2);
      cairo_set_line_width(cr, std::max(0.6, side / 1600.0));
      cairo_stroke(cr);
    }
    cairo_pop_group_to_source(cr);
    cairo_paint_with_alpha(cr, 0.75);
    // Irregular interior edges on top.
    cairo_set_line_width(cr, std::max(2.0, side / 300.0));
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (const auto& [a, b, n] : hex_irregular_edges(M)) {
      if (n == 3) cairo_set_source_rgb(cr, 0.88, 0.06, 0.06);
      else if (n == 5) cairo_set_source_rgb(cr, 0.08, 0.28, 0.92);
      else cairo_set_source_rgb(cr, 0.10, 0.68, 0.18);
      const Eigen::Vector2d pa = px(v[a]), pb = px(v[b]);
      cairo_move_to(cr, pa.x(), pa.y());
      cairo_line_to(cr, pb.x(), pb.y());
      cairo_stroke(cr);
    }
  }
  canvas.save();
}

}  // namespace skewframe
