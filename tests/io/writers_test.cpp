// Tests of the field writers: VTU (ParaView), gmsh .msh with views, plain text, PNG.
#include <cairo.h>
#include <gmsh.h>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "skewframe/io/field_files.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/gmsh_field_writer.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/output_error.h"
#include "support/vtk_read.h"

namespace fs = std::filesystem;
using namespace skewframe;
using skewframe::test::read_vtk;
using skewframe::test::VtkFile;

namespace {

// nx x ny squares over [0, w] x [0, h], each split into two counter-clockwise triangles.
TriMesh2D grid_mesh(int nx, int ny, double w, double h) {
  TriMesh2D m;
  m.source = "grid";
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.emplace_back(w * i / nx, h * j / ny);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  for (int v = 0; v < m.num_vertices(); ++v) m.raw_vertex.push_back(v);
  return m;
}

// A mesh, a varied field, constraints on the boundary facets, two singularities.
struct Scene {
  TriMesh2D mesh;
  TriTopology topo;
  FrameField2D field;
  Constraints2D constraints;
  std::vector<Singularity2D> singularities;
  std::vector<double> energy;

  Scene(int nx, int ny, double w, double h, bool tilted) : mesh(grid_mesh(nx, ny, w, h)) {
    if (tilted) {  // a plane of 3D space that is not z = const
      const double c = std::cos(0.3), s = std::sin(0.3);
      mesh.plane.origin = Vec3(1, 2, 3);
      mesh.plane.e1 = Vec3(c, 0, s);
      mesh.plane.e2 = Vec3(0, 1, 0);
      mesh.plane.normal = mesh.plane.e1.cross(mesh.plane.e2);
    }
    topo = build_tri_topology(mesh);
    const int nf = mesh.num_facets();
    field.resize(nf);
    constraints.facets.resize(nf);
    for (int t = 0; t < nf; ++t) {
      const Vec2 c = mesh.centroid(t);
      const double a = 0.7 * c.x() + 0.4 * c.y();
      field.ub[t] = double_angle_of(a);
      field.vb[t] = double_angle_of(a + 1.2 + 0.3 * std::sin(3 * c.y()));
      energy.push_back(0.001 * t + 1.0 / 3.0);
    }
    for (int e : topo.boundary_edges) {
      FacetConstraint2D& fc = constraints.facets[topo.edge_tris[e][0]];
      fc.count = std::min(fc.count + 1, 2);
      fc.source = fc.count == 2 ? ConstraintSource::Corner : ConstraintSource::Boundary;
    }
    const Vec2 centre(0.5 * w, 0.5 * h);
    int vc = 0, vq = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      if ((mesh.vertices[v] - centre).norm() < (mesh.vertices[vc] - centre).norm()) vc = v;
      if ((mesh.vertices[v] - 0.5 * centre).norm() < (mesh.vertices[vq] - 0.5 * centre).norm())
        vq = v;
    }
    singularities.push_back({vc, 0.25, mesh.vertices[vc], false});
    singularities.push_back({vq, -0.25, mesh.vertices[vq], false});
  }
  FieldView2D view() const { return {mesh, topo, field, constraints, singularities, energy}; }
  Vec3 u3(int t) const { return mesh.plane.dir3d(line_direction(field.ub[t])); }
  Vec3 v3(int t) const { return mesh.plane.dir3d(line_direction(field.vb[t])); }
  double angle(int t) const { return rad2deg(frame_acute_angle(field.ub[t], field.vb[t])); }
};

class WritersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static int counter = 0;
    dir_ = fs::temp_directory_path() /
           ("skewframe_writers_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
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

TEST_F(WritersTest, VtuFieldIsWellFormedAndRoundTrips) {
  for (const VtkEncoding encoding : kEncodings) {
    SCOPED_TRACE(encoding == VtkEncoding::Binary ? "binary" : "ascii");
    const Scene s(6, 4, 2.0, 1.0, /*tilted=*/true);
    const std::string file = path("field.vtu");
    write_field_vtu_2d(file, s.view(), encoding);
    const VtkFile vtk = read_vtk(file);
    const std::string& xml = vtk.xml;
    const int nv = s.mesh.num_vertices(), nf = s.mesh.num_facets();

    EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
    EXPECT_NE(xml.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
    EXPECT_NE(xml.find("NumberOfCells=\"" + std::to_string(nf) + "\""), std::string::npos);
    EXPECT_NE(xml.find("NumberOfPoints=\"" + std::to_string(nv) + "\""), std::string::npos);
    EXPECT_EQ(count(xml, "<DataArray"), count(xml, "</DataArray>"));
    EXPECT_EQ(count(xml, "<VTKFile"), 1);
    EXPECT_NE(xml.find("</Piece>"), std::string::npos);

    const auto points = vtk("Points");
    ASSERT_EQ(points.size(), 3u * nv);
    for (int v = 0; v < nv; ++v) expect_vec3(points, v, s.mesh.plane.to3d(s.mesh.vertices[v]));
    const auto conn = vtk("connectivity");
    ASSERT_EQ(conn.size(), 3u * nf);
    for (int t = 0; t < nf; ++t)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(conn[3 * t + k], s.mesh.triangles[t][k]);
    const auto types = vtk("types");
    ASSERT_EQ(types.size(), std::size_t(nf));
    for (double x : types) EXPECT_EQ(x, 5);  // VTK_TRIANGLE
    EXPECT_EQ(vtk("offsets").back(), 3 * nf);

    const auto u = vtk("u"), v = vtk("v");
    const auto angle = vtk("angle_deg"), energy = vtk("energy_density");
    const auto fixed = vtk("fixed");
    ASSERT_EQ(u.size(), 3u * nf);
    ASSERT_EQ(v.size(), 3u * nf);
    ASSERT_EQ(angle.size(), std::size_t(nf));
    ASSERT_EQ(energy.size(), std::size_t(nf));
    ASSERT_EQ(fixed.size(), std::size_t(nf));
    for (int t = 0; t < nf; ++t) {
      expect_vec3(u, t, s.u3(t));
      expect_vec3(v, t, s.v3(t));
      EXPECT_NEAR(std::hypot(u[3 * t], u[3 * t + 1], u[3 * t + 2]), 1.0, 1e-14);
      EXPECT_DOUBLE_EQ(angle[t], s.angle(t));
      EXPECT_GE(angle[t], 0.0);
      EXPECT_LE(angle[t], 90.0);
      EXPECT_DOUBLE_EQ(energy[t], s.energy[t]);
      EXPECT_EQ(fixed[t], s.constraints.facets[t].count);
    }
  }
}

TEST_F(WritersTest, VtuSingularitiesAreVertexCells) {
  for (const VtkEncoding encoding : kEncodings) {
    SCOPED_TRACE(encoding == VtkEncoding::Binary ? "binary" : "ascii");
    const Scene s(6, 4, 2.0, 1.0, /*tilted=*/true);
    const std::string file = path("sing.vtu");
    write_singularities_vtu_2d(file, s.view(), encoding);
    const VtkFile vtk = read_vtk(file);
    const std::string& xml = vtk.xml;
    EXPECT_NE(xml.find("NumberOfPoints=\"2\" NumberOfCells=\"2\""), std::string::npos);
    EXPECT_EQ(count(xml, "<DataArray"), count(xml, "</DataArray>"));
    const auto points = vtk("Points"), index = vtk("index");
    const auto vertex = vtk("vertex"), types = vtk("types");
    ASSERT_EQ(points.size(), 6u);
    ASSERT_EQ(index.size(), 2u);
    ASSERT_EQ(vertex.size(), 2u);
    ASSERT_EQ(types.size(), 2u);
    for (int i = 0; i < 2; ++i) {
      expect_vec3(points, i, s.mesh.plane.to3d(s.singularities[i].position));
      EXPECT_EQ(index[i], s.singularities[i].index);
      EXPECT_EQ(vertex[i], s.singularities[i].vertex);
      EXPECT_EQ(types[i], 1);  // VTK_VERTEX
    }
  }
}

TEST_F(WritersTest, VtuFieldHasVertexMeansAsPointData) {
  const Scene s(6, 4, 2.0, 1.0, /*tilted=*/false);
  const std::string file = path("field.vtu");
  write_field_vtu_2d(file, s.view());
  const VtkFile vtk = read_vtk(file);
  const int nv = s.mesh.num_vertices();
  const auto angle = vtk("angle_deg", "PointData"), energy = vtk("energy_density", "PointData");
  const auto index = vtk("singularity_index", "PointData");
  ASSERT_EQ(angle.size(), std::size_t(nv));
  ASSERT_EQ(energy.size(), std::size_t(nv));
  ASSERT_EQ(index.size(), std::size_t(nv));
  for (int v = 0; v < nv; ++v) {
    double sum = 0, esum = 0, w = 0;
    for (int t = 0; t < s.mesh.num_facets(); ++t)
      for (int k : s.mesh.triangles[t])
        if (k == v) {
          sum += s.mesh.area(t) * s.angle(t);
          esum += s.mesh.area(t) * s.energy[t];
          w += s.mesh.area(t);
        }
    EXPECT_NEAR(angle[v], sum / w, 1e-12) << v;
    EXPECT_NEAR(energy[v], esum / w, 1e-12) << v;
    double expected = 0;
    for (const Singularity2D& sg : s.singularities)
      if (sg.vertex == v) expected = sg.index;
    EXPECT_EQ(index[v], expected) << v;
  }
  // The cell data are still the first arrays of those names.
  EXPECT_EQ(vtk.find("angle_deg")->section, "CellData");
}

TEST_F(WritersTest, BinaryVtuIsCompressedAndSmallerThanText) {
  const Scene s(40, 30, 2.0, 1.0, /*tilted=*/true);
  write_field_vtu_2d(path("b.vtu"), s.view(), VtkEncoding::Binary);
  write_field_vtu_2d(path("a.vtu"), s.view(), VtkEncoding::Ascii);
  const std::string binary = read_text(path("b.vtu")), text = read_text(path("a.vtu"));
  EXPECT_NE(binary.find("format=\"appended\""), std::string::npos);
  EXPECT_EQ(binary.find("format=\"ascii\""), std::string::npos);
  EXPECT_EQ(text.find("format=\"appended\""), std::string::npos);
  EXPECT_LT(binary.size() * 2, text.size());
  EXPECT_EQ(binary.substr(binary.size() - 11), "</VTKFile>\n");
  // Both decode to the same numbers.
  const VtkFile b = read_vtk(path("b.vtu")), a = read_vtk(path("a.vtu"));
  ASSERT_EQ(a.arrays.size(), b.arrays.size());
  for (std::size_t i = 0; i < a.arrays.size(); ++i) {
    EXPECT_EQ(a.arrays[i].name, b.arrays[i].name);
    EXPECT_EQ(a.arrays[i].values, b.arrays[i].values) << a.arrays[i].name;
  }
}

TEST_F(WritersTest, FramesVtpAreSegmentsThroughTheCentroids) {
  for (const VtkEncoding encoding : kEncodings) {
    const Scene s(6, 4, 2.0, 1.0, /*tilted=*/true);
    const std::string file = path("frames.vtp");
    write_frames_vtp_2d(file, s.view(), encoding);
    const VtkFile vtk = read_vtk(file);
    const int nf = s.mesh.num_facets(), nl = 2 * nf;
    EXPECT_NE(vtk.xml.find("<VTKFile type=\"PolyData\""), std::string::npos);
    EXPECT_NE(vtk.xml.find("NumberOfPoints=\"" + std::to_string(2 * nl) + "\" NumberOfVerts=\"0\" NumberOfLines=\"" +
                           std::to_string(nl) + "\""),
              std::string::npos);
    const auto points = vtk("Points"), conn = vtk("connectivity", "Lines"), offsets = vtk("offsets", "Lines");
    const auto direction = vtk("direction", "CellData"), facet = vtk("facet"), angle = vtk("angle_deg");
    const auto vec = vtk("vector"), pdir = vtk("direction", "PointData"), fixed = vtk("fixed");
    ASSERT_EQ(points.size(), 6u * nl);
    ASSERT_EQ(conn.size(), 2u * nl);
    ASSERT_EQ(offsets.size(), std::size_t(nl));
    ASSERT_EQ(direction.size(), std::size_t(nl));
    ASSERT_EQ(vec.size(), 3u * nl);
    ASSERT_EQ(pdir.size(), 2u * nl);
    for (int l = 0; l < nl; ++l) {
      const int t = l / 2;
      EXPECT_EQ(conn[2 * l], 2 * l);
      EXPECT_EQ(conn[2 * l + 1], 2 * l + 1);
      EXPECT_EQ(offsets[l], 2 * (l + 1));
      EXPECT_EQ(direction[l], l % 2);
      EXPECT_EQ(pdir[2 * l], l % 2);
      EXPECT_EQ(facet[l], t);
      EXPECT_DOUBLE_EQ(angle[l], s.angle(t));
      EXPECT_EQ(fixed[l], s.constraints.facets[t].count);
      const Vec3 a(points[6 * l], points[6 * l + 1], points[6 * l + 2]);
      const Vec3 b(points[6 * l + 3], points[6 * l + 4], points[6 * l + 5]);
      const Vec3 c = s.mesh.plane.to3d(s.mesh.centroid(t));
      EXPECT_LT((0.5 * (a + b) - c).norm(), 1e-12);  // through the centroid, both ways
      EXPECT_NEAR((b - a).norm(), 2 * frame_segment_half_length_2d(s.mesh, t), 1e-12);
      const Vec3 d = l % 2 == 0 ? s.u3(t) : s.v3(t);
      EXPECT_LT((b - a).normalized().cross(d).norm(), 1e-12);
      EXPECT_LT((Vec3(vec[3 * l], vec[3 * l + 1], vec[3 * l + 2]) - d).norm(), 1e-15);
    }
  }
}

TEST_F(WritersTest, PvdListsTheDataSetsAsParts) {
  write_pvd(path("result.pvd"), {{"field", "field.vtu"}, {"frames", "frames.vtp"}, {"a&b", "x\".vtu"}});
  const std::string text = read_text(path("result.pvd"));
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0), 0u);
  EXPECT_NE(text.find("<DataSet timestep=\"0\" part=\"0\" name=\"field\" file=\"field.vtu\"/>"), std::string::npos);
  EXPECT_NE(text.find("<DataSet timestep=\"0\" part=\"1\" name=\"frames\" file=\"frames.vtp\"/>"), std::string::npos);
  EXPECT_NE(text.find("name=\"a&amp;b\" file=\"x&quot;.vtu\""), std::string::npos);
  EXPECT_NE(text.find("</Collection>\n</VTKFile>\n"), std::string::npos);
}

