// Interrupts of a running skewframe process by a real signal: SIGINT or SIGTERM while
// gmsh meshes the input, while the optimizer runs or while the results are written
// leaves no output folder and no staging folder and exits 130 (SIGINT) / 143 (SIGTERM);
// with --save-on-interrupt, SIGINT while optimizing writes a complete result marked
// "interrupted": true. The phase is found by polling the progress lines on stderr.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::Background;
using skewframe::test::TempDir;

namespace {

// The demo plate meshed at size h (h = 0.05: about 53k triangles, a run of a minute or
// more; h = 0.025: about 210k triangles).
std::string plate(const TempDir& dir, double h, const std::string& name) {
  return skewframe::test::write_temp_file(dir, name, skewframe::test::cad_plate_geo(h));
}

// Starts `field args -o OUT`, waits for `phase` on stderr, sends `sig`, and checks the
// exit code and that nothing is left.
void interrupt_at(const std::vector<std::string>& args, const std::string& phase, int sig, const std::string& what,
                  const std::string& also_in_stderr = "") {
  TempDir dir;
  std::vector<std::string> a = args;
  for (auto& s : a) if (s == "@DIR") s = dir.path().string();
  const std::string out = dir.file("result");
  a.insert(a.end(), {"-o", out});
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, a, dir.file("err.txt"));
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, phase, 300)) << what << ": never reached '" << phase << "':\n" << b.err();
  ASSERT_EQ(::kill(b.pid, sig), 0);
  if (!also_in_stderr.empty()) EXPECT_NE(b.err().find(also_in_stderr), std::string::npos) << what << ":\n" << b.err();
  const int code = skewframe::test::wait_exit(b, 120);
  EXPECT_EQ(code, 128 + sig) << what << ":\n" << b.err();
  EXPECT_FALSE(fs::exists(out)) << what << ": output folder left";
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty()) << what << ": staging folder left";
  EXPECT_NE(b.err().find(sig == SIGINT ? "interrupted (SIGINT): no result written" : "terminated (SIGTERM): no result written"),
            std::string::npos)
      << what << ":\n" << b.err();
}

}  // namespace

TEST(CliInterrupt, WhileGmshMeshesTheInput) {
  TempDir dir;
  // About 2M triangles: gmsh takes many seconds, the signal comes while it meshes.
  const std::string geo = plate(dir, 0.006, "fine.geo");
  interrupt_at({"field", geo}, "meshing the model", SIGINT, "SIGINT while reading");
  interrupt_at({"field", geo}, "meshing the model", SIGTERM, "SIGTERM while reading");
}

TEST(CliInterrupt, WhileGmshReadsABigMsh) {
  // A 600 x 600 grid as MSH 2.2 (720k triangles, about 35 MB): the signal comes once the
  // private copy gmsh reads exists; it goes too.
  TempDir dir;
  const std::string msh = dir.file("grid.msh");
  {
    std::ofstream f(msh);
    const int n = 600;
    f << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << (n + 1) * (n + 1) << "\n";
    for (int j = 0, id = 1; j <= n; ++j)
      for (int i = 0; i <= n; ++i) f << id++ << " " << i << " " << j << " 0\n";
    f << "$EndNodes\n$Elements\n" << 2 * n * n << "\n";
    int id = 1;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 1, d = c + 1;
        f << id++ << " 2 2 0 1 " << a << " " << b << " " << d << "\n" << id++ << " 2 2 0 1 " << a << " " << d << " " << c << "\n";
      }
    f << "$EndElements\n";
  }
  const std::string tmp = dir.file("tmp");
  fs::create_directories(tmp);
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  ::setenv("TMPDIR", tmp.c_str(), 1);
  const std::string out = dir.file("result");
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, {"field", msh, "-o", out}, dir.file("err.txt"));
  if (old) ::setenv("TMPDIR", saved.c_str(), 1); else ::unsetenv("TMPDIR");
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, "reading", 60)) << b.err();
  bool copy = false;
  for (int k = 0; k < 3000 && !copy; ++k) {
    for (const auto& e : fs::directory_iterator(tmp)) copy = copy || e.path().extension() == ".msh";
    if (!copy) ::usleep(5000);
  }
  EXPECT_TRUE(copy) << "no private copy seen:\n" << b.err();
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  EXPECT_EQ(skewframe::test::wait_exit(b, 120), 130) << b.err();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty());
  EXPECT_TRUE(fs::is_empty(tmp)) << "temporary files left in TMPDIR";
  EXPECT_EQ(b.err().find("triangles, "), std::string::npos) << "the read had finished:\n" << b.err();
}

TEST(CliInterrupt, WhileOptimizing) {
  TempDir dir;
  const std::string geo = plate(dir, 0.05, "plate.geo");
  interrupt_at({"field", geo, "--threads", "1"}, "mbo    3", SIGINT, "SIGINT while optimizing");
  interrupt_at({"field", geo, "--threads", "1", "--solver", "gauss-newton"}, "mbo    2", SIGTERM, "SIGTERM while optimizing");
}

TEST(CliInterrupt, WhileWritingTheResults) {
  TempDir dir;
  // About 210k triangles and one MBO iteration: writing takes seconds.
  const std::string geo = plate(dir, 0.025, "big.geo");
  interrupt_at({"field", geo, "--max-iterations", "1"}, "writing the results", SIGINT, "SIGINT while writing",
               "triangles, over 200,000: each iteration takes long");  // the warning
}

