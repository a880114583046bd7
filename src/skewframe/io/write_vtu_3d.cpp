// VTK XML writers of a 3D field result (binary or text, full precision, see vtk_xml.h),
// readable by ParaView: the field as tetra cells with cell data and vertex averages as
// point data, the singular edges as line cells with their valence, the sharp features
// as line cells (feature edges) and vertex cells (corners), and the frames as line
// segments (frames.vtp). The line and vertex files hold only the points they use, each
// with the id of its mesh vertex as point data.
#include <unordered_map>

#include "skewframe/core/errors.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/vtk_xml.h"

namespace skewframe {

using namespace vtk;

namespace {

void check_field_sizes(const FieldView3D& view) {
  const int nk = view.mesh.num_facets();
  SKEWFRAME_CHECK(view.field.size() == nk);
  SKEWFRAME_CHECK(view.constraints.facets.empty() ||
                  static_cast<int>(view.constraints.facets.size()) == nk);
  SKEWFRAME_CHECK(view.energy_density.empty() ||
                  static_cast<int>(view.energy_density.size()) == nk);
}

double energy_of(const FieldView3D& view, int k) {
  return view.energy_density.empty() ? 0.0 : view.energy_density[k];
}
int fixed_of(const FieldView3D& view, int k) {
  return view.constraints.facets.empty() ? 0 : view.constraints.facets[k].count;
}

// Volume-weighted mean over the tets around each vertex of a per-tet value.
template <class ValueOf>
std::vector<double> vertex_means(const TetMesh& mesh, ValueOf value_of) {
  std::vector<double> sum(mesh.num_vertices(), 0.0), weight(mesh.num_vertices(), 0.0);
  for (int k = 0; k < mesh.num_facets(); ++k) {
    const double w = mesh.volume(k), x = value_of(k);
    for (int v : mesh.tets[k]) {
      sum[v] += w * x;
      weight[v] += w;
    }
  }
  for (int v = 0; v < mesh.num_vertices(); ++v) sum[v] = weight[v] > 0 ? sum[v] / weight[v] : 0.0;
  return sum;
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

void add_used_points(Document& doc, const TetMesh& mesh, const UsedPoints& used) {
  add_points(doc, used.size(), [&](int i) { return mesh.vertices[used.vertex[i]]; });
}

void add_vertex_ids(Document& doc, const UsedPoints& used) {
  doc.section("PointData");
  doc.add(scalars(Type::Int64, "vertex", used.size(), [&](int i) { return used.vertex[i]; }));
}

const Seg& edge_of(const FieldView3D& view, int e) {
  SKEWFRAME_CHECK(e >= 0 && e < static_cast<int>(view.topo.edges.size()));
  return view.topo.edges[e];
}

}  // namespace

double frame_segment_half_length_3d(const TetMesh& mesh, int k) {
  const Tet& t = mesh.tets[k];
  double sum = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) sum += (mesh.vertices[t[a]] - mesh.vertices[t[b]]).norm();
  return 0.3 * sum / 6;
}

void write_field_vtu_3d(const std::string& path, const FieldView3D& view, VtkEncoding encoding) {
  check_field_sizes(view);
  const TetMesh& mesh = view.mesh;
  const int nv = mesh.num_vertices(), nk = mesh.num_facets();
  const auto& dirs = view.field.dirs;
  Document doc("UnstructuredGrid", {{"NumberOfPoints", nv}, {"NumberOfCells", nk}});
  add_points(doc, nv, [&](int v) { return mesh.vertices[v]; });
  add_cells(doc, nk, 4, kTetra, [&](int k, int i) { return mesh.tets[k][i]; });

  doc.section("CellData", "Vectors=\"u\" Scalars=\"min_angle_deg\"");
  const char* names[3] = {"u", "v", "w"};
  for (int i = 0; i < 3; ++i) doc.add(vectors(names[i], nk, [&](int k) { return dirs[k][i]; }));
  doc.add(scalars(Type::Float64, "min_angle_deg", nk, [&](int k) { return min_frame_angle_deg_3d(dirs[k]); }));
  doc.add(scalars(Type::Float64, "energy_density", nk, [&](int k) { return energy_of(view, k); }));
  doc.add(scalars(Type::Int32, "fixed", nk, [&](int k) { return fixed_of(view, k); }));

  // Point data for the filters that need it (contours, slices with smooth colouring).
  const std::vector<double> angle = vertex_means(mesh, [&](int k) { return min_frame_angle_deg_3d(dirs[k]); });
  const std::vector<double> energy = vertex_means(mesh, [&](int k) { return energy_of(view, k); });
  doc.section("PointData", "Scalars=\"min_angle_deg\"");
  doc.add(scalars(Type::Float64, "min_angle_deg", nv, [&](int v) { return angle[v]; }));
  doc.add(scalars(Type::Float64, "energy_density", nv, [&](int v) { return energy[v]; }));
  doc.write(path, encoding);
}

void write_singular_edges_vtu_3d(const std::string& path, const FieldView3D& view, VtkEncoding encoding) {
  const auto& edges = view.singular.edges;
  const int n = static_cast<int>(edges.size());
  UsedPoints used;
  std::vector<Seg> lines;
  lines.reserve(edges.size());
  for (const SingularEdge& s : edges) {
    const Seg& e = edge_of(view, s.edge);
    lines.push_back({used.add(e[0]), used.add(e[1])});
  }
  Document doc("UnstructuredGrid", {{"NumberOfPoints", used.size()}, {"NumberOfCells", n}});
  add_used_points(doc, view.mesh, used);
  add_cells(doc, n, 2, kLine, [&](int c, int k) { return lines[c][k]; });
  add_vertex_ids(doc, used);
  doc.section("CellData", "Scalars=\"valence\"");
  doc.add(scalars(Type::Int32, "valence", n, [&](int c) { return static_cast<int>(edges[c].kind); }));
  doc.add(scalars(Type::Int64, "edge", n, [&](int c) { return edges[c].edge; }));
  // OtherEdgeType of the "other" (valence -1) edges, 0 elsewhere (singular_edges_3d.h:
  // 1 whole turn, 2 half turn, 3 three-quarter turn, 4 quarter turn off the edge,
  // 5 three-cycle, 6 jump).
  doc.add(scalars(Type::Int32, "other_type", n, [&](int c) { return static_cast<int>(edges[c].other_type); }));
  doc.write(path, encoding);
}

void write_features_vtu_3d(const std::string& path, const FieldView3D& view, VtkEncoding encoding) {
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
  // Cells: the feature lines first, then the corners.
  Document doc("UnstructuredGrid", {{"NumberOfPoints", used.size()}, {"NumberOfCells", nl + nc}});
  add_used_points(doc, view.mesh, used);
  add_cells(
      doc, nl + nc, [&](int c) { return c < nl ? 2 : 1; }, [&](int c) { return c < nl ? kLine : kVertex; },
      [&](int c, int k) { return c < nl ? lines[c][k] : corner_points[c - nl]; });
  add_vertex_ids(doc, used);
  doc.section("CellData", "Scalars=\"kind\"");
  doc.add(scalars(Type::Int32, "kind", nl + nc, [&](int c) { return c < nl ? 1 : 2; }));
  doc.add(scalars(Type::Int64, "id", nl + nc, [&](int c) { return c < nl ? features[c] : corners[c - nl]; }));
  doc.write(path, encoding);
}

void write_frames_vtp_3d(const std::string& path, const FieldView3D& view, VtkEncoding encoding) {
  check_field_sizes(view);
  const TetMesh& mesh = view.mesh;
  const auto& dirs = view.field.dirs;
  const int nk = mesh.num_facets(), nl = 3 * nk;
  // Line 3k + i is direction i (0: u, 1: v, 2: w) of tet k, points 2l and 2l + 1 its ends.
  Document doc("PolyData", {{"NumberOfPoints", 2 * nl}, {"NumberOfVerts", 0}, {"NumberOfLines", nl},
                            {"NumberOfStrips", 0}, {"NumberOfPolys", 0}});
  add_points(doc, 2 * nl, [&](int p) {
    const int l = p / 2, k = l / 3;
    const double h = frame_segment_half_length_3d(mesh, k);
    return Vec3(mesh.centroid(k) + (p % 2 == 0 ? -h : h) * dirs[k][l % 3]);
  });
  doc.section("Lines");
  add_connectivity(doc, nl, [](int) { return 2; }, [](int l, int k) { return 2 * l + k; });
  doc.section("CellData", "Scalars=\"direction\"");
  doc.add(scalars(Type::Int32, "direction", nl, [](int l) { return l % 3; }));
  doc.add(scalars(Type::Int64, "facet", nl, [](int l) { return l / 3; }));
  doc.add(scalars(Type::Float64, "min_angle_deg", nl, [&](int l) { return min_frame_angle_deg_3d(dirs[l / 3]); }));
  doc.add(scalars(Type::Int32, "fixed", nl, [&](int l) { return fixed_of(view, l / 3); }));
  doc.add(vectors("vector", nl, [&](int l) { return dirs[l / 3][l % 3]; }));
  doc.section("PointData", "Scalars=\"direction\"");
  doc.add(scalars(Type::Int32, "direction", 2 * nl, [](int p) { return (p / 2) % 3; }));
  doc.write(path, encoding);
}

}  // namespace skewframe
