// Tests of the 3D field writers: VTU (tets, singular edges, features), gmsh .msh with
// four views, plain text, and the two-panel PNG. The meshes are small structured boxes
// with a topology filled here, so that the writers are tested on their own.
#include <cairo.h>
#include <gmsh.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/gmsh_field_writer.h"
#include "support/vtk_read.h"

namespace fs = std::filesystem;
using namespace skewframe;
using skewframe::test::read_vtk;
using skewframe::test::VtkFile;

namespace {

// [0, n]^3 as n^3 unit cubes, each split into the 6 tets around its main diagonal
// (conforming), every tet positively oriented.
TetMesh cube_grid(int n) {
  TetMesh m;
  m.source = "cube_grid";
  auto id = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.emplace_back(i, j, k);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          Tet t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          const Vec3& a = m.vertices[t[0]];
          const double det = (m.vertices[t[1]] - a)
                                 .cross(m.vertices[t[2]] - a)
                                 .dot(m.vertices[t[3]] - a);
          if (det < 0) std::swap(t[2], t[3]);
          m.tets.push_back(t);
        }
  for (int v = 0; v < m.num_vertices(); ++v) m.raw_vertex.push_back(v);
  return m;
}

// The parts of a TetTopology the writers use: faces with their tets, the boundary
// triangles oriented outward with their normals, the edges.
TetTopology small_topology(const TetMesh& m) {
  TetTopology t;
  std::map<Tri, int> face_id;
  std::map<Seg, int> edge_id;
  t.tet_faces.resize(m.tets.size());
  for (int k = 0; k < m.num_facets(); ++k) {
    const Tet& tet = m.tets[k];
    for (int i = 0; i < 4; ++i) {
      Tri f{tet[(i + 1) % 4], tet[(i + 2) % 4], tet[(i + 3) % 4]};
      std::sort(f.begin(), f.end());
      auto [it, fresh] = face_id.try_emplace(f, static_cast<int>(t.faces.size()));
      if (fresh) {
        t.faces.push_back(f);
        t.face_tets.push_back({k, -1});
      } else {
        t.face_tets[it->second][1] = k;
      }
      t.tet_faces[k][i] = it->second;
      for (int j = i + 1; j < 4; ++j) {
        const Seg e{std::min(tet[i], tet[j]), std::max(tet[i], tet[j])};
        auto [et, efresh] = edge_id.try_emplace(e, static_cast<int>(t.edges.size()));
        if (efresh) {
          t.edges.push_back(e);
          t.edge_tets.emplace_back();
        }
        t.edge_tets[et->second].push_back(k);
      }
    }
  }
  for (int f = 0; f < static_cast<int>(t.faces.size()); ++f) {
    if (t.face_tets[f][1] >= 0) continue;
    const Tet& tet = m.tets[t.face_tets[f][0]];
    const int opposite = *std::find_if(tet.begin(), tet.end(), [&](int v) {
      return std::find(t.faces[f].begin(), t.faces[f].end(), v) == t.faces[f].end();
    });
    Tri tri = t.faces[f];
    const Vec3 &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
    Vec3 n = (b - a).cross(c - a);
    if (n.dot(m.vertices[opposite] - a) > 0) {
      std::swap(tri[1], tri[2]);
      n = -n;
    }
    t.boundary_faces.push_back(f);
    t.boundary_tri.push_back(tri);
    t.boundary_normal.push_back(n.normalized());
  }
  for (int f = 0; f < static_cast<int>(t.faces.size()); ++f)
    if (t.face_tets[f][1] >= 0) t.pairs.push_back(f);
  return t;
}

int find_edge(const TetTopology& topo, int a, int b) {
  const Seg e{std::min(a, b), std::max(a, b)};
  const auto it = std::find(topo.edges.begin(), topo.edges.end(), e);
  return it == topo.edges.end() ? -1 : static_cast<int>(it - topo.edges.begin());
}

std::array<Vec3, 3> frame_with_angle(double deg, double turn) {
  const double a = deg2rad(deg), c = std::cos(turn), s = std::sin(turn);
  return {Vec3(c, s, 0), Vec3(std::cos(turn + a), std::sin(turn + a), 0), Vec3(0, 0, 1)};
}

