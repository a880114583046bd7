// CAD input end to end: a STEP file written by the gmsh SDK's OpenCASCADE kernel is
// meshed with the default size (1/40 of the diagonal within an element budget, see
// read_mesh.h) and solved in 3D; --size in
// percent; the mesh used is written beside the field.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gmsh.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/read_mesh.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::TempDir;

namespace {

std::string read_all(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args, const TempDir& dir) {
  const std::string cmd = std::string(SKEWFRAME_CLI) + " " + args + " -q 2> " + dir.file("err.txt");
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A 4 x 2 x 1 box minus a cylinder, written as STEP by OpenCASCADE.
std::string write_step(const TempDir& dir) {
  const std::string path = dir.file("part.step");
  skewframe::GmshSession session;
  gmsh::model::add("step_writer");
  gmsh::model::occ::addBox(0, 0, 0, 4, 2, 1, 1);
  gmsh::model::occ::addCylinder(2, 1, -1, 0, 0, 3, 0.5, 2);
  std::vector<std::pair<int, int>> out;
  std::vector<std::vector<std::pair<int, int>>> map;
  gmsh::model::occ::cut({{3, 1}}, {{3, 2}}, out, map);
  gmsh::model::occ::synchronize();
  gmsh::write(path);
  gmsh::model::remove();
  return path;
}

}  // namespace

TEST(CliCad, StepFileEndToEnd) {
  TempDir dir;
  const std::string step = write_step(dir);
  ASSERT_TRUE(fs::exists(step));
  const std::string out = dir.file("out");
  ASSERT_EQ(run("field " + step + " --size 8% -o " + out, dir), 0) << read_all(dir.file("err.txt"));
  const auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["dim"], 3);
  EXPECT_GT(j["facets"].get<int>(), 200);
  EXPECT_EQ(j["constraints"]["features_from"], "cad");
  // The box's 12 edges and the two circles where the hole meets the top and bottom.
  EXPECT_EQ(j["constraints"]["feature_curves"], 14);
  // The mesh used is written and reads back with the same number of tets.
  ASSERT_TRUE(fs::exists(out + "/mesh.msh"));
  EXPECT_EQ(skewframe::read_mesh(out + "/mesh.msh").tets.size(), j["facets"].get<std::size_t>());
  EXPECT_TRUE(fs::exists(out + "/features.vtu"));
}

TEST(CliCad, CadFilesDefaultToAFortiethOfTheDiagonal) {
  TempDir dir;
  const std::string step = write_step(dir);
  skewframe::ReadOptions ro;
  ro.dim = 3;
  const skewframe::RawMesh m = skewframe::read_mesh(step, ro);
  ASSERT_FALSE(m.tets.empty());
  // Mean edge length of the tets against diag / 40 (diagonal of 4 x 2 x 1).
  double sum = 0;
  int count = 0;
  for (const auto& t : m.tets) {
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) { sum += (m.points[t[a]] - m.points[t[b]]).norm(); ++count; }
    }
  }
  const double target = std::sqrt(21.0) / 40;
  EXPECT_GT(sum / count, 0.6 * target);
  EXPECT_LT(sum / count, 1.4 * target);
}

TEST(CliCad, RelativeSizeIsAFractionOfTheDiagonal) {
  TempDir dir;
  const std::string step = write_step(dir);
  ASSERT_EQ(run("field " + step + " --size 8% -o " + dir.file("coarse"), dir), 0) << read_all(dir.file("err.txt"));
  ASSERT_EQ(run("field " + step + " --size 4% -o " + dir.file("fine"), dir), 0) << read_all(dir.file("err.txt"));
  const int coarse = nlohmann::json::parse(read_all(dir.file("coarse") + "/report.json"))["facets"];
  const int fine = nlohmann::json::parse(read_all(dir.file("fine") + "/report.json"))["facets"];
  EXPECT_GT(fine, 4 * coarse);  // halving the size multiplies the tets by about 8
  EXPECT_EQ(run("field " + step + " --size 0% -o " + dir.file("bad"), dir), 2);
  EXPECT_EQ(run("field " + step + " --size abc -o " + dir.file("bad"), dir), 2);
  EXPECT_FALSE(fs::exists(dir.file("bad")));
}

