// VTK XML UnstructuredGrid writers of a 3D field result (ASCII, full precision, readable
// by ParaView): the field as tetra cells with cell data, the singular edges as line cells
// with their valence, and the sharp features as line cells (feature edges) and vertex
// cells (corners). The line and vertex files hold only the points they use, each with
// the id of its mesh vertex as point data.
#include <unordered_map>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/vtu_writer.h"

namespace skewframe {

using namespace vtu;

namespace {

void check_field_sizes(const FieldView3D& view) {
  const int nk = view.mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nk);
  SKEWFRAME_CHECK(view.constraints.facets.empty() ||
                  static_cast<int>(view.constraints.facets.size()) == nk);
  SKEWFRAME_CHECK(view.energy_density.empty() ||
                  static_cast<int>(view.energy_density.size()) == nk);
}

// Mesh vertices renumbered compactly in order of first use.
struct UsedPoints {
  std::vector<int> vertex;  // point -> mesh vertex
  std::unordered_map<int, int> point_of;
  int add(int v) {
    auto [it, fresh] = point_of.try_emplace(v, static_cast<int>(vertex.size()));
    if (fresh) vertex.push_back(v);
    return it->second;
  }
  int size() const { return static_cast<int>(vertex.size()); }
};

void write_points(std::ostream& out, const TetMesh& mesh, const UsedPoints& used) {
  out << "      <Points>\n";
  write_vectors(out, "Points", used.size(),
                [&](int i) -> const Vec3& { return mesh.vertices[used.vertex[i]]; });
  out << "      </Points>\n";
}

void write_vertex_ids(std::ostream& out, const UsedPoints& used) {
  out << "      <PointData>\n";
  write_scalars(out, "Int64", "vertex", used.size(), [&](int i) { return used.vertex[i]; });
  out << "      </PointData>\n";
}

const Seg& edge_of(const FieldView3D& view, int e) {
  SKEWFRAME_CHECK(e >= 0 && e < static_cast<int>(view.topo.edges.size()));
  return view.topo.edges[e];
}

}  // namespace

void write_field_vtu_3d(const std::string& path, const FieldView3D& view) {
  check_field_sizes(view);
  const TetMesh& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nk = mesh.num_facets();
  const auto& dirs = view.field.dirs;
  std::ofstream out = open_output_file(path);
  out.precision(17);

  write_header(out, nv, nk);
  out << "      <Points>\n";
  write_vectors(out, "Points", nv, [&](int v) -> const Vec3& { return mesh.vertices[v]; });
  out << "      </Points>\n";
  write_cells(out, nk, 4, kTetra, [&](int k, int i) { return mesh.tets[k][i]; });

  out << "      <CellData Vectors=\"u\" Scalars=\"min_angle_deg\">\n";
  const char* names[3] = {"u", "v", "w"};
  for (int i = 0; i < 3; ++i)
    write_vectors(out, names[i], nk, [&](int k) -> const Vec3& { return dirs[k][i]; });
  write_scalars(out, "Float64", "min_angle_deg", nk,
                [&](int k) { return min_frame_angle_deg_3d(dirs[k]); });
  write_scalars(out, "Float64", "energy_density", nk, [&](int k) {
    return view.energy_density.empty() ? 0.0 : view.energy_density[k];
  });
  write_scalars(out, "Int32", "fixed", nk, [&](int k) {
    return view.constraints.facets.empty() ? 0 : view.constraints.facets[k].count;
  });
  out << "      </CellData>\n";
  write_footer(out);
  close_output_file(out, path);
}

void write_singular_edges_vtu_3d(const std::string& path, const FieldView3D& view) {
  const auto& edges = view.singular.edges;
  const int n = static_cast<int>(edges.size());
  UsedPoints used;
  std::vector<Seg> lines;
  lines.reserve(edges.size());
  for (const SingularEdge& s : edges) {
    const Seg& e = edge_of(view, s.edge);
    lines.push_back({used.add(e[0]), used.add(e[1])});
  }
  std::ofstream out = open_output_file(path);
  out.precision(17);

  write_header(out, used.size(), n);
  write_points(out, view.mesh, used);
  write_cells(out, n, 2, kLine, [&](int c, int k) { return lines[c][k]; });
  write_vertex_ids(out, used);
  out << "      <CellData Scalars=\"valence\">\n";
  write_scalars(out, "Int32", "valence", n, [&](int c) { return static_cast<int>(edges[c].kind); });
  write_scalars(out, "Int64", "edge", n, [&](int c) { return edges[c].edge; });
  out << "      </CellData>\n";
  write_footer(out);
  close_output_file(out, path);
}

void write_features_vtu_3d(const std::string& path, const FieldView3D& view) {
  const auto& features = view.constraints.feature_edges;
  const auto& corners = view.constraints.corner_vertices;
  const int nl = static_cast<int>(features.size()), nc = static_cast<int>(corners.size());
  UsedPoints used;
  std::vector<Seg> lines;
  lines.reserve(features.size());
  for (int e : features) {
    const Seg& s = edge_of(view, e);
    lines.push_back({used.add(s[0]), used.add(s[1])});
  }
  std::vector<int> corner_points;
  for (int v : corners) {
    SKEWFRAME_CHECK(v >= 0 && v < view.mesh.num_vertices());
    corner_points.push_back(used.add(v));
  }
  std::ofstream out = open_output_file(path);
  out.precision(17);

  // Cells: the feature lines first, then the corners.
  write_header(out, used.size(), nl + nc);
  write_points(out, view.mesh, used);
  write_cells(
      out, nl + nc, [&](int c) { return c < nl ? 2 : 1; },
      [&](int c) { return c < nl ? kLine : kVertex; },
      [&](int c, int k) { return c < nl ? lines[c][k] : corner_points[c - nl]; });
  write_vertex_ids(out, used);
  out << "      <CellData Scalars=\"kind\">\n";
  write_scalars(out, "Int32", "kind", nl + nc, [&](int c) { return c < nl ? 1 : 2; });
  write_scalars(out, "Int64", "id", nl + nc,
                [&](int c) { return c < nl ? features[c] : corners[c - nl]; });
  out << "      </CellData>\n";
  write_footer(out);
  close_output_file(out, path);
}

}  // namespace skewframe