// A box of n^3 cubes; tets with centroid x < n/2 get frames whose smallest angle is
// `left_deg`, the others orthogonal frames; feature edges along the 12 box edges,
// corners at the 8 box corners; singular edges on the vertical centre line.
struct Scene {
  TetMesh mesh;
  TetTopology topo;
  FrameField3D field;
  Constraints3D constraints;
  SingularEdges3D singular;
  std::vector<double> energy;

  Scene(int n, double left_deg, bool with_singular) : mesh(cube_grid(n)), topo(small_topology(mesh)) {
    const int nk = mesh.num_facets();
    field.dirs.resize(nk);
    constraints.facets.resize(nk);
    for (int k = 0; k < nk; ++k) {
      Vec3 c = Vec3::Zero();
      for (int v : mesh.tets[k]) c += mesh.vertices[v] / 4;
      field.dirs[k] = frame_with_angle(c.x() < 0.5 * n ? left_deg : 90.0, 0.1 * c.y() + 0.05 * k);
      energy.push_back(0.001 * k + 1.0 / 3.0);
      constraints.facets[k].count = k % 4;
    }
    auto on = [&](double x) { return x == 0 || x == n; };
    for (int e = 0; e < static_cast<int>(topo.edges.size()); ++e) {
      const Vec3 &a = mesh.vertices[topo.edges[e][0]], &b = mesh.vertices[topo.edges[e][1]];
      int planes = 0;
      for (int d = 0; d < 3; ++d) planes += on(a[d]) && a[d] == b[d];
      if (planes >= 2) constraints.feature_edges.push_back(e);
    }
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const Vec3& p = mesh.vertices[v];
      if (on(p.x()) && on(p.y()) && on(p.z())) constraints.corner_vertices.push_back(v);
    }
    if (with_singular) {
      auto vid = [&](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
      const int h = n / 2;
      for (int k = 0; k < n; ++k)
        singular.edges.push_back({find_edge(topo, vid(h, h, k), vid(h, h, k + 1)), EdgeKind::Valence3});
      singular.valence3 = n;
    }
  }
  FieldView3D view() const { return {mesh, topo, field, constraints, singular, energy}; }
  double min_angle(int k) const {
    const auto a = frame_angles_3d(field.dirs[k]);
    return rad2deg(std::min({a[0], a[1], a[2]}));
  }
};

class Writers3DTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    dir_ = fs::temp_directory_path() /
           ("skewframe_writers3d_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

constexpr VtkEncoding kEncodings[] = {VtkEncoding::Binary, VtkEncoding::Ascii};

void expect_vec3(const std::vector<double>& data, int i, const Vec3& expected) {
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(data[3 * i + k], expected[k]) << "item " << i;
}

void expect_well_formed(const std::string& xml, int points, int cells) {
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(xml, "<VTKFile type=\"UnstructuredGrid\""), 1);
  EXPECT_NE(xml.find("NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfCells=\"" +
                     std::to_string(cells) + "\""),
            std::string::npos);
  EXPECT_EQ(count(xml, "<DataArray"), count(xml, "</DataArray>"));
  EXPECT_NE(xml.find("</Piece>"), std::string::npos);
}

