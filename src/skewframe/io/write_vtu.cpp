// VTK XML writers of a 2D field result (binary or text, see vtk_xml.h), readable by
// ParaView: the field as triangle cells with cell data and vertex averages as point
// data, the singularities as vertex cells with point data, the boundary features, and
// the frames as line segments (frames.vtp).
#include <cmath>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/vtk_xml.h"

namespace skewframe {

using namespace vtk;

namespace {

void check_sizes(const FieldView2D& view) {
  const int nf = view.mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nf);
  SKEWFRAME_CHECK(view.constraints.facets.empty() ||
                  static_cast<int>(view.constraints.facets.size()) == nf);
  SKEWFRAME_CHECK(view.energy_density.empty() ||
                  static_cast<int>(view.energy_density.size()) == nf);
}

double angle_of(const FieldView2D& view, int t) {
  return rad2deg(frame_acute_angle(view.field.ub[t], view.field.vb[t]));
}
double energy_of(const FieldView2D& view, int t) {
  return view.energy_density.empty() ? 0.0 : view.energy_density[t];
}
int fixed_of(const FieldView2D& view, int t) {
  return view.constraints.facets.empty() ? 0 : view.constraints.facets[t].count;
}

// Area-weighted mean over the triangles around each vertex of a per-triangle value.
template <class ValueOf>
std::vector<double> vertex_means(const TriMesh2D& mesh, ValueOf value_of) {
  std::vector<double> sum(mesh.num_vertices(), 0.0), weight(mesh.num_vertices(), 0.0);
  for (int t = 0; t < mesh.num_facets(); ++t) {
    const double a = mesh.area(t), x = value_of(t);
    for (int v : mesh.triangles[t]) {
      sum[v] += a * x;
      weight[v] += a;
    }
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) sum[v] = weight[v] > 0 ? sum[v] / weight[v] : 0.0;
  return sum;
}

}  // namespace

double frame_segment_half_length_2d(const TriMesh2D& mesh, int t) {
  const Tri& f = mesh.triangles[t];
  double sum = 0;
  for (int k = 0; k < 3; ++k) {
    sum += mesh.is_surface() ? (mesh.points[f[k]] - mesh.points[f[(k + 1) % 3]]).norm()
                             : (mesh.vertices[f[k]] - mesh.vertices[f[(k + 1) % 3]]).norm();
  }
  return 0.3 * sum / 3;
}

void write_field_vtu_2d(const std::string& path, const FieldView2D& view, VtkEncoding encoding) {
  check_sizes(view);
  const TriMesh2D& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nf = mesh.num_facets();
  Document doc("UnstructuredGrid", {{"NumberOfPoints", nv}, {"NumberOfCells", nf}});
  add_points(doc, nv, [&](int v) { return mesh.point3d(v); });
  add_cells(doc, nf, 3, kTriangle, [&](int t, int k) { return mesh.triangles[t][k]; });

  doc.section("CellData", "Vectors=\"u\" Scalars=\"angle_deg\"");
  doc.add(vectors("u", nf, [&](int t) { return mesh.dir3d(t, line_direction(view.field.ub[t])); }));
  doc.add(vectors("v", nf, [&](int t) { return mesh.dir3d(t, line_direction(view.field.vb[t])); }));
  doc.add(scalars(Type::Float64, "angle_deg", nf, [&](int t) { return angle_of(view, t); }));
  doc.add(scalars(Type::Float64, "energy_density", nf, [&](int t) { return energy_of(view, t); }));
  doc.add(scalars(Type::Int32, "fixed", nf, [&](int t) { return fixed_of(view, t); }));

  // Point data for the filters that need it (contours, warps, smooth colouring).
  const std::vector<double> angle = vertex_means(mesh, [&](int t) { return angle_of(view, t); });
  const std::vector<double> energy = vertex_means(mesh, [&](int t) { return energy_of(view, t); });
  std::vector<double> index(nv, 0.0);
  for (const Singularity2D& s : view.singularities)
    if (s.vertex >= 0 && s.vertex < nv) index[s.vertex] = s.index;
  doc.section("PointData", "Scalars=\"angle_deg\"");
  doc.add(scalars(Type::Float64, "angle_deg", nv, [&](int v) { return angle[v]; }));
  doc.add(scalars(Type::Float64, "energy_density", nv, [&](int v) { return energy[v]; }));
  doc.add(scalars(Type::Float64, "singularity_index", nv, [&](int v) { return index[v]; }));
  doc.write(path, encoding);
}

