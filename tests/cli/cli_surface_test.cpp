// Curved surfaces through the command: the boundary surface of a CAD part (`--surface`
// on a .geo the test writes: OpenCASCADE meshed by gmsh, its curves as features) end to
// end, an STL surface, and `skewframe quad` refusing a curved surface clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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

TEST(CliSurface, StlSurfaceAndQuadRefusal) {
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
  // quad on a curved surface: refused as bad usage, one line naming the file.
  const std::string qout = dir.file("quad");
  const CliRun q = run_cli(SKEWFRAME_CLI, "quad " + path + " -o " + qout, dir);
  EXPECT_EQ(q.code, 2) << q.err;
  EXPECT_NE(q.err.find(path + ": the triangles form a curved surface; quad meshing of curved surfaces is not supported yet"),
            std::string::npos)
      << q.err;
  EXPECT_FALSE(fs::exists(qout));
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
