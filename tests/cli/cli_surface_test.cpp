// Curved surfaces through the command: the boundary surface of a CAD part (`--surface`
// on a .geo the test writes: OpenCASCADE meshed by gmsh, its curves as features) end to
// end, field and quads; an STL surface, field and quads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "support/cli_run.h"
#include "support/surface_meshes.h"
#include "support/test_domains.h"
#include "support/vtk_read.h"

namespace fs = std::filesystem;
using namespace skewframe;
using namespace skewframe::test;

namespace {

// A 2 x 1 x 0.6 block with a round through-hole: a closed surface of genus 1 (chi 0),
// 8 sharp box corners and the hole's circles meeting the faces.
const char* kPartGeo = R"(SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 2, 1, 0.6};
Cylinder(2) = {1, 0.5, -0.5, 0, 0, 1.6, 0.25};
BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }
Mesh.MeshSizeMax = 0.1;
)";

nlohmann::json report_of(const std::string& out) {
  return nlohmann::json::parse(read_bytes(out + "/report.json"));
}

// The vertices and quads of a quad.obj.
void read_quad_obj(const std::string& path, std::vector<Vec3>& v, std::vector<std::array<int, 4>>& q) {
  std::istringstream in(read_bytes(path));
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    ls >> tag;
    if (tag == "v") {
      Vec3 p;
      ls >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "f") {
      std::array<int, 4> f;
      for (int& i : f) { ls >> i; --i; }
      q.push_back(f);
    }
  }
}

}  // namespace