void write_singularities_vtu_2d(const std::string& path, const FieldView2D& view, VtkEncoding encoding) {
  const auto& sings = view.singularities;
  const int n = static_cast<int>(sings.size());
  Document doc("UnstructuredGrid", {{"NumberOfPoints", n}, {"NumberOfCells", n}});
  add_points(doc, n, [&](int i) { return singularity_point_3d(view.mesh, sings[i]); });
  add_cells(doc, n, 1, kVertex, [](int c, int) { return c; });
  doc.section("PointData", "Scalars=\"index\"");
  doc.add(scalars(Type::Float64, "index", n, [&](int i) { return sings[i].index; }));
  doc.add(scalars(Type::Int64, "vertex", n, [&](int i) { return sings[i].vertex; }));
  doc.add(scalars(Type::Int32, "boundary", n, [&](int i) { return sings[i].boundary ? 1 : 0; }));
  doc.write(path, encoding);
}

void write_features_vtu_2d(const std::string& path, const FieldView2D& view, VtkEncoding encoding) {
  // Points: the mesh vertices (simple, and ids stay the mesh's); cells: the boundary
  // edges as lines (kind 1), the sharp corners as vertices (kind 2), then a surface's
  // feature edges as lines (kind 3).
  const TriMesh2D& mesh = view.mesh;
  const auto& bnd = view.topo.boundary_edges;
  const auto& corners = view.constraints.corner_vertices;
  const auto& feat = view.constraints.feature_edges;
  const int nl = static_cast<int>(bnd.size()), nc = static_cast<int>(corners.size());
  const int nfe = static_cast<int>(feat.size()), n = nl + nc + nfe;
  auto kind = [&](int c) { return c < nl ? 1 : c < nl + nc ? 2 : 3; };
  Document doc("UnstructuredGrid", {{"NumberOfPoints", mesh.num_vertices()}, {"NumberOfCells", n}});
  add_points(doc, mesh.num_vertices(), [&](int v) { return mesh.point3d(v); });
  add_cells(
      doc, n, [&](int c) { return kind(c) == 2 ? 1 : 2; }, [&](int c) { return kind(c) == 2 ? kVertex : kLine; },
      [&](int c, int k) {
        return c < nl ? view.topo.edges[bnd[c]][k] : c < nl + nc ? corners[c - nl] : view.topo.edges[feat[c - nl - nc]][k];
      });
  doc.section("CellData", "Scalars=\"kind\"");
  doc.add(scalars(Type::Int32, "kind", n, kind));
  doc.write(path, encoding);
}

void write_frames_vtp_2d(const std::string& path, const FieldView2D& view, VtkEncoding encoding) {
  check_sizes(view);
  const TriMesh2D& mesh = view.mesh;
  const int nf = mesh.num_facets(), nl = 2 * nf;
  // Line 2t + i is direction i (0: u, 1: v) of triangle t, points 2l and 2l + 1 its ends.
  auto dir_of = [&](int l) {
    const Vec2& xb = l % 2 == 0 ? view.field.ub[l / 2] : view.field.vb[l / 2];
    return line_direction(xb);
  };
  Document doc("PolyData", {{"NumberOfPoints", 2 * nl}, {"NumberOfVerts", 0}, {"NumberOfLines", nl},
                            {"NumberOfStrips", 0}, {"NumberOfPolys", 0}});
  add_points(doc, 2 * nl, [&](int p) {
    const int l = p / 2, t = l / 2;
    const double h = frame_segment_half_length_2d(mesh, t);
    return mesh.at3d(t, (p % 2 == 0 ? -h : h) * dir_of(l));
  });
  doc.section("Lines");
  add_connectivity(doc, nl, [](int) { return 2; }, [](int l, int k) { return 2 * l + k; });
  doc.section("CellData", "Scalars=\"direction\"");
  doc.add(scalars(Type::Int32, "direction", nl, [](int l) { return l % 2; }));
  doc.add(scalars(Type::Int64, "facet", nl, [](int l) { return l / 2; }));
  doc.add(scalars(Type::Float64, "angle_deg", nl, [&](int l) { return angle_of(view, l / 2); }));
  doc.add(scalars(Type::Int32, "fixed", nl, [&](int l) { return fixed_of(view, l / 2); }));
  doc.add(vectors("vector", nl, [&](int l) { return mesh.dir3d(l / 2, dir_of(l)); }));
  doc.section("PointData", "Scalars=\"direction\"");
  doc.add(scalars(Type::Int32, "direction", 2 * nl, [](int p) { return (p / 2) % 2; }));
  doc.write(path, encoding);
}

}  // namespace skewframe