TEST_F(Writers3DTest, VtuFieldIsWellFormedAndRoundTrips) {
  for (const VtkEncoding encoding : kEncodings) {
    SCOPED_TRACE(encoding == VtkEncoding::Binary ? "binary" : "ascii");
    const Scene s(2, 35.0, true);
    const std::string file = path("field.vtu");
    write_field_vtu_3d(file, s.view(), encoding);
    const VtkFile vtk = read_vtk(file);
    const std::string& xml = vtk.xml;
    const int nv = s.mesh.num_vertices(), nk = s.mesh.num_facets();
    expect_well_formed(xml, nv, nk);

    const auto points = vtk("Points");
    ASSERT_EQ(points.size(), 3u * nv);
    for (int v = 0; v < nv; ++v) expect_vec3(points, v, s.mesh.vertices[v]);
    const auto conn = vtk("connectivity"), offsets = vtk("offsets");
    const auto types = vtk("types");
    ASSERT_EQ(conn.size(), 4u * nk);
    ASSERT_EQ(offsets.size(), std::size_t(nk));
    ASSERT_EQ(types.size(), std::size_t(nk));
    for (int k = 0; k < nk; ++k) {
      for (int i = 0; i < 4; ++i) EXPECT_EQ(conn[4 * k + i], s.mesh.tets[k][i]);
      EXPECT_EQ(offsets[k], 4 * (k + 1));
      EXPECT_EQ(types[k], 10);  // VTK_TETRA
    }

    const char* names[3] = {"u", "v", "w"};
    for (int i = 0; i < 3; ++i) {
      const auto d = vtk(names[i]);
      ASSERT_EQ(d.size(), 3u * nk) << names[i];
      for (int k = 0; k < nk; ++k) expect_vec3(d, k, s.field.dirs[k][i]);
    }
    EXPECT_NE(xml.find("Name=\"u\" NumberOfComponents=\"3\""), std::string::npos);
    const auto angle = vtk("min_angle_deg"), energy = vtk("energy_density");
    const auto fixed = vtk("fixed");
    ASSERT_EQ(angle.size(), std::size_t(nk));
    ASSERT_EQ(energy.size(), std::size_t(nk));
    ASSERT_EQ(fixed.size(), std::size_t(nk));
    for (int k = 0; k < nk; ++k) {
      EXPECT_DOUBLE_EQ(angle[k], s.min_angle(k));
      EXPECT_DOUBLE_EQ(energy[k], s.energy[k]);
      EXPECT_EQ(fixed[k], s.constraints.facets[k].count);
    }
    // Both kinds of frames are there: 35 deg on the left, 90 deg on the right.
    EXPECT_NEAR(*std::min_element(angle.begin(), angle.end()), 35.0, 1e-9);
    EXPECT_NEAR(*std::max_element(angle.begin(), angle.end()), 90.0, 1e-9);
  }
}

TEST_F(Writers3DTest, VtuFieldWritesZerosForMissingConstraintsAndEnergy) {
  for (const VtkEncoding encoding : kEncodings) {
    SCOPED_TRACE(encoding == VtkEncoding::Binary ? "binary" : "ascii");
    const Scene s(1, 60.0, false);
    const Constraints3D none;
    const std::vector<double> no_energy;
    const FieldView3D view{s.mesh, s.topo, s.field, none, s.singular, no_energy};
    const std::string file = path("field.vtu");
    write_field_vtu_3d(file, view, encoding);
    const VtkFile vtk = read_vtk(file);
    const std::string& xml = vtk.xml;
    for (const char* name : {"energy_density", "fixed"}) {
      const auto d = vtk(name);
      ASSERT_EQ(d.size(), std::size_t(s.mesh.num_facets())) << name;
      for (double x : d) EXPECT_EQ(x, 0.0) << name;
    }
  }
}

TEST_F(Writers3DTest, VtuSingularEdgesAreLinesWithValence) {
  for (const VtkEncoding encoding : kEncodings) {
    SCOPED_TRACE(encoding == VtkEncoding::Binary ? "binary" : "ascii");
    Scene s(2, 35.0, true);
    // One edge of each kind besides the two valence 3 ones.
    s.singular.edges.push_back({find_edge(s.topo, 13, 14), EdgeKind::Valence5});
    s.singular.edges.push_back({find_edge(s.topo, 13, 16), EdgeKind::Other, OtherEdgeType::ThreeCycle});
    for (const SingularEdge& e : s.singular.edges) ASSERT_GE(e.edge, 0);
    const std::string file = path("singular.vtu");
    write_singular_edges_vtu_3d(file, s.view(), encoding);
    const VtkFile vtk = read_vtk(file);
    const std::string& xml = vtk.xml;
    const int n = static_cast<int>(s.singular.edges.size());

    const auto points = vtk("Points"), vertex = vtk("vertex");
    const int np = static_cast<int>(vertex.size());
    expect_well_formed(xml, np, n);
    ASSERT_EQ(points.size(), 3u * np);
    for (int p = 0; p < np; ++p) expect_vec3(points, p, s.mesh.vertices[int(vertex[p])]);
    const auto conn = vtk("connectivity"), types = vtk("types");
    const auto offsets = vtk("offsets");
    const auto valence = vtk("valence"), edge = vtk("edge"), other_type = vtk("other_type");
    ASSERT_EQ(conn.size(), 2u * n);
    ASSERT_EQ(types.size(), std::size_t(n));
    ASSERT_EQ(offsets.size(), std::size_t(n));
    ASSERT_EQ(valence.size(), std::size_t(n));
    ASSERT_EQ(edge.size(), std::size_t(n));
    ASSERT_EQ(other_type.size(), std::size_t(n));
    EXPECT_NE(xml.find("<DataArray type=\"Int32\" Name=\"valence\""), std::string::npos);
    const std::vector<double> expected_valence{3, 3, 5, -1};
    for (int c = 0; c < n; ++c) {
      EXPECT_EQ(types[c], 3);  // VTK_LINE
      EXPECT_EQ(offsets[c], 2 * (c + 1));
      EXPECT_EQ(valence[c], expected_valence[c]);
      EXPECT_EQ(edge[c], s.singular.edges[c].edge);
      EXPECT_EQ(other_type[c], c == 3 ? static_cast<int>(OtherEdgeType::ThreeCycle) : 0);
      const Seg& e = s.topo.edges[s.singular.edges[c].edge];
      Seg got{int(vertex[int(conn[2 * c])]), int(vertex[int(conn[2 * c + 1])])};
      EXPECT_EQ(got, e);
    }
  }
}

