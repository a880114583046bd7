// CAD input end to end: a STEP file written by the gmsh SDK's OpenCASCADE kernel is
// meshed with the default size (1/40 of the diagonal) and solved in 3D; --size in
// percent; the mesh used is written beside the field.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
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