TEST_F(WritersTest, GmshOpensTheFramesAsSegmentsWithTheVectorViewsHidden) {
  const Scene s(6, 4, 2.0, 1.0, /*tilted=*/true);
  write_field_msh_2d(path("field.msh"), s.view());
  write_frames_pos_2d(path("frames.pos"), s.view());
  detail::write_frames_opt(path("field.msh.opt"), 3, 2, 2, "frames.pos");
  const std::string msh = read_text(path("field.msh"));
  EXPECT_EQ(msh.find("InterpolationScheme"), std::string::npos);
  EXPECT_EQ(msh.find("INTERPOLATION_SCHEME"), std::string::npos);
  const std::string pos = read_text(path("frames.pos"));
  EXPECT_EQ(count(pos, "SL("), 2 * s.mesh.num_facets());

  GmshSession session;
  gmsh::open(path("field.msh"));  // gmsh merges field.msh.opt, which merges frames.pos
  EXPECT_TRUE(session.errors().empty()) << session.errors().front();
  std::vector<int> tags;
  gmsh::view::getTags(tags);
  ASSERT_EQ(tags.size(), 4u);
  std::vector<std::string> names;
  std::vector<double> visible;
  for (int tag : tags) {
    const std::string v = "View[" + std::to_string(gmsh::view::getIndex(tag)) + "]";
    std::string name;
    double vis = -1;
    gmsh::option::getString(v + ".Name", name);
    gmsh::option::getNumber(v + ".Visible", vis);
    names.push_back(name);
    visible.push_back(vis);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"u", "v", "angle_deg", "frames"}));
  EXPECT_EQ(visible, (std::vector<double>{0, 0, 1, 1}));
  // The frames view: two scalar lines per triangle (SL: 6 coordinates x1 x2 y1 y2 z1 z2,
  // then the two values), each through its triangle's centroid.
  std::vector<std::string> types;
  std::vector<int> counts;
  std::vector<std::vector<double>> data;
  gmsh::view::getListData(tags[3], types, counts, data);
  ASSERT_EQ(types, (std::vector<std::string>{"SL"}));
  ASSERT_EQ(counts, (std::vector<int>{2 * s.mesh.num_facets()}));
  ASSERT_EQ(data[0].size(), 8u * counts[0]);
  for (int l = 0; l < counts[0]; ++l) {
    const double* x = &data[0][8 * l];
    const Vec3 mid(0.5 * (x[0] + x[1]), 0.5 * (x[2] + x[3]), 0.5 * (x[4] + x[5]));
    EXPECT_LT((mid - s.mesh.plane.to3d(s.mesh.centroid(l / 2))).norm(), 1e-7) << l;
    EXPECT_EQ(x[6], l % 2);
    EXPECT_EQ(x[7], l % 2);
  }
}