TEST_F(Writers3DTest, VtuFeaturesAreLinesAndCornerVertices) {
  for (const VtkEncoding encoding : kEncodings) {
    SCOPED_TRACE(encoding == VtkEncoding::Binary ? "binary" : "ascii");
    const Scene s(2, 35.0, false);
    const int nl = static_cast<int>(s.constraints.feature_edges.size());
    const int nc = static_cast<int>(s.constraints.corner_vertices.size());
    ASSERT_EQ(nl, 24);  // 12 box edges of 2 mesh edges each
    ASSERT_EQ(nc, 8);
    const std::string file = path("features.vtu");
    write_features_vtu_3d(file, s.view(), encoding);
    const VtkFile vtk = read_vtk(file);
    const std::string& xml = vtk.xml;

    const auto points = vtk("Points"), vertex = vtk("vertex");
    const int np = static_cast<int>(vertex.size());
    EXPECT_EQ(np, 20);  // 8 corners and 12 edge midpoints
    expect_well_formed(xml, np, nl + nc);
    for (int p = 0; p < np; ++p) expect_vec3(points, p, s.mesh.vertices[int(vertex[p])]);
    const auto conn = vtk("connectivity"), types = vtk("types");
    const auto offsets = vtk("offsets"), kind = vtk("kind");
    const auto id = vtk("id");
    ASSERT_EQ(conn.size(), std::size_t(2 * nl + nc));
    ASSERT_EQ(types.size(), std::size_t(nl + nc));
    ASSERT_EQ(kind.size(), std::size_t(nl + nc));
    ASSERT_EQ(id.size(), std::size_t(nl + nc));
    EXPECT_EQ(offsets.back(), 2 * nl + nc);
    for (int c = 0; c < nl; ++c) {
      EXPECT_EQ(types[c], 3);
      EXPECT_EQ(kind[c], 1);
      EXPECT_EQ(id[c], s.constraints.feature_edges[c]);
      const Seg got{int(vertex[int(conn[2 * c])]), int(vertex[int(conn[2 * c + 1])])};
      EXPECT_EQ(got, s.topo.edges[s.constraints.feature_edges[c]]);
    }
    for (int c = 0; c < nc; ++c) {
      EXPECT_EQ(types[nl + c], 1);  // VTK_VERTEX
      EXPECT_EQ(kind[nl + c], 2);
      EXPECT_EQ(id[nl + c], s.constraints.corner_vertices[c]);
      EXPECT_EQ(vertex[int(conn[2 * nl + c])], s.constraints.corner_vertices[c]);
    }
  }
}

TEST_F(Writers3DTest, VtuWithoutSingularEdgesOrFeaturesIsEmptyButValid) {
  Scene s(1, 60.0, false);
  s.constraints.feature_edges.clear();
  s.constraints.corner_vertices.clear();
  for (const VtkEncoding encoding : kEncodings) {
    write_singular_edges_vtu_3d(path("s.vtu"), s.view(), encoding);
    write_features_vtu_3d(path("f.vtu"), s.view(), encoding);
    for (const char* name : {"s.vtu", "f.vtu"}) expect_well_formed(read_vtk(path(name)).xml, 0, 0);
  }
}

