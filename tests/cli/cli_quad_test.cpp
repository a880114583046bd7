// End-to-end runs of `skewframe quad`: a .geo input gives quad.obj / quad.msh / quad.vtu /
// quad.png and the report's quad section; --field reuses a previous run's field; bad usage
// and bad input give their exit codes, one-line errors and no output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::TempDir;

namespace {

using skewframe::test::CliRun;

CliRun run_cli(const std::string& args, const TempDir& dir) { return skewframe::test::run_cli(SKEWFRAME_CLI, args, dir); }

std::string read_all(const std::string& p) { return skewframe::test::read_bytes(p); }

int count_lines_starting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind(prefix, 0) == 0;
  return n;
}

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// A 2 x 1 rectangle: with H = 0.1, a 20 x 10 grid.
const char* kRectGeo = R"(h = 0.05;
Point(1) = {0, 0, 0, h}; Point(2) = {2, 0, 0, h}; Point(3) = {2, 1, 0, h}; Point(4) = {0, 1, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
)";

}  // namespace

TEST(CliQuad, GeoInputWritesEveryOutput) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "rect.geo", kRectGeo);
  const std::string out = dir.file("out");
  const CliRun r = run_cli("quad " + geo + " --edge-length 0.1 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const char* f : {"quad.obj", "quad.msh", "quad.vtu", "quad.png", "report.json", "field.txt", "mesh.msh"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
    EXPECT_GT(fs::file_size(fs::path(out) / f), 0u) << f;
  }
  const auto rep = nlohmann::json::parse(read_all(out + "/report.json"));
  const auto& q = rep.at("quad");
  EXPECT_EQ(q.at("quads").get<int>(), 200);
  EXPECT_EQ(q.at("vertices").get<int>(), 21 * 11);
  EXPECT_EQ(q.at("irregular_vertices").at("interior").get<int>(), 0);
  EXPECT_GT(q.at("scaled_jacobian").at("min").get<double>(), 0.999);
  EXPECT_NEAR(q.at("area").get<double>(), 2.0, 1e-9);
  EXPECT_EQ(q.at("sharp_corners").at("kept").get<int>(), 4);
  EXPECT_NEAR(q.at("mean_edge_length").get<double>(), 0.1, 1e-6);
  // Vertex values within 1e-4 of an integer are snapped onto it (integer_grid_map.cpp),
  // which bends an iso-line by at most 1e-4 of a quad: 0.0024 deg here.
  EXPECT_LT(q.at("angle_deviation_deg").at("max").get<double>(), 1e-2);
  int hist = 0;
  for (const auto& b : q.at("scaled_jacobian").at("histogram")) hist += b.at("count").get<int>();
  EXPECT_EQ(hist, 200);
  EXPECT_GE(q.at("time_s").at("total").get<double>(), 0.0);
  const std::string obj = read_all(out + "/quad.obj");
  EXPECT_EQ(count_lines_starting(obj, "f "), 200);
  EXPECT_EQ(count_lines_starting(obj, "v "), 231);
  const std::string vtu = read_all(out + "/quad.vtu");
  EXPECT_NE(vtu.find("scaled_jacobian"), std::string::npos);
  EXPECT_NE(read_all(out + "/quad.msh").find("$Elements"), std::string::npos);
  EXPECT_EQ(read_all(out + "/quad.png").substr(1, 3), "PNG");
}

TEST(CliQuad, TakesTheSolverOption) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "rect.geo", kRectGeo);
  for (const char* solver : {"lbfgs", "gauss-newton"}) {
    const std::string out = dir.file(std::string("out_") + solver);
    const CliRun r = run_cli("quad " + geo + " --edge-length 0.1 --solver " + solver + " --threads 1 -q -o " + out, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rep = nlohmann::json::parse(read_all(out + "/report.json"));
    EXPECT_EQ(rep.at("parameters").at("solver").get<std::string>(), solver);
    // The settings in effect, as the field command records them.
    EXPECT_DOUBLE_EQ(rep.at("parameters").at("tolerance").get<double>(), 1e-5);
    EXPECT_DOUBLE_EQ(rep.at("parameters").at("momentum").get<double>(), 0.5);
    EXPECT_FALSE(rep.at("parameters").at("warm_start").get<bool>());  // 2D: the CG starts from 0
    EXPECT_EQ(rep.at("parameters").at("max_iterations").get<int>(), 1000);
    EXPECT_EQ(rep.at("quad").at("quads").get<int>(), 200);
  }
  EXPECT_EQ(run_cli("quad " + geo + " --solver nope -q -o " + dir.file("bad"), dir).code, 2);
}

TEST(CliQuad, ReusesTheFieldOfAPreviousRun) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "rect.geo", kRectGeo);
  const std::string field_out = dir.file("field");
  ASSERT_EQ(run_cli("field " + geo + " -q -o " + field_out, dir).code, 0);
  const std::string out = dir.file("quad");
  const CliRun r = run_cli("quad " + field_out + "/mesh.msh --field " + field_out + "/field.txt --edge-length 0.1 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(rep.at("quad").at("quads").get<int>(), 200);
  EXPECT_EQ(rep.at("field_file").get<std::string>(), field_out + "/field.txt");
  EXPECT_FALSE(fs::exists(fs::path(out) / "field.txt"));  // the field was not recomputed
}

