// The output folder of a run: checked before any work (an unwritable place fails in
// under a second with exit 3), replaced whole (no file of an earlier run remains), a
// non-empty folder that is not a skewframe result refused unless --force, a folder
// holding the input always refused. And what a run reports about itself: report.json
// `version`, `command`, `started_at`, `warnings`, `interrupted`, the iteration history
// only with --history; the element count and estimate, named stages, warnings on
// stderr; a live progress line on a terminal; nothing with --quiet.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::CliRun;
using skewframe::test::TempDir;

namespace {

CliRun run_cli(const std::string& args, const TempDir& dir) { return skewframe::test::run_cli(SKEWFRAME_CLI, args, dir); }

// A 2D square with a hole (about 1.3k triangles at h = 0.1).
std::string square_geo(double h) { return skewframe::test::plate_with_hole_geo(h); }

nlohmann::json report(const std::string& out) { return nlohmann::json::parse(skewframe::test::read_bytes(out + "/report.json")); }

bool has_warning(const nlohmann::json& j, const std::string& text) {
  for (const auto& w : j["warnings"])
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(CliOutputFolder, UnwritablePlaceFailsAtOnce) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", square_geo(0.02));  // a run of many seconds
  const std::string file = skewframe::test::write_temp_file(dir, "a_file", "x");
  for (const std::string& out : {std::string("/proc/x"), file, file + "/sub"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const CliRun r = run_cli("field " + geo + " -o " + out, dir);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 3) << out << ": " << r.err;
    EXPECT_LT(s, 1.0) << out;
    EXPECT_EQ(r.err.rfind("skewframe: " + out + ": cannot write", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(skewframe::test::read_bytes(file), "x");
}

TEST(CliOutputFolder, ReplacedWholeAndForeignFoldersRefused) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", square_geo(0.1));
  const std::string out = dir.file("out");
  // A result folder of an earlier run (report.json) with a stale file: replaced whole.
  fs::create_directories(out);
  { std::ofstream(out + "/report.json") << "{}\n"; }
  { std::ofstream(out + "/singular_edges.vtu") << "old 3D run\n"; }
  CliRun r = run_cli("field " + geo + " -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + "/singular_edges.vtu"));
  EXPECT_TRUE(fs::exists(out + "/field.png"));
  EXPECT_TRUE(skewframe::test::staging_left(dir.path().string()).empty());
  // quad into a field run's folder: the old field.png goes.
  r = run_cli("quad " + geo + " -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + "/field.png"));
  EXPECT_TRUE(fs::exists(out + "/quad.png"));

  // A non-empty folder without report.json: refused (exit 3, untouched), or replaced with --force.
  const std::string mine = dir.file("mine");
  fs::create_directories(mine);
  { std::ofstream(mine + "/notes.txt") << "keep me\n"; }
  r = run_cli("field " + geo + " -q -o " + mine, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(skewframe::test::read_bytes(mine + "/notes.txt"), "keep me\n");
  EXPECT_FALSE(fs::exists(mine + "/report.json"));
  r = run_cli("field " + geo + " -q --force -o " + mine, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(mine + "/notes.txt"));
  EXPECT_TRUE(fs::exists(mine + "/report.json"));
  // An empty folder is fine without --force.
  fs::create_directories(dir.file("empty"));
  EXPECT_EQ(run_cli("field " + geo + " -q -o " + dir.file("empty"), dir).code, 0);

  // A folder holding the input, or the current folder: refused even with --force.
  const std::string src = dir.file("src");
  fs::create_directories(src);
  { std::ofstream(src + "/report.json") << "{}\n"; }
  fs::copy_file(geo, src + "/part.geo");
  r = run_cli("field " + src + "/part.geo --force -q -o " + src, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("holds the input"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(src + "/part.geo"));
  r = run_cli("field " + geo + " --force -q -o .", dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("current folder"), std::string::npos) << r.err;
}

TEST(CliReport, TraceableAndHistoryOnlyOnRequest) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", square_geo(0.1));
  const std::string out = dir.file("out"), hist = dir.file("hist");
  ASSERT_EQ(run_cli("field " + geo + " --seed 3 -q -o " + out, dir).code, 0);
  const auto j = report(out);
  const CliRun v = run_cli("--version", dir);
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out, "skewframe " + j["version"].get<std::string>() + "\n");
  EXPECT_TRUE(std::regex_match(j["version"].get<std::string>(), std::regex(R"(\d+\.\d+\.\d+)"))) << j["version"];
  const std::vector<std::string> cmd = {SKEWFRAME_CLI, "field", geo, "--seed", "3", "-q", "-o", out};
  EXPECT_EQ(j["command"].get<std::vector<std::string>>(), cmd);
  EXPECT_TRUE(std::regex_match(j["started_at"].get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << j["started_at"];
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_EQ(j["interrupted"], false);
  EXPECT_FALSE(j.contains("iterations"));
  EXPECT_GT(j["mbo"]["iterations"].get<int>(), 0);
  ASSERT_EQ(run_cli("field " + geo + " --seed 3 --history -q -o " + hist, dir).code, 0);
  EXPECT_EQ(report(hist)["iterations"].size(), j["mbo"]["iterations"].get<std::size_t>());
  EXPECT_LT(fs::file_size(out + "/report.json"), fs::file_size(hist + "/report.json"));
}

TEST(CliReport, SizeStagesAndWarnings) {
  TempDir dir;
  // A coarse square (under 1,000 triangles), an iteration cap, a user constraint on a
  // boundary triangle: three warnings, on stderr and in report.json.
  const std::string geo = skewframe::test::write_temp_file(dir, "coarse.geo", square_geo(0.2));
  std::string lines;
  for (int t = 0; t < 100; ++t) lines += std::to_string(t) + " 45\n";  // boundary triangles among them
  const std::string c = skewframe::test::write_temp_file(dir, "c.txt", lines);
  const std::string out = dir.file("out");
  CliRun r = run_cli("field " + geo + " --max-iterations 3 --constraints " + c + " -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(coarse\.geo: \d+ triangles, \d+ vertices; optimizing, estimated )"))) << r.err;
  EXPECT_NE(r.err.find("mbo    1  explore"), std::string::npos) << r.err;
  auto j = report(out);
  for (const char* w : {"only ", "iteration cap", "user constraint"}) {
    EXPECT_TRUE(has_warning(j, w)) << w << ": " << j["warnings"];
    EXPECT_TRUE(std::regex_search(r.err, std::regex(std::string("(^|\n)skewframe: warning: [^\n]*") + w))) << w << ":\n" << r.err;
  }
  // A full 2D run names explore, settle and descend.
  r = run_cli("field " + geo + " -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* s : {"  explore  ", "  settle  ", "  descend  "}) EXPECT_NE(r.err.find(s), std::string::npos) << s << ":\n" << r.err;
  EXPECT_FALSE(has_warning(report(out), "iteration cap"));
  // --quiet: nothing at all.
  r = run_cli("field " + geo + " --max-iterations 3 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(has_warning(report(out), "iteration cap"));
  // quad names its extraction step.
  r = run_cli("quad " + geo + " -o " + dir.file("quad"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("quad extraction"), std::string::npos) << r.err;
  EXPECT_TRUE(report(dir.file("quad")).contains("warnings"));
}

TEST(CliReport, ContinuationStagesIn3D) {
  TempDir dir;
  // A coarse cylinder: a few hundred tets (a warning).
  const std::string geo = skewframe::test::write_temp_file(dir, "cyl.geo", "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};\nMesh.MeshSizeMax = 0.25;\n");
  const CliRun r = run_cli("field " + geo + " --max-iterations 30 -o " + dir.file("out"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("tetrahedra"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("continuation 1/2, explore"), std::string::npos) << r.err;
  // The final stages named as they ran (report.json says which).
  const auto j = report(dir.file("out"));
  const bool continued = j["continuation"]["final_stage_from_continuation_run"].get<bool>();
  const bool direct = j["continuation"]["final_stage_from_initial_field_run"].get<bool>();
  EXPECT_TRUE(continued || direct);
  EXPECT_EQ(r.err.find("continuation 2/2, ") != std::string::npos, continued) << r.err;
  EXPECT_EQ(r.err.find("final stage from the initial field, ") != std::string::npos, direct) << r.err;
  // A final stage from the continuation is kept unless the other also ran.
  if (!direct) EXPECT_TRUE(j["continuation"]["accepted"].get<bool>());
  if (!continued) EXPECT_FALSE(j["continuation"]["accepted"].get<bool>());
  EXPECT_TRUE(has_warning(j, "only "));
}

TEST(CliReport, LiveProgressLineOnATerminal) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "part.geo", square_geo(0.1));
  const std::string out = dir.file("out");
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(SKEWFRAME_CLI, SKEWFRAME_CLI, "field", geo.c_str(), "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string tty;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;
    tty.append(buf, static_cast<std::size_t>(n));
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ::close(master);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << tty;
  // Rewritten in place: carriage return + erase line, stage, iteration, energy, ETA.
  EXPECT_TRUE(std::regex_search(tty, std::regex(R"(\r\x1b\[K\[explore\] iteration \d+  E_s [0-9.e+]+  [0-9.]+ s  ETA)"))) << tty;
  EXPECT_EQ(tty.find("mbo    1  explore"), std::string::npos);  // not the plain lines of a pipe
}

TEST(CliReport, DegenerateFramesWarned) {
  TempDir dir;
  // Random directions, not optimized: many frames nearly flat.
  const std::string geo = skewframe::test::write_temp_file(dir, "cyl.geo", "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 0, 0, 1, 0.5};\nMesh.MeshSizeMax = 0.25;\n");
  const CliRun r = run_cli("field " + geo + " --init random --max-iterations 0 -o " + dir.file("out"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = report(dir.file("out"));
  ASSERT_GT(j["frames"]["degenerate"].get<int>(), 0);
  EXPECT_TRUE(has_warning(j, std::to_string(j["frames"]["degenerate"].get<int>()) + " degenerate frames")) << j["warnings"];
  EXPECT_NE(r.err.find("degenerate frames"), std::string::npos) << r.err;
  const std::string sq = skewframe::test::write_temp_file(dir, "sq.geo", square_geo(0.1));
  ASSERT_EQ(run_cli("field " + sq + " --init random --max-iterations 0 -q -o " + dir.file("out2"), dir).code, 0);
  const auto j2 = report(dir.file("out2"));
  if (j2["frames"]["degenerate"].get<int>() > 0) EXPECT_TRUE(has_warning(j2, "degenerate frames")) << j2["warnings"];
}