TEST_F(Writers3DTest, VtuFieldHasVertexMeansAsPointData) {
  const Scene s(2, 35.0, true);
  write_field_vtu_3d(path("field.vtu"), s.view());
  const VtkFile vtk = read_vtk(path("field.vtu"));
  const auto angle = vtk("min_angle_deg", "PointData"), energy = vtk("energy_density", "PointData");
  ASSERT_EQ(angle.size(), std::size_t(s.mesh.num_vertices()));
  ASSERT_EQ(energy.size(), std::size_t(s.mesh.num_vertices()));
  for (int v = 0; v < s.mesh.num_vertices(); ++v) {
    double sum = 0, w = 0;
    for (int k = 0; k < s.mesh.num_facets(); ++k)
      for (int i : s.mesh.tets[k])
        if (i == v) {
          sum += s.mesh.volume(k) * s.min_angle(k);
          w += s.mesh.volume(k);
        }
    EXPECT_NEAR(angle[v], sum / w, 1e-9) << v;
  }
  EXPECT_EQ(vtk.find("min_angle_deg")->section, "CellData");
}

TEST_F(Writers3DTest, FramesVtpAreThreeSegmentsPerTetThroughItsCentroid) {
  for (const VtkEncoding encoding : kEncodings) {
    const Scene s(2, 35.0, true);
    write_frames_vtp_3d(path("frames.vtp"), s.view(), encoding);
    const VtkFile vtk = read_vtk(path("frames.vtp"));
    const int nk = s.mesh.num_facets(), nl = 3 * nk;
    const auto points = vtk("Points"), direction = vtk("direction", "CellData"), facet = vtk("facet");
    const auto conn = vtk("connectivity", "Lines");
    ASSERT_EQ(points.size(), 6u * nl);
    ASSERT_EQ(direction.size(), std::size_t(nl));
    ASSERT_EQ(conn.size(), 2u * nl);
    for (int l = 0; l < nl; ++l) {
      const int k = l / 3;
      EXPECT_EQ(direction[l], l % 3);
      EXPECT_EQ(facet[l], k);
      const Vec3 a(points[6 * l], points[6 * l + 1], points[6 * l + 2]);
      const Vec3 b(points[6 * l + 3], points[6 * l + 4], points[6 * l + 5]);
      EXPECT_LT((0.5 * (a + b) - s.mesh.centroid(k)).norm(), 1e-12);
      EXPECT_NEAR((b - a).norm(), 2 * frame_segment_half_length_3d(s.mesh, k), 1e-12);
      EXPECT_LT((b - a).normalized().cross(s.field.dirs[k][l % 3]).norm(), 1e-12);
    }
  }
}

TEST_F(Writers3DTest, GmshOpensTheFramesAsSegmentsWithTheVectorViewsHidden) {
  const Scene s(2, 35.0, true);
  write_field_msh_3d(path("field.msh"), s.view());
  write_frames_pos_3d(path("frames.pos"), s.view());
  detail::write_frames_opt(path("field.msh.opt"), 4, 3, 3, "frames.pos");
  EXPECT_EQ(read_text(path("field.msh")).find("InterpolationScheme"), std::string::npos);
  GmshSession session;
  gmsh::open(path("field.msh"));
  EXPECT_TRUE(session.errors().empty());
  std::vector<int> tags;
  gmsh::view::getTags(tags);
  ASSERT_EQ(tags.size(), 5u);
  std::vector<double> visible;
  for (int tag : tags) {
    double vis = -1;
    gmsh::option::getNumber("View[" + std::to_string(gmsh::view::getIndex(tag)) + "].Visible", vis);
    visible.push_back(vis);
  }
  EXPECT_EQ(visible, (std::vector<double>{0, 0, 0, 1, 1}));
  std::vector<std::string> types;
  std::vector<int> counts;
  std::vector<std::vector<double>> data;
  gmsh::view::getListData(tags[4], types, counts, data);
  EXPECT_EQ(types, (std::vector<std::string>{"SL"}));
  EXPECT_EQ(counts, (std::vector<int>{3 * s.mesh.num_facets()}));
}

