// End-to-end runs of the skewframe command: a .geo input gives every output file,
// well-formed; bad usage and bad input give their exit codes and leave no output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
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

const std::string kSquareGeo = skewframe::test::plate_with_hole_geo(0.2);

}  // namespace

TEST(CliField, GeoInputWritesEveryOutput) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", kSquareGeo);
  const std::string before = read_all(geo);
  const std::string out = dir.file("out");
  const CliRun r = run_cli("field " + geo + " --size 0.1 --history -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("mbo"), std::string::npos);  // progress lines on stderr
  EXPECT_EQ(read_all(geo), before);                  // the input is untouched
  for (const char* f : {"report.json", "field.vtu", "singularities.vtu", "field.msh", "field.txt", "field.png",
                        "frames.vtp", "features.vtu", "result.pvd", "field.msh.opt", "frames.pos", "mesh.msh"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
    EXPECT_GT(fs::file_size(fs::path(out) / f), 100u) << f;
  }
  // ParaView: binary VTK files by default, and a collection naming them.
  EXPECT_NE(read_all(out + "/field.vtu").find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  const std::string pvd = read_all(out + "/result.pvd");
  for (const char* f : {"field.vtu", "frames.vtp", "singularities.vtu", "features.vtu"})
    EXPECT_NE(pvd.find(std::string("file=\"") + f + "\""), std::string::npos) << f;
  const auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["dim"], 2);
  const int facets = j["facets"];
  EXPECT_GT(facets, 100);
  for (const char* k : {"initial", "final", "band2", "band4"}) EXPECT_TRUE(j["energy"].contains(k)) << k;
  EXPECT_LE(j["energy"]["final"].get<double>(), j["energy"]["initial"].get<double>());
  EXPECT_EQ(j["parameters"]["lambda"], 1.5);
  EXPECT_EQ(j["parameters"]["tau"], 0.5);
  EXPECT_EQ(j["parameters"]["boundary_weight"], 10.0);
  EXPECT_FALSE(j["iterations"].empty());
  for (const char* k : {"read", "constraints", "init", "optimize", "analysis", "write", "total"}) {
    EXPECT_TRUE(j["timings_s"].contains(k)) << k;
  }
  for (const char* k : {"min_angle_deg", "mean_angle_deg", "max_angle_deg", "degenerate"}) EXPECT_TRUE(j["frames"].contains(k)) << k;
  EXPECT_EQ(j["constraints"]["max_residual"], 0.0);
  EXPECT_GT(j["constraints"]["fixed_directions"].get<int>(), 0);
  // Singularities: non-zero multiples of 1/4 at interior (or boundary) vertices, summed
  // in the summary; with the corner terms they satisfy Poincare-Hopf.
  double sum = 0;
  for (const auto& s : j["singularities"]) {
    const double q = 4 * s["index"].get<double>();
    EXPECT_EQ(q, std::round(q));
    EXPECT_NE(q, 0.0);
    sum += s["index"].get<double>();
    EXPECT_EQ(s["position"].size(), 3u);
    EXPECT_TRUE(s["boundary"].is_boolean());
  }
  EXPECT_DOUBLE_EQ(sum, j["singularity_summary"]["index_sum"].get<double>());
  EXPECT_DOUBLE_EQ(sum + j["singularity_summary"]["corner_terms"].get<double>(),
                   j["singularity_summary"]["euler_characteristic"].get<double>());
  // field.txt: one non-comment line per facet with 9 columns.
  std::ifstream txt(out + "/field.txt");
  int lines = 0;
  for (std::string line; std::getline(txt, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    int cols = 0;
    for (std::string w; ls >> w;) ++cols;
    EXPECT_EQ(cols, 9);
    ++lines;
  }
  EXPECT_EQ(lines, facets);
  const std::string vtu = read_all(out + "/field.vtu");
  EXPECT_NE(vtu.find("NumberOfCells=\"" + std::to_string(facets) + "\""), std::string::npos);
  EXPECT_EQ(read_all(out + "/field.png").substr(1, 3), "PNG");
  // No staging folder is left behind.
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".skewframe-partial"), std::string::npos);
  }
}