TEST_F(WritersTest, GmshFieldOpensWithThreeViews) {
  const Scene s(6, 4, 2.0, 1.0, /*tilted=*/true);
  const std::string file = path("field.msh");
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  write_field_msh_2d(file, s.view());  // in a session of its own
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");

  const std::string text = read_text(file);
  EXPECT_EQ(text.rfind("$MeshFormat\n4.1 0", 0), 0u);
  EXPECT_EQ(count(text, "$Nodes"), 1);  // the mesh is written once
  EXPECT_EQ(count(text, "$ElementData"), 3);

  GmshSession session;
  gmsh::open(file);
  EXPECT_TRUE(session.errors().empty());
  std::vector<int> tags;
  gmsh::view::getTags(tags);
  ASSERT_EQ(tags.size(), 3u);
  std::vector<std::size_t> elem_tags, elem_nodes;
  gmsh::model::mesh::getElementsByType(2, elem_tags, elem_nodes);
  EXPECT_EQ(elem_tags.size(), std::size_t(s.mesh.num_facets()));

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
    ASSERT_EQ(data_tags.size(), std::size_t(s.mesh.num_facets()));
    for (std::size_t i = 0; i < data_tags.size(); ++i) {
      const int t = static_cast<int>(data_tags[i]) - 1;
      ASSERT_GE(t, 0);
      ASSERT_LT(t, s.mesh.num_facets());
      if (name == "u" || name == "v") {
        ASSERT_EQ(components, 3);
        const Vec3 expected = name == "u" ? s.u3(t) : s.v3(t);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(data[i][k], expected[k], 1e-14);
      } else {
        ASSERT_EQ(components, 1);
        EXPECT_NEAR(data[i][0], s.angle(t), 1e-12);
      }
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"u", "v", "angle_deg"}));
}