TEST_F(Writers3DTest, GmshFieldOpensWithFourViews) {
  const Scene s(2, 35.0, true);
  const std::string file = path("field.msh");
  const int nk = s.mesh.num_facets();
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  write_field_msh_3d(file, s.view());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");

  const std::string text = read_text(file);
  EXPECT_EQ(text.rfind("$MeshFormat\n4.1 0", 0), 0u);
  EXPECT_EQ(count(text, "$Nodes"), 1);
  EXPECT_EQ(count(text, "$ElementData"), 4);

  GmshSession session;
  gmsh::open(file);
  EXPECT_TRUE(session.errors().empty());
  std::vector<std::size_t> elem_tags, elem_nodes;
  gmsh::model::mesh::getElementsByType(4, elem_tags, elem_nodes);
  ASSERT_EQ(elem_tags.size(), std::size_t(nk));
  for (std::size_t i = 0; i < elem_tags.size(); ++i) {
    const int k = static_cast<int>(elem_tags[i]) - 1;
    ASSERT_GE(k, 0);
    ASSERT_LT(k, nk);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(elem_nodes[4 * i + j], std::size_t(s.mesh.tets[k][j] + 1));
  }
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(node_tags, coords, params);
  ASSERT_EQ(node_tags.size(), std::size_t(s.mesh.num_vertices()));
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    for (int d = 0; d < 3; ++d)
      EXPECT_EQ(coords[3 * i + d], s.mesh.vertices[node_tags[i] - 1][d]);

  std::vector<int> tags;
  gmsh::view::getTags(tags);
  ASSERT_EQ(tags.size(), 4u);
  std::vector<std::string> names;
  for (int tag : tags) {
    std::string name;
    gmsh::option::getString("View[" + std::to_string(gmsh::view::getIndex(tag)) + "].Name", name);
    names.push_back(name);
    std::string type;
    std::vector<std::size_t> data_tags;
    std::vector<std::vector<double>> data;
    double time;
    int components;
    gmsh::view::getModelData(tag, 0, type, data_tags, data, time, components);
    EXPECT_EQ(type, "ElementData");
    ASSERT_EQ(data_tags.size(), std::size_t(nk));
    for (std::size_t i = 0; i < data_tags.size(); ++i) {
      const int k = static_cast<int>(data_tags[i]) - 1;
      ASSERT_GE(k, 0);
      ASSERT_LT(k, nk);
      if (name == "min_angle_deg") {
        ASSERT_EQ(components, 1);
        EXPECT_NEAR(data[i][0], s.min_angle(k), 1e-12);
      } else {
        ASSERT_EQ(components, 3);
        const int slot = name == "u" ? 0 : name == "v" ? 1 : 2;
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(data[i][d], s.field.dirs[k][slot][d], 1e-14);
      }
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"u", "v", "w", "min_angle_deg"}));
}

TEST_F(Writers3DTest, GmshWriterKeepsTheCallersGmshState) {
  const Scene s(1, 60.0, false);
  GmshSession session;  // the caller's: the writer's session nests in it
  gmsh::model::add("caller_model");
  const int caller_view = gmsh::view::add("caller_view");
  gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
  std::vector<std::string> models_before, models_after;
  gmsh::model::list(models_before);

  write_field_msh_3d(path("a.msh"), s.view());
  std::string current;
  gmsh::model::getCurrent(current);
  EXPECT_EQ(current, "caller_model");
  gmsh::model::list(models_after);
  EXPECT_EQ(models_after, models_before);
  std::vector<int> tags;
  gmsh::view::getTags(tags);
  EXPECT_EQ(tags, std::vector<int>{caller_view});
  double version = 0;
  gmsh::option::getNumber("Mesh.MshFileVersion", version);
  EXPECT_EQ(version, 2.2);
  EXPECT_EQ(read_text(path("a.msh")).rfind("$MeshFormat\n4.1 0", 0), 0u);
  EXPECT_TRUE(session.errors().empty());
}

TEST_F(Writers3DTest, TextFieldHasHeaderAndOneLinePerTet) {
  const Scene s(2, 35.0, false);
  const std::string file = path("field.txt");
  write_field_txt_3d(file, s.view());
  std::ifstream in(file);
  std::string line;
  bool header_done = false, columns_named = false;
  int k = 0;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      EXPECT_FALSE(header_done) << "comment after the data";
      columns_named |=
          line == "# facet ux uy uz vx vy vz wx wy wz min_angle_deg fixed";
      continue;
    }
    header_done = true;
    std::istringstream ls(line);
    int facet, fixed;
    std::array<Vec3, 3> d;
    double angle;
    ASSERT_TRUE(ls >> facet) << line;
    for (Vec3& x : d) ASSERT_TRUE(ls >> x.x() >> x.y() >> x.z()) << line;
    ASSERT_TRUE(ls >> angle >> fixed) << line;
    std::string rest;
    EXPECT_FALSE(ls >> rest) << "extra columns: " << line;
    ASSERT_EQ(facet, k);
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(d[i][c], s.field.dirs[k][i][c]);
    EXPECT_DOUBLE_EQ(angle, s.min_angle(k));
    EXPECT_EQ(fixed, s.constraints.facets[k].count);
    ++k;
  }
  EXPECT_TRUE(columns_named);
  EXPECT_EQ(k, s.mesh.num_facets());
}

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