// The default size rule: 1/40 of the diagonal, refined to two edges on the shortest
// curve, held within the element budget (estimated from the volume or area).
TEST(CliCad, DefaultSizeFollowsTheModelWithinTheBudget) {
  using skewframe::default_cad_size;
  const double tet_budget_lo = std::cbrt(1.0 / (0.2 * skewframe::kCadMaxElements));
  // A 4 x 2 x 1 block: 1/40 of the diagonal, within the budget.
  auto c = default_cad_size(3, 8.0, std::sqrt(21.0), 1.0);
  EXPECT_DOUBLE_EQ(c.size, std::sqrt(21.0) / 40);
  EXPECT_EQ(c.rule, "1/40 of the bounding box diagonal");
  // A short curve refines it...
  c = default_cad_size(3, 8.0, std::sqrt(21.0), 0.2);
  EXPECT_DOUBLE_EQ(c.size, 0.1);
  EXPECT_EQ(c.rule, "half the shortest model curve");
  // ...but never past the budget: a unit cube's size stays at ~60k tets.
  c = default_cad_size(3, 1.0, std::sqrt(3.0), 1e-4);
  EXPECT_NEAR(c.size, tet_budget_lo, 1e-12);
  EXPECT_EQ(c.rule, "the budget of 60000 elements");
  // A small volume in a large box (a thin rod) gets at least the floor of elements.
  c = default_cad_size(3, 0.01, 10.0, 10.0);
  EXPECT_NEAR(0.01 / (0.2 * std::pow(c.size, 3)), skewframe::kCadMinElements, 1e-6);
  EXPECT_EQ(c.rule, "the floor of 5000 elements");
  // Scale invariance: the same model 10 times larger gets a 10 times larger size.
  const auto big = default_cad_size(3, 8000.0, 10 * std::sqrt(21.0), 10.0);
  EXPECT_NEAR(big.size, 10 * std::sqrt(21.0) / 40, 1e-12);
  // 2D uses the area: a square at 1/40 of its diagonal would get ~1,800 triangles, so
  // the floor decides.
  c = default_cad_size(2, 1.0, std::sqrt(2.0), 1.0);
  EXPECT_NEAR(1.0 / (0.45 * c.size * c.size), skewframe::kCadMinElements, 1e-6);
  EXPECT_EQ(c.rule, "the floor of 5000 elements");
}

// A tetrahedron, as STEP: meshed at the default it gets thousands of tets, not a
// handful, and report.json says which size and rule were in effect.
TEST(CliCad, TetrahedronModelGetsAUsableDefaultMesh) {
  TempDir dir;
  const std::string path = dir.file("tet.step");
  {
    skewframe::GmshSession session;
    gmsh::model::add("tet_writer");
    const int p0 = gmsh::model::occ::addPoint(0, 0, 0), p1 = gmsh::model::occ::addPoint(1, 0, 0);
    const int p2 = gmsh::model::occ::addPoint(0.5, 0.8660254, 0), p3 = gmsh::model::occ::addPoint(0.5, 0.2886751, 0.8164966);
    auto line = [](int a, int b) { return gmsh::model::occ::addLine(a, b); };
    const int l01 = line(p0, p1), l12 = line(p1, p2), l20 = line(p2, p0), l03 = line(p0, p3), l13 = line(p1, p3), l23 = line(p2, p3);
    auto face = [](std::vector<int> loop) {
      return gmsh::model::occ::addPlaneSurface({gmsh::model::occ::addCurveLoop(loop)});
    };
    const int f0 = face({l01, l12, l20}), f1 = face({l01, l13, l03}), f2 = face({l12, l23, l13}), f3 = face({l20, l03, l23});
    gmsh::model::occ::addVolume({gmsh::model::occ::addSurfaceLoop({f0, f1, f2, f3})});
    gmsh::model::occ::synchronize();
    gmsh::write(path);
    gmsh::model::remove();
  }
  skewframe::ReadOptions ro;
  ro.dim = 3;
  const skewframe::RawMesh m = skewframe::read_mesh(path, ro);
  EXPECT_GE(static_cast<int>(m.tets.size()), skewframe::kCadMinElements / 2);
  EXPECT_LE(static_cast<int>(m.tets.size()), 2 * skewframe::kCadMaxElements);
  EXPECT_EQ(m.mesh_size_rule, "1/40 of the bounding box diagonal");
  // The report names the size in effect (a short run: the field is not the point here).
  const std::string out = dir.file("out");
  ASSERT_EQ(run("field " + path + " --threads 1 --max-iterations 2 -o " + out, dir), 0) << read_all(dir.file("err.txt"));
  const auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["facets"].get<int>(), static_cast<int>(m.tets.size()));
  EXPECT_DOUBLE_EQ(j["parameters"]["mesh_size"].get<double>(), m.mesh_size);
  EXPECT_EQ(j["parameters"]["mesh_size_rule"], "1/40 of the bounding box diagonal");
}