TEST(CliSurface, CadPartSurfaceEndToEnd) {
  TempDir dir;
  const std::string geo = write_temp_file(dir, "part.geo", kPartGeo);
  const std::string out = dir.file("out");
  const CliRun r = run_cli(SKEWFRAME_CLI, "field " + geo + " --surface -o " + out + " -q --threads 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = report_of(out);
  EXPECT_EQ(j["dim"], 2);
  EXPECT_EQ(j["surface"], true);
  EXPECT_EQ(j["parameters"]["surface"], true);
  EXPECT_EQ(j["euler_characteristic"], 0);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["constraints"]["features_from"], "cad");
  EXPECT_GT(j["constraints"]["feature_edges"].get<int>(), 50);
  EXPECT_GE(j["constraints"]["sharp_corners"].get<int>(), 8);
  const double index_sum = j["index_sum"], corners = j["singularity_summary"]["corner_terms"];
  EXPECT_EQ(std::lround(4 * (index_sum + corners)), 0) << index_sum << " + " << corners;  // Poincare-Hopf
  EXPECT_EQ(j["constraints"]["max_residual"], 0.0);
  EXPECT_EQ(j["frames"]["degenerate"], 0);
  for (const char* f : {"field.vtu", "frames.vtp", "singularities.vtu", "features.vtu", "field.png", "field.msh", "field.txt"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  // field.vtu: the frame directions are unit 3D vectors tangent to their triangles.
  const VtkFile vtu = read_vtk(out + "/field.vtu");
  const std::vector<double> pts = vtu("Points"), conn = vtu("connectivity"), u = vtu("u", "CellData"), v = vtu("v", "CellData");
  ASSERT_EQ(u.size(), conn.size());
  ASSERT_GT(u.size(), 3000u);
  double worst = 0;
  for (std::size_t t = 0; 3 * t < conn.size(); ++t) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) p[k] = Vec3(pts[3 * conn[3 * t + k]], pts[3 * conn[3 * t + k] + 1], pts[3 * conn[3 * t + k] + 2]);
    const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
    const Vec3 a(u[3 * t], u[3 * t + 1], u[3 * t + 2]), b(v[3 * t], v[3 * t + 1], v[3 * t + 2]);
    EXPECT_NEAR(a.norm(), 1.0, 1e-9);
    worst = std::max({worst, std::abs(a.dot(n)), std::abs(b.dot(n))});
  }
  EXPECT_LT(worst, 1e-9);
  // features.vtu holds the CAD curves (kind 3) in 3D.
  const std::vector<double> kind = vtu.find("kind") ? vtu("kind") : read_vtk(out + "/features.vtu")("kind");
  int curves = 0;
  for (double k : kind) curves += k == 3;
  EXPECT_EQ(curves, j["constraints"]["feature_edges"].get<int>());
  // The picture is a real PNG.
  const std::string png = read_bytes(out + "/field.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

TEST(CliSurface, SeamOfACadSphereIsNoFeature) {
  // OpenCASCADE's sphere is one surface whose seam (a meridian) is a model curve with the
  // same surface on both sides: it separates nothing, so it must not constrain frames.
  TempDir dir;
  const std::string geo = write_temp_file(dir, "sphere.geo", "SetFactory(\"OpenCASCADE\");\nSphere(1) = {0, 0, 0, 1};\nMesh.MeshSizeMax = 0.2;\n");
  const std::string out = dir.file("out");
  const CliRun r = run_cli(SKEWFRAME_CLI, "field " + geo + " --surface -o " + out + " -q --threads 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = report_of(out);
  EXPECT_EQ(j["constraints"]["features_from"], "cad");
  EXPECT_EQ(j["constraints"]["feature_edges"], 0);
  EXPECT_EQ(j["constraints"]["sharp_corners"], 0);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_NEAR(j["index_sum"].get<double>(), 2.0, 1e-9);  // Poincare-Hopf, no corner terms
}

TEST(CliSurface, SurfaceOfAModelWithVolumesIsTheVolumesBoundary) {
  // A surface that bounds no volume (here a square lying on the box's bottom face, as
  // the unsewn face copies and construction surfaces of some STEP files) is not part of
  // the part's surface: without removing it, its triangles duplicated the box's nodes.
  TempDir dir;
  const std::string geo = write_temp_file(
      dir, "box.geo",
      "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\nRectangle(100) = {0, 0, 0, 1, 1};\n"
      "Rectangle(101) = {3, 0, 0, 1, 1};\nMesh.MeshSizeMax = 0.25;\n");
  const std::string out = dir.file("out");
  const CliRun r = run_cli(SKEWFRAME_CLI, "field " + geo + " --surface -o " + out + " -q --threads 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = report_of(out);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["components"], 1);  // the far square is gone too
  EXPECT_EQ(j["constraints"]["sharp_corners"], 8);
  EXPECT_EQ(j["constraints"]["feature_edges"].get<int>() % 12, 0);  // the box's 12 edges, each split alike
  // The same file in 3D still meshes the box.
  const CliRun r3 = run_cli(SKEWFRAME_CLI, "field " + geo + " --max-iterations 2 -o " + dir.file("out3") + " -q --threads 1", dir);
  ASSERT_EQ(r3.code, 0) << r3.err;
  EXPECT_EQ(report_of(dir.file("out3"))["dim"], 3);
}

TEST(CliSurface, StlSurfaceFieldAndQuads) {
  TempDir dir;
  // The torus as ASCII STL.
  const RawMesh t = torus(2.0, 0.7, 30, 10);
  const std::string stl = ascii_stl(t);
  const std::string path = write_temp_file(dir, "torus.stl", stl);
  const std::string out = dir.file("out");
  const CliRun r = run_cli(SKEWFRAME_CLI, "field " + path + " -o " + out + " -q --threads 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = report_of(out);
  EXPECT_EQ(j["surface"], true);
  EXPECT_EQ(j["facets"], 600);
  EXPECT_EQ(j["vertices"], 300);  // welded
  EXPECT_EQ(j["euler_characteristic"], 0);
  EXPECT_EQ(j["index_sum"], 0.0);
  // quad on the STL torus: a regular grid (no singularity, no irregular vertex).
  const std::string qout = dir.file("quad");
  const CliRun q = run_cli(SKEWFRAME_CLI, "quad " + path + " --edge-length 0.3 -o " + qout + " -q --threads 1", dir);
  ASSERT_EQ(q.code, 0) << q.err;
  const nlohmann::json qj = report_of(qout);
  EXPECT_EQ(qj["quad"]["surface"], true);
  EXPECT_EQ(qj["quad"]["irregular_vertices"]["interior"], 0);
  EXPECT_EQ(qj["quad"]["scaled_jacobian"]["inverted"], 0);
  // A non-manifold STL: exit 3, one line naming the file.
  const std::string fin = write_temp_file(dir, "fin.stl",
      "solid f\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 -1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 0 1\nendloop\nendfacet\n"
      "endsolid f\n");
  const CliRun bad = run_cli(SKEWFRAME_CLI, "field " + fin + " -o " + dir.file("bad"), dir);
  EXPECT_EQ(bad.code, 3);
  EXPECT_EQ(bad.err.rfind("skewframe: " + fin + ": non-manifold edge", 0), 0u) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

TEST(CliSurface, CadPartSurfaceQuadMesh) {
  TempDir dir;
  const std::string geo = write_temp_file(dir, "part.geo", kPartGeo);
  // Several quad sizes: the field's singularities next to the hole's rims (feature
  // curves) are moved off them before rounding, as next to a boundary; without that the
  // map collapsed on the hole's wall at H 0.15 and 0.2 (exit 4).
  for (const char* H : {"0.2", "0.15", "0.12"}) {
    SCOPED_TRACE(std::string("H ") + H);
    const std::string out = dir.file(std::string("quad") + H);
    const CliRun r = run_cli(SKEWFRAME_CLI, "quad " + geo + " --surface --edge-length " + H + " -o " + out + " -q --threads 1", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = report_of(out);
    const nlohmann::json& q = j["quad"];
    EXPECT_EQ(q["surface"], true);
    EXPECT_EQ(j["parameters"]["surface"], true);
    EXPECT_EQ(q["extraction"]["non_quad_faces"], 0);
    EXPECT_EQ(q["scaled_jacobian"]["inverted"], 0);
    EXPECT_GT(q["scaled_jacobian"]["min"].get<double>(), 0.05);
    EXPECT_EQ(q["boundary_vertices"], 0);  // a closed surface
    EXPECT_NEAR(q["area"].get<double>(), q["domain_area"].get<double>(), 0.01 * q["domain_area"].get<double>());
    EXPECT_EQ(q["sharp_corners"]["kept"], q["sharp_corners"]["count"]);
    // Poincare-Hopf on the quad mesh: sum over vertices of (4 - valence) = 4 chi = 0 here,
    // and every irregular vertex is the field's: the box corners (valence 3) and the
    // field's singularities (one each, -1/4: valence 5).
    const int sing = j["singularity_summary"]["count"];
    const int v3 = q["irregular_vertices"]["interior_by_valence"].value("3", 0);
    const int v5 = q["irregular_vertices"]["interior_by_valence"].value("5", 0);
    EXPECT_EQ(v3, 8);
    EXPECT_EQ(v5, sing);
    EXPECT_EQ(q["irregular_vertices"]["interior"].get<int>(), v3 + v5);
    for (const char* f : {"quad.obj", "quad.msh", "quad.vtu", "quad.png", "report.json", "field.txt", "mesh.msh"})
      EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    // quad.obj: a closed, consistently oriented quad mesh (every edge in two quads, once in
    // each direction) whose quads face outward (the block's centre is inside; no quad of
    // the hole's wall faces away from the hole's axis).
    std::vector<Vec3> v;
    std::vector<std::array<int, 4>> quads;
    read_quad_obj(out + "/quad.obj", v, quads);
    ASSERT_EQ(static_cast<int>(quads.size()), q["quads"].get<int>());
    std::set<std::pair<int, int>> directed;
    int outward = 0;
    for (const auto& f : quads) {
      for (int i = 0; i < 4; ++i) EXPECT_TRUE(directed.insert({f[i], f[(i + 1) % 4]}).second);
      const Vec3 c = 0.25 * (v[f[0]] + v[f[1]] + v[f[2]] + v[f[3]]);
      const Vec3 n = (v[f[2]] - v[f[0]]).cross(v[f[3]] - v[f[1]]);
      const Vec3 axis_off(c.x() - 1, c.y() - 0.5, 0);
      const bool on_wall = std::abs(axis_off.norm() - 0.25) < 0.02 && c.z() > 0.01 && c.z() < 0.59;
      outward += on_wall ? n.dot(axis_off) < 0 : n.dot(c - Vec3(1, 0.5, 0.3)) > 0;
    }
    for (const auto& [a, b] : directed) EXPECT_TRUE(directed.count({b, a})) << a << " " << b;
    EXPECT_EQ(outward, static_cast<int>(quads.size()));
    const std::string png = read_bytes(out + "/quad.png");
    ASSERT_GT(png.size(), 1000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
}

// The same part at H 0.29: no size gives a clean map (quad_map_is_clean): each folds its
// map somewhere or has irregular vertices that are no cone; the one used, 0.2465, folds
// one triangle and has two irregular vertices that are no cone. (Which sizes are clean
// moves with the last bits of the field: at H 0.3 the first size was clean once the
// optimizer ran in breadth-first facet order; at H 0.28, used here before, once the
// tangent bases were transported along a spanning tree.) So the mesh is valid but has
// irregular vertices beyond the 8 corners and the singularities. The command says so on stderr and in
// report.json (the Python module's report takes its warnings from the same
// quad_mesh_warnings; test_quad_warns_as_the_command_does checks that path).
TEST(CliSurface, QuadMeshWithoutACleanMapIsWarnedAbout) {
  TempDir dir;
  const std::string geo = write_temp_file(dir, "part.geo", kPartGeo);
  const std::string out = dir.file("quad");
  const CliRun r = run_cli(SKEWFRAME_CLI, "quad " + geo + " --surface --edge-length 0.29 -o " + out + " --threads 1", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = report_of(out);
  const nlohmann::json& p = j["quad"]["parametrization"];
  ASSERT_FALSE(p["clean"].get<bool>()) << "the map is clean: nothing to warn about";
  // Not clean: a fold, an unrounded translation or an irregular vertex that is no cone.
  EXPECT_GT(p["flipped_triangles"].get<int>() + p["unrounded_variables"].get<int>() +
                p["spurious_irregular_vertices"].get<int>(), 0);
  EXPECT_EQ(p["spurious_irregular_vertices"].get<int>(),
            std::abs(j["quad"]["irregular_vertices"]["interior"].get<int>() +
                     j["quad"]["irregular_vertices"]["boundary"].get<int>() - p["cones"].get<int>()));
  EXPECT_NE(r.err.find("warning: no size tried gave a clean map"), std::string::npos) << r.err;
  bool in_report = false;
  for (const auto& w : j["warnings"]) in_report |= w.get<std::string>().find("no size tried gave a clean map") != std::string::npos;
  EXPECT_TRUE(in_report) << j["warnings"].dump();
  const int irregular = j["quad"]["irregular_vertices"]["interior"];
  EXPECT_GT(irregular, 8 + j["singularity_summary"]["count"].get<int>());  // what the warning is about
}

// gmsh's OpenCASCADE torus (unstructured, radii 2 and 0.7, moved off the axes) end to
// end: no singularity and a quad mesh with no irregular vertex, at two quad sizes; at
// H 0.25 the flat quads keep the area within 1% (at H 0.5 they lose about 3% of a tube
// of radius 0.7 to their chords).
TEST(CliSurface, GmshTorusQuadMeshIsARegularGrid) {
  TempDir dir;
  const std::string geo = write_temp_file(dir, "torus.geo",
                                          "SetFactory(\"OpenCASCADE\");\nTorus(1) = {0.3, -0.2, 0.1, 2, 0.7};\n"
                                          "Rotate {{1, 2, 3}, {0, 0, 0}, 0.7} { Volume{1}; }\nMesh.MeshSizeMax = 0.12;\n");
  for (const char* H : {"0.25", "0.5"}) {
    SCOPED_TRACE(std::string("H ") + H);
    const std::string out = dir.file(std::string("quad") + H);
    const CliRun r = run_cli(SKEWFRAME_CLI, "quad " + geo + " --surface --edge-length " + H + " -o " + out + " -q --threads 1", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = report_of(out);
    EXPECT_EQ(j["euler_characteristic"], 0);
    EXPECT_EQ(j["singularity_summary"]["count"], 0);
    EXPECT_EQ(j["quad"]["irregular_vertices"]["interior"], 0);
    EXPECT_EQ(j["quad"]["scaled_jacobian"]["inverted"], 0);
    EXPECT_GT(j["quad"]["scaled_jacobian"]["min"].get<double>(), 0.9);
    if (std::string(H) == "0.25") {
      EXPECT_NEAR(j["quad"]["area"].get<double>(), j["quad"]["domain_area"].get<double>(),
                  0.01 * j["quad"]["domain_area"].get<double>());
    }
  }
}