SurfacePtr read_png(const std::string& file) {
  return SurfacePtr(cairo_image_surface_create_from_png(file.c_str()), &cairo_surface_destroy);
}

struct Pixel {
  int r, g, b;
};
Pixel pixel(cairo_surface_t* img, int x, int y) {
  const unsigned char* row =
      cairo_image_surface_get_data(img) + y * cairo_image_surface_get_stride(img);
  const auto px = reinterpret_cast<const uint32_t*>(row)[x];
  return {int(px >> 16 & 255), int(px >> 8 & 255), int(px & 255)};
}

// Pixels of the half [x0, x1) of the picture for which `keep` holds.
template <class Keep>
long count_pixels(cairo_surface_t* img, int x0, int x1, Keep keep) {
  long n = 0;
  for (int y = 0; y < cairo_image_surface_get_height(img); ++y)
    for (int x = x0; x < x1; ++x) n += keep(pixel(img, x, y));
  return n;
}

bool is_red(const Pixel& p) { return p.r > 180 && p.g < 70 && p.b < 70; }

// Within `tol` of the colour the ramp gives `deg`.
auto near_colour(double deg, int tol = 2) {
  const std::array<double, 3> c = angle_colour_3d(deg);
  const int r = int(std::lround(255 * c[0])), g = int(std::lround(255 * c[1])),
            b = int(std::lround(255 * c[2]));
  return [=](const Pixel& p) {
    return std::abs(p.r - r) <= tol && std::abs(p.g - g) <= tol && std::abs(p.b - b) <= tol;
  };
}