TEST(CliInterrupt, QuadWhileOptimizing) {
  TempDir dir;
  const std::string geo = plate(dir, 0.05, "plate.geo");
  interrupt_at({"quad", geo, "--threads", "1"}, "mbo    3", SIGINT, "quad: SIGINT while optimizing");
}

TEST(CliInterrupt, SaveOnInterruptWritesTheBestFieldSoFar) {
  TempDir dir;
  const std::string geo = plate(dir, 0.05, "plate.geo");
  const std::string out = dir.file("saved");
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, {"field", geo, "--threads", "1", "--save-on-interrupt", "-o", out},
                                                  dir.file("err.txt"));
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, "mbo    5", 300)) << b.err();
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  EXPECT_EQ(skewframe::test::wait_exit(b, 300), 130) << b.err();
  EXPECT_NE(b.err().find("writing the best field so far"), std::string::npos) << b.err();
  for (const char* f : {"report.json", "field.vtu", "singularities.vtu", "features.vtu", "field.msh", "mesh.msh", "field.txt", "field.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty());
  const auto j = nlohmann::json::parse(skewframe::test::read_bytes(out + "/report.json"));
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["stop_reason"], "interrupted");
  EXPECT_LE(j["energy"]["final"].get<double>(), j["energy"]["initial"].get<double>());
  bool warned = false;
  for (const auto& w : j["warnings"]) warned = warned || w.get<std::string>().find("interrupted") != std::string::npos;
  EXPECT_TRUE(warned) << j["warnings"];
}

TEST(CliInterrupt, SaveOnInterruptSecondSignalAborts) {
  TempDir dir;
  // Big enough that the analysis and the writing after the first signal take seconds.
  const std::string geo = plate(dir, 0.025, "big.geo");
  const std::string out = dir.file("saved");
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, {"field", geo, "--save-on-interrupt", "-o", out}, dir.file("err.txt"));
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, "mbo    1", 300)) << b.err();
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, "writing the results", 300)) << b.err();
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  EXPECT_EQ(skewframe::test::wait_exit(b, 120), 130) << b.err();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty());
}

TEST(CliInterrupt, ReplacedFolderSurvivesAnInterrupt) {
  // An earlier result in OUTDIR stays as it was when the new run is interrupted.
  TempDir dir;
  const std::string out = dir.file("result");
  fs::create_directories(out);
  { std::ofstream(out + "/report.json") << "{}\n"; }
  const std::string geo = plate(dir, 0.05, "plate.geo");
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, {"field", geo, "--threads", "1", "-o", out}, dir.file("err.txt"));
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, "mbo    2", 300)) << b.err();
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  EXPECT_EQ(skewframe::test::wait_exit(b, 120), 130);
  EXPECT_EQ(skewframe::test::read_bytes(out + "/report.json"), "{}\n");
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty());
}

TEST(CliInterrupt, BatchStopsItsModels) {
  // SIGINT to the batch process while a model runs: the model's process is stopped, its
  // staging folder removed, no summary written, exit 130.
  TempDir dir;
  const fs::path models = dir.path() / "models";
  fs::create_directories(models);
  skewframe::test::write_temp_file(dir, "models/plate.geo", skewframe::test::cad_plate_geo(0.05));
  const std::string out = dir.file("out");
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, {"batch", models.string(), "-o", out, "--threads", "1"}, dir.file("err.txt"));
  bool staging = false;
  for (int k = 0; k < 6000 && !staging; ++k) {
    staging = fs::exists(out) && !skewframe::test::staging_left(out).empty();
    if (!staging) ::usleep(10000);
  }
  ASSERT_TRUE(staging) << "the model never started:\n" << b.err();
  ::usleep(500000);  // into the meshing or the optimization
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  EXPECT_EQ(skewframe::test::wait_exit(b, 120), 130) << b.err();
  EXPECT_TRUE(skewframe::test::staging_left(out).empty()) << b.err();
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.csv"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "plate_geo"));
}

TEST(CliInterrupt, QuadSaveOnInterruptMeshesTheBestFieldSoFar) {
  TempDir dir;
  const std::string geo = plate(dir, 0.05, "plate.geo");
  const std::string out = dir.file("saved");
  const Background b = skewframe::test::spawn_cli(SKEWFRAME_CLI, {"quad", geo, "--threads", "1", "--save-on-interrupt", "-o", out},
                                                  dir.file("err.txt"));
  ASSERT_TRUE(skewframe::test::wait_for_stderr(b, "mbo   20", 300)) << b.err();
  ASSERT_EQ(::kill(b.pid, SIGINT), 0);
  const int code = skewframe::test::wait_exit(b, 300);
  // The quad mesh of a field stopped early may be invalid (exit 4, nothing written);
  // otherwise it is written whole and marked.
  if (code == 4) {
    EXPECT_FALSE(fs::exists(out)) << b.err();
  } else {
    ASSERT_EQ(code, 130) << b.err();
    for (const char* f : {"report.json", "quad.obj", "quad.msh", "quad.vtu", "quad.png", "field.txt", "mesh.msh"})
      EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
    const auto j = nlohmann::json::parse(skewframe::test::read_bytes(out + "/report.json"));
    EXPECT_EQ(j["interrupted"], true);
    EXPECT_EQ(j["stop_reason"], "interrupted");
  }
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty());
}