TEST_F(WritersTest, GmshWriterKeepsTheCallersGmshState) {
  const Scene s(3, 2, 2.0, 1.0, /*tilted=*/false);
  GmshSession session;  // the caller's: the writer's session nests in it
  gmsh::model::add("caller_model");
  const int caller_view = gmsh::view::add("caller_view");
  gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
  std::vector<std::string> models_before, models_after;
  gmsh::model::list(models_before);

  write_field_msh_2d(path("a.msh"), s.view());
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

TEST_F(WritersTest, TextFieldHasHeaderAndOneLinePerFacet) {
  const Scene s(5, 3, 2.0, 1.0, /*tilted=*/true);
  const std::string file = path("field.txt");
  write_field_txt_2d(file, s.view());
  std::ifstream in(file);
  std::string line;
  bool header_done = false, columns_named = false;
  int t = 0;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      EXPECT_FALSE(header_done) << "comment after the data";
      columns_named |= line.find("facet ux uy uz vx vy vz angle_deg fixed") != std::string::npos;
      continue;
    }
    header_done = true;
    std::istringstream ls(line);
    int facet, fixed;
    Vec3 u, v;
    double angle;
    ASSERT_TRUE(ls >> facet >> u.x() >> u.y() >> u.z() >> v.x() >> v.y() >> v.z() >> angle >> fixed)
        << line;
    std::string rest;
    EXPECT_FALSE(ls >> rest) << "extra columns: " << line;
    ASSERT_EQ(facet, t);
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(u[k], s.u3(t)[k]);
      EXPECT_DOUBLE_EQ(v[k], s.v3(t)[k]);
    }
    EXPECT_DOUBLE_EQ(angle, s.angle(t));
    EXPECT_EQ(fixed, s.constraints.facets[t].count);
    ++t;
  }
  EXPECT_TRUE(columns_named);
  EXPECT_EQ(t, s.mesh.num_facets());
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