TEST_F(Writers3DTest, PngShowsTwoPanelsSingularEdgesAndAngles) {
  const Scene s(4, 20.0, true);
  const std::string file = path("field.png");
  RenderOptions3D opt;
  opt.long_side_px = 1200;
  render_field_png_3d(file, s.view(), opt);

  const std::string bytes = read_text(file);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const SurfacePtr img = read_png(file);
  ASSERT_EQ(cairo_surface_status(img.get()), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(img.get());
  const int h = cairo_image_surface_get_height(img.get());
  EXPECT_EQ(w, 1200);  // two panels side by side: the width is the long side
  EXPECT_LE(h, w);
  EXPECT_GT(h, w / 3);

  const long non_white =
      count_pixels(img.get(), 0, w, [](const Pixel& p) { return p.r < 250 || p.g < 250 || p.b < 250; });
  EXPECT_GT(non_white, 0.25 * w * h);
  // A corner of the picture is margin: white.
  const Pixel corner = pixel(img.get(), w - 2, h - 2);
  EXPECT_EQ(corner.r + corner.g + corner.b, 3 * 255);

  // Left panel: the valence 3 edges in red, many more red pixels than the legend's.
  const Scene plain(4, 20.0, false);
  const std::string plain_file = path("plain.png");
  render_field_png_3d(plain_file, plain.view(), opt);
  const SurfacePtr plain_img = read_png(plain_file);
  ASSERT_EQ(cairo_image_surface_get_height(plain_img.get()), h);
  const long red = count_pixels(img.get(), 0, w / 2, is_red);
  const long red_plain = count_pixels(plain_img.get(), 0, w / 2, is_red);
  EXPECT_GT(red, red_plain + 500) << red << " vs " << red_plain;
  EXPECT_LT(red_plain, 400);  // the legend's sample line only

  // Right panel: the 20 deg tets and the 90 deg tets in their own colours (the colour
  // bar has only a thin stripe of each).
  const long c20 = count_pixels(img.get(), w / 2, w, near_colour(20));
  const long c90 = count_pixels(img.get(), w / 2, w, near_colour(90));
  EXPECT_GT(c20, 5000);
  EXPECT_GT(c90, 5000);
  EXPECT_LT(count_pixels(img.get(), 0, w / 2, near_colour(20)), 50);  // left panel is grey

  // All orthogonal: no 20 deg area on the right.
  const Scene orthogonal(4, 90.0, false);
  const std::string ortho_file = path("ortho.png");
  render_field_png_3d(ortho_file, orthogonal.view(), opt);
  const SurfacePtr ortho_img = read_png(ortho_file);
  EXPECT_LT(count_pixels(ortho_img.get(), w / 2, w, near_colour(20)), 1000);
  EXPECT_GT(count_pixels(ortho_img.get(), w / 2, w, near_colour(90)), c90 + 5000);

  // Deterministic.
  const std::string again = path("again.png");
  render_field_png_3d(again, s.view(), opt);
  EXPECT_EQ(read_text(again), bytes);
}

TEST_F(Writers3DTest, PngLongSideIsClampedToAtLeast1000) {
  const Scene s(1, 60.0, false);
  RenderOptions3D opt;
  opt.long_side_px = 300;
  render_field_png_3d(path("small.png"), s.view(), opt);
  const SurfacePtr img = read_png(path("small.png"));
  ASSERT_EQ(cairo_surface_status(img.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(img.get()), 1000);
  EXPECT_LE(cairo_image_surface_get_height(img.get()), 1000);
}

TEST_F(Writers3DTest, PngOfATallBoxFitsTheLongSide) {
  Scene s(1, 60.0, false);
  for (Vec3& p : s.mesh.vertices) p.z() *= 6;  // a tall column
  RenderOptions3D opt;
  opt.long_side_px = 1000;
  render_field_png_3d(path("tall.png"), s.view(), opt);
  const SurfacePtr img = read_png(path("tall.png"));
  ASSERT_EQ(cairo_surface_status(img.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(img.get()), 1000);
  EXPECT_EQ(cairo_image_surface_get_height(img.get()), 1000);
}

TEST(AngleColour3D, DarkRedAtZeroLightBlueAtNinetyClamped) {
  const auto c0 = angle_colour_3d(0), c90 = angle_colour_3d(90), c45 = angle_colour_3d(45);
  EXPECT_GT(c0[0], 2 * c0[1]);
  EXPECT_GT(c0[0], 2 * c0[2]);
  EXPECT_LT(c0[0] + c0[1] + c0[2], 0.8);  // dark
  EXPECT_GT(c90[2], c90[0]);               // bluish
  EXPECT_GT(c90[0] + c90[1] + c90[2], 1.8);  // light
  EXPECT_NE(c45, c0);
  EXPECT_NE(c45, c90);
  EXPECT_EQ(angle_colour_3d(-5), c0);
  EXPECT_EQ(angle_colour_3d(120), c90);
  // Lightness grows from 0 to 70 deg.
  double last = -1;
  for (double d = 0; d <= 70; d += 5) {
    const auto c = angle_colour_3d(d);
    const double light = c[0] + c[1] + c[2];
    EXPECT_GT(light, last) << d;
    last = light;
  }
}

TEST_F(Writers3DTest, UnwritablePathThrowsOutputError) {
  const Scene s(1, 60.0, true);
  const std::string bad = path("missing_dir/out");
  auto expect_output_error = [&](auto write, const std::string& ext) {
    try {
      write(bad + ext, s.view());
      ADD_FAILURE() << "no exception for " << ext;
    } catch (const OutputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(bad + ext + ": cannot write: ", 0), 0u) << e.what();
    }
  };
  expect_output_error([](const std::string& p, const FieldView3D& v) { write_field_vtu_3d(p, v); }, ".vtu");
  expect_output_error([](const std::string& p, const FieldView3D& v) { write_singular_edges_vtu_3d(p, v); }, ".vtu");
  expect_output_error([](const std::string& p, const FieldView3D& v) { write_features_vtu_3d(p, v); }, ".vtu");
  expect_output_error([](const std::string& p, const FieldView3D& v) { write_frames_vtp_3d(p, v); }, ".vtp");
  expect_output_error(write_frames_pos_3d, ".pos");
  expect_output_error(write_field_msh_3d, ".msh");
  expect_output_error(write_field_txt_3d, ".txt");
  expect_output_error([](const std::string& p, const FieldView3D& v) { render_field_png_3d(p, v); },
                      ".png");
}

}  // namespace