TEST(CliField, VtuAsciiWritesTextVtkFiles) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", kSquareGeo);
  const std::string out = dir.file("out");
  const CliRun r = run_cli("field " + geo + " --vtu-ascii --max-iterations 3 --threads 1 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"field.vtu", "frames.vtp", "singularities.vtu", "features.vtu"}) {
    const std::string text = read_all(out + "/" + f);
    EXPECT_NE(text.find("format=\"ascii\""), std::string::npos) << f;
    EXPECT_EQ(text.find("appended"), std::string::npos) << f;
  }
}

// A quad mesh (an OBJ of 12 x 6 quads over a 2 x 1 rectangle, as modelling tools write
// them) is solved on its triangles, two per quad, and report.json says so. The
// rectangle's field is the constant cross: no singularity, energy 0.
TEST(CliField, QuadMeshesAreSolvedOnTheirTriangles) {
  TempDir dir;
  std::ostringstream obj;
  const int nx = 12, ny = 6;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) obj << "v " << 2.0 * i / nx << " " << 1.0 * j / ny << " 0\n";
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i + 1;
      obj << "f " << a << " " << a + 1 << " " << a + nx + 2 << " " << a + nx + 1 << "\n";
    }
  const std::string mesh = skewframe::test::write_temp_file(dir, "quads.obj", obj.str());
  const std::string out = dir.file("out");
  const CliRun r = run_cli("field " + mesh + " --threads 1 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["facets"].get<int>(), 2 * nx * ny);
  bool told = false;
  for (const auto& w : j["warnings"]) told = told || w.get<std::string>().find("72 faces with more than 3 corners") != std::string::npos;
  EXPECT_TRUE(told) << j["warnings"].dump();
  EXPECT_EQ(j["singularities"].size(), 0u);
  EXPECT_LT(j["energy"]["final"].get<double>(), 1e-20);
}

TEST(CliField, ExitCodesAndNoPartialOutput) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", kSquareGeo);
  const std::string out = dir.file("out");
  struct Case { std::string args; int code; std::string message; };
  for (const Case& c : {Case{"field " + geo + " --lambda -1", 2, "lambda"},
                        Case{"field " + geo + " --tau 0", 2, "tau"},
                        Case{"field " + geo + " --dim 7", 2, "--dim"},
                        Case{"field " + geo + " --c4 other", 2, "--c4"},
                        Case{"field " + geo + " --no-such-option", 2, "no-such-option"},
                        Case{"field " + dir.file("missing.msh"), 3, "missing.msh"},
                        Case{"field " + dir.path().string(), 3, dir.path().string()},
                        Case{"field " + skewframe::test::write_temp_file(dir, "bad.obj", "v 0 0 0\nf 1 2 3\n"), 3, "bad.obj"},
                        Case{"field " + geo + " --constraints " + skewframe::test::write_temp_file(dir, "c.txt", "0 1 2 3\n"), 3, "c.txt"}}) {
    const CliRun r = run_cli(c.args + " -q -o " + out, dir);
    EXPECT_EQ(r.code, c.code) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

TEST(CliField, HelpDocumentsEveryOption) {
  TempDir dir;
  const CliRun h = run_cli("field --help", dir);
  EXPECT_EQ(h.code, 0);
  const CliRun r{h.code, h.out};
  for (const char* opt : {"--lambda", "--tau", "--boundary-weight", "--c4", "--energy", "--weights", "--init",
                          "--seed", "--feature-angle", "--constraints", "--max-iterations", "--tolerance",
                          "--size", "--quiet", "--output", "--solver", "--threads"}) {
    EXPECT_NE(r.err.find(opt), std::string::npos) << opt;
  }
}