TEST_F(WritersTest, PngShowsTheFieldAndSingularities) {
  const Scene s(40, 20, 2.0, 1.0, /*tilted=*/false);
  const std::string file = path("field.png");
  RenderOptions2D opt;
  opt.long_side_px = 1200;
  render_field_png_2d(file, s.view(), opt);

  const std::string bytes = read_text(file);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

  const SurfacePtr img = read_png(file);
  ASSERT_EQ(cairo_surface_status(img.get()), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(img.get());
  const int h = cairo_image_surface_get_height(img.get());
  EXPECT_EQ(w, 1200);  // the domain is twice as wide as high
  EXPECT_LT(h, w);
  EXPECT_GT(h, w / 2);
  cairo_surface_flush(img.get());
  long non_white = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Pixel p = pixel(img.get(), x, y);
      non_white += p.r < 250 || p.g < 250 || p.b < 250;
    }
  EXPECT_GT(non_white, 0.4 * w * h);

  // The +1/4 singularity sits at the centre of the domain, drawn at the image centre.
  const Pixel centre = pixel(img.get(), w / 2, h / 2);
  EXPECT_GT(centre.r, 180);
  EXPECT_LT(centre.g, 80);
  EXPECT_LT(centre.b, 80);
  // A corner of the image is margin: white.
  const Pixel corner = pixel(img.get(), w - 2, h - 2);
  EXPECT_EQ(corner.r + corner.g + corner.b, 3 * 255);

  // Deterministic.
  const std::string again = path("again.png");
  render_field_png_2d(again, s.view(), opt);
  EXPECT_EQ(read_text(again), bytes);
}

TEST_F(WritersTest, PngOfATallDomainIsTall) {
  const Scene s(4, 10, 1.0, 3.0, /*tilted=*/false);
  const std::string file = path("tall.png");
  RenderOptions2D opt;
  opt.long_side_px = 1000;
  render_field_png_2d(file, s.view(), opt);
  const SurfacePtr img = read_png(file);
  ASSERT_EQ(cairo_surface_status(img.get()), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_height(img.get()), 1000);
  EXPECT_LT(cairo_image_surface_get_width(img.get()), 500);
}

TEST(CrossSubsample, AtMostMaxCrossesSpreadOverTheDomain) {
  const TriMesh2D mesh = grid_mesh(60, 30, 2.0, 1.0);  // 3600 facets
  double spacing = 0;
  const std::vector<int> picked = render_cross_facets_2d(mesh, 200, &spacing);
  EXPECT_LE(picked.size(), 200u);
  EXPECT_GE(picked.size(), 100u);
  EXPECT_GT(spacing, 0);
  EXPECT_TRUE(std::is_sorted(picked.begin(), picked.end()));
  // Every part of the domain has a cross nearby.
  for (double x = 0.05; x < 2; x += 0.1)
    for (double y = 0.05; y < 1; y += 0.1) {
      double best = 1e9;
      for (int t : picked) best = std::min(best, (mesh.centroid(t) - Vec2(x, y)).norm());
      EXPECT_LT(best, 1.5 * spacing) << x << ", " << y;
    }
  EXPECT_EQ(render_cross_facets_2d(mesh, 200), picked);  // deterministic
  EXPECT_TRUE(render_cross_facets_2d(mesh, 0).empty());
}

TEST_F(WritersTest, UnwritablePathThrowsOutputError) {
  const Scene s(2, 2, 1.0, 1.0, /*tilted=*/false);
  const std::string bad = path("missing_dir/out");
  auto expect_output_error = [&](auto write, const std::string& ext) {
    try {
      write(bad + ext, s.view());
      ADD_FAILURE() << "no exception for " << ext;
    } catch (const OutputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(bad + ext + ": cannot write: ", 0), 0u) << e.what();
    }
  };
  expect_output_error([](const std::string& p, const FieldView2D& v) { write_field_vtu_2d(p, v); }, ".vtu");
  expect_output_error([](const std::string& p, const FieldView2D& v) { write_singularities_vtu_2d(p, v); }, ".vtu");
  expect_output_error([](const std::string& p, const FieldView2D& v) { write_frames_vtp_2d(p, v); }, ".vtp");
  expect_output_error(write_frames_pos_2d, ".pos");
  expect_output_error(write_field_msh_2d, ".msh");
  expect_output_error(write_field_txt_2d, ".txt");
  expect_output_error([](const std::string& p, const FieldView2D& v) { render_field_png_2d(p, v); },
                      ".png");
}

}  // namespace