// Issue 14's "a STEP part's surface, end to end": the boundary surface of the STEP part
// (the box with a through hole) meshed by gmsh at the CAD default size, its CAD curves
// as feature curves, the field on it and a quad mesh: valid (every quad positive against
// the surface), its area within 1%, every sharp corner kept, Poincare-Hopf (chi 0 for the
// genus-1 surface: the corners' terms balanced by the singularities' indices), and its
// irregular vertices exactly the field's singularities and the box corners (measured:
// 5,534 triangles, 236 quads, 8 valence-3 corners, 8 valence-5 vertices, SJ min 0.77).
TEST(CliCad, StepPartSurfaceQuadMeshEndToEnd) {
  TempDir dir;
  const std::string step = write_step(dir);
  const std::string out = dir.file("out");
  ASSERT_EQ(run("quad " + step + " --surface --threads 1 -o " + out, dir), 0) << read_all(dir.file("err.txt"));
  const auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["surface"], true);
  EXPECT_EQ(j["constraints"]["features_from"], "cad");
  EXPECT_EQ(j["euler_characteristic"], 0);
  const double index_sum = j["index_sum"], corners = j["singularity_summary"]["corner_terms"];
  EXPECT_EQ(std::lround(4 * (index_sum + corners)), 0) << index_sum << " + " << corners;
  const auto& q = j["quad"];
  EXPECT_GT(q["quads"].get<int>(), 100);
  EXPECT_EQ(q["extraction"]["non_quad_faces"], 0);
  EXPECT_EQ(q["scaled_jacobian"]["inverted"], 0);
  EXPECT_GT(q["scaled_jacobian"]["min"].get<double>(), 0.05);
  EXPECT_NEAR(q["area"].get<double>(), q["domain_area"].get<double>(), 0.01 * q["domain_area"].get<double>());
  EXPECT_EQ(q["sharp_corners"]["kept"], q["sharp_corners"]["count"]);
  int interior_singularities = 0;
  for (const auto& s : j["singularities"]) interior_singularities += !s["boundary"].get<bool>();
  std::printf("%d triangles, %d quads, %d interior singularities, %d sharp corners, irregular %s, sj min %.3f\n",
              j["facets"].get<int>(), q["quads"].get<int>(), interior_singularities, q["sharp_corners"]["count"].get<int>(),
              q["irregular_vertices"]["interior_by_valence"].dump().c_str(), q["scaled_jacobian"]["min"].get<double>());
  EXPECT_EQ(q["irregular_vertices"]["interior"].get<int>(), interior_singularities + q["sharp_corners"]["count"].get<int>())
      << "on a closed surface the sharp corners are interior vertices (the 8 box corners, of valence 3)";
  for (const char* f : {"quad.obj", "quad.msh", "quad.vtu", "quad.png", "field.txt", "mesh.msh"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
}
