// Help and usage messages: examples in the help of every command, each subcommand lists
// only its own options (quad: no 3D-only ones), a mistyped option gets a suggestion,
// quad on a volume says what to use instead, the unknown-format error lists the CAD
// formats, batch --command hex is a clear usage error.
#include <gtest/gtest.h>

#include <fstream>

#include <string>

#include "support/cli_run.h"
#include "support/test_domains.h"

using skewframe::test::CliRun;
using skewframe::test::TempDir;

namespace {

CliRun run_cli(const std::string& args, const TempDir& dir) { return skewframe::test::run_cli(SKEWFRAME_CLI, args, dir); }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(CliHelp, ExamplesInEveryHelp) {
  TempDir dir;
  for (const std::string cmd : {"", "field ", "quad ", "hex ", "batch "}) {
    const CliRun r = run_cli(cmd + "--help", dir);
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_TRUE(has(r.out, "Examples:")) << cmd << r.out;
    EXPECT_TRUE(has(r.out, "skewframe " + (cmd.empty() ? std::string("field") : cmd))) << cmd << r.out;
  }
}

TEST(CliHelp, EachCommandListsItsOwnOptions) {
  TempDir dir;
  const CliRun quad = run_cli("quad --help", dir);
  for (const char* o : {"--continuation", "--dim", "3D", "tet"}) EXPECT_FALSE(has(quad.out, o)) << o << "\n" << quad.out;
  for (const char* o : {"--edge-length", "--field", "--lambda", "--force", "--save-on-interrupt"}) EXPECT_TRUE(has(quad.out, o)) << o;
  const CliRun field = run_cli("field --help", dir);
  for (const char* o : {"--continuation", "--dim", "--history", "--force", "--save-on-interrupt"}) EXPECT_TRUE(has(field.out, o)) << o;
  for (const char* o : {"--edge-length", "--jobs", "--timeout"}) EXPECT_FALSE(has(field.out, o)) << o;
  const CliRun batch = run_cli("batch --help", dir);
  for (const char* o : {"--jobs", "--timeout", "--command", "--lambda"}) EXPECT_TRUE(has(batch.out, o)) << o;
}

TEST(CliHelp, MistypedOptionGetsASuggestion) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "p.geo", skewframe::test::cad_plate_geo(0.5));
  struct Case { std::string args, want; };
  for (const Case& c : {Case{"field " + geo + " --lamda 1", "did you mean --lambda?"},
                        Case{"field " + geo + " --max-iteration 5", "did you mean --max-iterations?"},
                        Case{"quad " + geo + " --edge-lenght 1", "did you mean --edge-length?"},
                        Case{"batch " + dir.path().string() + " -o x --job 2", "did you mean --jobs?"}}) {
    const CliRun r = run_cli(c.args, dir);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_TRUE(has(r.err, c.want)) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // Nothing close: the option named, no suggestion.
  const CliRun r = run_cli("field " + geo + " --zzzzzzzz 1", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--zzzzzzzz")) << r.err;
  EXPECT_FALSE(has(r.err, "did you mean")) << r.err;
}

TEST(CliHelp, QuadOnAVolumeSaysWhatToUse) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "cube.geo", "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n");
  const std::string out = dir.file("out");
  skewframe::test::BadRun c;
  c.args = "quad " + geo + " -q -o " + out;
  c.message = {"cube.geo", "quad meshes triangle surfaces", "--surface quad-meshes its boundary surface", "for a volume use `skewframe field`"};
  c.inputs = {geo};
  c.output = out;
  skewframe::test::expect_clean_failure(SKEWFRAME_CLI, c, dir, "quad on a volume");
}

TEST(CliHelp, UnknownFormatListsCadFormats) {
  TempDir dir;
  const std::string ply = skewframe::test::write_temp_file(dir, "part.ply", "ply\nformat ascii 1.0\nend_header\n");
  skewframe::test::BadRun c;
  c.args = "field " + ply + " -o " + dir.file("out");
  c.message = {"part.ply", "unknown mesh format '.ply'", ".stl", ".step", ".stp", ".brep", ".iges", ".geo", ".msh"};
  c.output = dir.file("out");
  skewframe::test::expect_clean_failure(SKEWFRAME_CLI, c, dir, "ply");
}

TEST(CliHelp, BatchRunsHexOnSolidsOnly) {
  TempDir dir;
  const std::string models = dir.file("models");
  std::filesystem::create_directories(models);
  std::ofstream(models + "/box.geo") << "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n";
  const CliRun r = run_cli("batch " + models + " --command hex --size 0.5 --edge-length 0.5 -o " + dir.file("out"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.file("out") + "/box_geo/hex.mesh")) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.file("out") + "/summary.csv"));
  const CliRun d2 = run_cli("batch " + models + " --command hex --dim 2 -o " + dir.file("out2"), dir);
  EXPECT_EQ(d2.code, 2);
  EXPECT_TRUE(has(d2.err, "--command hex meshes solids")) << d2.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out2")));
}
