// VTK XML UnstructuredGrid writers (ASCII, readable by ParaView): the field as triangle
// cells with cell data, and the singularities as vertex cells with point data.
#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/vtu_writer.h"

namespace skewframe {

using namespace vtu;

namespace {

void check_sizes(const FieldView2D& view) {
  const int nf = view.mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nf);
  SKEWFRAME_CHECK(view.constraints.facets.empty() ||
                  static_cast<int>(view.constraints.facets.size()) == nf);
  SKEWFRAME_CHECK(view.energy_density.empty() ||
                  static_cast<int>(view.energy_density.size()) == nf);
}

}  // namespace

void write_field_vtu_2d(const std::string& path, const FieldView2D& view) {
  check_sizes(view);
  const TriMesh2D& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nf = mesh.num_facets();
  std::ofstream out = open_output_file(path);
  out.precision(17);

  write_header(out, nv, nf);
  out << "      <Points>\n";
  open_array(out, "Float64", "Points", 3);
  for (const Vec2& p : mesh.vertices) write_vec3(out, mesh.plane.to3d(p));
  close_array(out);
  out << "      </Points>\n";
  write_cells(out, nf, 3, kTriangle, [&](int t, int k) { return mesh.triangles[t][k]; });

  out << "      <CellData Vectors=\"u\" Scalars=\"angle_deg\">\n";
  open_array(out, "Float64", "u", 3);
  for (int t = 0; t < nf; ++t) write_vec3(out, mesh.plane.dir3d(line_direction(view.field.ub[t])));
  close_array(out);
  open_array(out, "Float64", "v", 3);
  for (int t = 0; t < nf; ++t) write_vec3(out, mesh.plane.dir3d(line_direction(view.field.vb[t])));
  close_array(out);
  open_array(out, "Float64", "angle_deg", 1);
  for (int t = 0; t < nf; ++t)
    out << "          " << rad2deg(frame_acute_angle(view.field.ub[t], view.field.vb[t])) << '\n';
  close_array(out);
  open_array(out, "Float64", "energy_density", 1);
  for (int t = 0; t < nf; ++t)
    out << "          " << (view.energy_density.empty() ? 0.0 : view.energy_density[t]) << '\n';
  close_array(out);
  open_array(out, "Int32", "fixed", 1);
  for (int t = 0; t < nf; ++t)
    out << "          " << (view.constraints.facets.empty() ? 0 : view.constraints.facets[t].count)
        << '\n';
  close_array(out);
  out << "      </CellData>\n";
  write_footer(out);
  close_output_file(out, path);
}

void write_singularities_vtu_2d(const std::string& path, const FieldView2D& view) {
  const TriMesh2D& mesh = view.mesh;
  const auto& sings = view.singularities;
  const int n = static_cast<int>(sings.size());
  std::ofstream out = open_output_file(path);
  out.precision(17);

  write_header(out, n, n);
  out << "      <Points>\n";
  open_array(out, "Float64", "Points", 3);
  for (const Singularity2D& s : sings) write_vec3(out, mesh.plane.to3d(s.position));
  close_array(out);
  out << "      </Points>\n";
  write_cells(out, n, 1, kVertex, [](int c, int) { return c; });

  out << "      <PointData Scalars=\"index\">\n";
  open_array(out, "Float64", "index", 1);
  for (const Singularity2D& s : sings) out << "          " << s.index << '\n';
  close_array(out);
  open_array(out, "Int64", "vertex", 1);
  for (const Singularity2D& s : sings) out << "          " << s.vertex << '\n';
  close_array(out);
  open_array(out, "Int32", "boundary", 1);
  for (const Singularity2D& s : sings) out << "          " << (s.boundary ? 1 : 0) << '\n';
  close_array(out);
  out << "      </PointData>\n";
  write_footer(out);
  close_output_file(out, path);
}

void write_features_vtu_2d(const std::string& path, const FieldView2D& view) {
  // Points: the mesh vertices (simple, and ids stay the mesh's); cells: the boundary
  // edges as lines (kind 1), then the sharp corners as vertices (kind 2).
  const TriMesh2D& mesh = view.mesh;
  const auto& bnd = view.topo.boundary_edges;
  const auto& corners = view.constraints.corner_vertices;
  const int nl = static_cast<int>(bnd.size()), nc = static_cast<int>(corners.size());
  std::ofstream out = open_output_file(path);
  out.precision(17);
  write_header(out, mesh.num_vertices(), nl + nc);
  out << "      <Points>\n";
  open_array(out, "Float64", "Points", 3);
  for (const Vec2& p : mesh.vertices) write_vec3(out, mesh.plane.to3d(p));
  close_array(out);
  out << "      </Points>\n";
  write_cells(
      out, nl + nc, [&](int c) { return c < nl ? 2 : 1; },
      [&](int c) { return c < nl ? kLine : kVertex; },
      [&](int c, int k) { return c < nl ? view.topo.edges[bnd[c]][k] : corners[c - nl]; });
  out << "      <CellData Scalars=\"kind\">\n";
  write_scalars(out, "Int32", "kind", nl + nc, [&](int c) { return c < nl ? 1 : 2; });
  out << "      </CellData>\n";
  write_footer(out);
  close_output_file(out, path);
}

}  // namespace skewframe
