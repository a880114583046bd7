// Reproducibility of `skewframe field`: the same input and options (skewframe runs on
// one thread) give byte-identical output files, report.json included once its
// timings are removed, in 2D and in 3D, whatever the output folder is called.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::read_bytes;
using skewframe::test::run_cli;
using skewframe::test::TempDir;

namespace {

std::set<std::string> files_in(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

void expect_identical_runs(const std::string& input, const std::string& options, const TempDir& dir,
                           const std::set<std::string>& expected) {
  const std::string a = dir.file("first"), b = dir.file("second_run");
  const auto ra = run_cli(SKEWFRAME_CLI, "field " + input + " " + options + " --history -q -o " + a, dir);
  ASSERT_EQ(ra.code, 0) << ra.err;
  const auto rb = run_cli(SKEWFRAME_CLI, "field " + input + " " + options + " --history -q -o " + b, dir);
  ASSERT_EQ(rb.code, 0) << rb.err;
  const auto names = files_in(a);
  EXPECT_EQ(names, files_in(b));
  for (const auto& f : expected) EXPECT_TRUE(names.count(f)) << f;
  for (const auto& f : names) {
    const std::string x = read_bytes(a + "/" + f), y = read_bytes(b + "/" + f);
    if (f == "report.json") {
      auto jx = nlohmann::json::parse(x), jy = nlohmann::json::parse(y);
      ASSERT_TRUE(jx.contains("timings_s"));
      // Timings aside: the phase times, each iteration's clock, the peak memory, the start
      // time and the command line.
      for (auto* j : {&jx, &jy}) {
        j->erase("timings_s");
        j->erase("memory");
        j->erase("command");     // names the output folder
        j->erase("started_at");  // the clock
        for (auto& it : (*j)["iterations"]) it.erase("seconds");
        if (j->contains("continuation")) {
          for (auto& it : (*j)["continuation"]["iterations"]) if (it.is_object()) it.erase("seconds");
        }
      }
      EXPECT_EQ(jx.dump(1), jy.dump(1)) << "report.json differs beyond timings";
    } else {
      EXPECT_GT(x.size(), 0u) << f;
      EXPECT_TRUE(x == y) << f << " differs between two identical runs";
    }
  }
}

}  // namespace

TEST(CliDeterminism, Identical2DOutputs) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", skewframe::test::cad_plate_geo(0.5));
  expect_identical_runs(geo, "--max-iterations 60", dir,
                        {"report.json", "field.vtu", "field.msh", "field.txt", "field.png", "singularities.vtu",
                         "features.vtu", "mesh.msh"});
}

TEST(CliDeterminism, Identical2DOutputsFromRandomStarts) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "plate.geo", skewframe::test::cad_plate_geo(0.6));
  expect_identical_runs(geo, "--init random --seed 7 --max-iterations 40", dir, {"report.json", "field.txt"});
}

TEST(CliDeterminism, Identical3DOutputs) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(
      dir, "bar.geo",
      "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 2, 1, 1};\nCylinder(2) = {1, 0.5, -1, 0, 0, 3, 0.25};\n"
      "BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }\n");
  expect_identical_runs(geo, "--size 0.35 --max-iterations 30", dir,
                        {"report.json", "field.vtu", "field.msh", "field.txt", "field.png", "singular_edges.vtu",
                         "features.vtu", "mesh.msh"});
}