TEST(CliQuad, BadUsageAndBadInputGiveOneLineErrorsAndNoOutput) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "rect.geo", kRectGeo);
  const std::string out = dir.file("out");
  struct Case {
    std::string args;
    int code;
  };
  const std::string bad_field = skewframe::test::write_temp_file(dir, "bad.txt", "# header\n0 1 0 0 0 1 0 90 0\n");
  const std::string garbage = skewframe::test::write_temp_file(dir, "garbage.txt", "0 1 zero\n");
  const Case cases[] = {
      {"quad " + geo + " --edge-length -1 -o " + out, 2},
      {"quad " + geo + " --edge-length nan -o " + out, 2},
      {"quad " + geo + " --dim 3 -o " + out, 2},
      {"quad " + geo + " --lambda -1 -o " + out, 2},
      {"quad " + dir.file("missing.msh") + " -o " + out, 3},
      {"quad " + geo + " --field " + dir.file("missing.txt") + " -o " + out, 3},
      {"quad " + geo + " --field " + bad_field + " -o " + out, 3},
      {"quad " + geo + " --field " + garbage + " -o " + out, 3},
  };
  for (const Case& c : cases) {
    const CliRun r = run_cli(c.args + " -q", dir);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("skewframe: "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

// A model meshed far too coarsely for a quad mesh (a triangular prism's surface in 14
// triangles: its triangular faces have no interior vertex for their +1/4 singularity)
// fails with exit 4, one line that says the mesh is the problem, and no output; finer
// (--size) it meshes.
TEST(CliQuad, TooCoarseAMeshIsNamedInTheFailure) {
  // The triangle prism's .geo meshes its surface into 14 triangles. As a .geo it is meshed
  // again at the CAD default size (ReadOptions::min_elements), with a warning, and quad-
  // meshes; the same 14 triangles as a mesh file fail, and the message says to mesh finer.
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "prism.geo", R"(SetFactory("OpenCASCADE");
Point(1) = {-0.5, 0, 0, 1.0}; Point(2) = {0.5, 0, 0, 1.0}; Point(3) = {0, 0.8660254, 0, 1.0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3}; Plane Surface(1) = {1};
Extrude {0, 0, 0.5} { Surface{1}; }
)");
  const CliRun coarse = run_cli("field " + geo + " --surface -o " + dir.file("coarse") + " -q --threads 1", dir);
  ASSERT_EQ(coarse.code, 0) << coarse.err;  // the field command keeps the file's own sizes
  EXPECT_EQ(nlohmann::json::parse(read_all(dir.file("coarse") + "/report.json"))["facets"].get<int>(), 14);
  const std::string out = dir.file("out");
  const CliRun r = run_cli("quad " + dir.file("coarse") + "/mesh.msh -o " + out + " -q --threads 1", dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("the mesh has only 14 triangles"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mesh it finer (--size"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("its map folds"), std::string::npos) << r.err;  // the best map's folds, named
  EXPECT_NE(r.err.find(dir.file("coarse") + "/mesh.msh: no valid quad mesh"), std::string::npos) << r.err;  // and the file
  EXPECT_FALSE(fs::exists(out));
  // With --field the .geo keeps its own sizes: the mesh that field.txt belongs to.
  const CliRun with_field = run_cli("quad " + geo + " --surface --field " + dir.file("coarse") + "/field.txt -o " + out + " -q", dir);
  EXPECT_EQ(with_field.code, 4) << with_field.err;
  EXPECT_NE(with_field.err.find("the mesh has only 14 triangles"), std::string::npos) << with_field.err;
  const CliRun model = run_cli("quad " + geo + " --surface -o " + out + " --threads 1", dir);
  ASSERT_EQ(model.code, 0) << model.err;
  EXPECT_NE(model.err.find("the .geo file's own sizes gave 14 triangles, under 1000; meshed again at"), std::string::npos) << model.err;
  auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_GE(j["facets"].get<int>(), 1000);
  EXPECT_EQ(j["parameters"]["mesh_size_rule"].get<std::string>().rfind("the .geo file's own sizes gave 14 triangles", 0), 0u);
  EXPECT_EQ(j["quad"]["irregular_vertices"]["interior_by_valence"].value("3", 0), 8);  // 6 corners, 2 face centres
  const CliRun fine = run_cli("quad " + geo + " --surface --size 0.05 -o " + out + " -q --threads 1", dir);
  ASSERT_EQ(fine.code, 0) << fine.err;
  j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["parameters"]["mesh_size_rule"], "the size given");
  EXPECT_EQ(j["quad"]["irregular_vertices"]["interior_by_valence"].value("3", 0), 8);
  EXPECT_TRUE(j["warnings"].empty() || j["warnings"][0].get<std::string>().find("own sizes") == std::string::npos);
}
