// End-to-end runs of `skewframe batch`: a folder with good 2D and 3D models, a broken
// mesh and an unrelated file gives one output folder per good model, summary.csv (RFC
// 4180 quoting) and summary.md with one row per model in name order, and exit code 3;
// a folder of good models gives 0; a missing folder is a one-line input error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::TempDir;
using skewframe::test::write_temp_file;

namespace {

using skewframe::test::CliRun;

CliRun run_cli(const std::string& args, const TempDir& dir) { return skewframe::test::run_cli(SKEWFRAME_CLI, args, dir); }

std::string read_all(const fs::path& p) { return skewframe::test::read_bytes(p.string()); }

// RFC 4180 records (quoted fields may hold commas, doubled quotes and line breaks).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n') {
      row.push_back(field);
      rows.push_back(row);
      row.clear();
      field.clear();
      any = false;
    } else {
      field += c;
      any = true;
    }
  }
  if (any) {
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

// The body rows of the Markdown table (lines starting with '|', minus header and rule).
std::vector<std::string> md_rows(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '|') lines.push_back(line);
  if (lines.size() < 2) return {};
  return {lines.begin() + 2, lines.end()};
}

const char* kUnitSquareGeo = R"(h = 0.2;
Point(1) = {0, 0, 0, h}; Point(2) = {1, 0, 0, h}; Point(3) = {1, 1, 0, h}; Point(4) = {0, 1, 0, h};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
)";

const char* kBoxGeo = R"(SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
)";

const std::vector<std::string> kHeader = {"model", "dim", "facets", "time_s", "energy_initial",
                                          "energy_final", "singular", "degenerate", "status"};

}  // namespace

TEST(CliBatch, KeepsGoingPastABrokenFileAndSummarizes) {
  TempDir dir;
  const fs::path models = dir.path() / "models";
  fs::create_directories(models);
  write_temp_file(dir, "models/a_square.geo", kUnitSquareGeo);
  write_temp_file(dir, "models/broken.msh", "this is not a mesh\n1 2 3 garbage\n");
  write_temp_file(dir, "models/cube.geo", kBoxGeo);
  write_temp_file(dir, "models/notes.txt", "unrelated\n");
  fs::create_directories(models / "sub");
  write_temp_file(dir, "models/sub/ignored.geo", kUnitSquareGeo);  // subfolders are not searched
  const fs::path out = dir.path() / "out";

  const CliRun r = run_cli("batch " + models.string() + " -o " + out.string() + " --size 0.4 -q", dir);
  EXPECT_EQ(r.code, 3) << r.err;
  // Quiet: only the broken file's one-line error, no progress or MBO lines.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("broken.msh"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("mbo"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const auto csv = parse_csv(read_all(out / "summary.csv"));
  ASSERT_EQ(csv.size(), 4u) << read_all(out / "summary.csv");
  EXPECT_EQ(csv[0], kHeader);
  for (const auto& row : csv) ASSERT_EQ(row.size(), kHeader.size());
  EXPECT_EQ(csv[1][0], "a_square.geo");
  EXPECT_EQ(csv[2][0], "broken.msh");
  EXPECT_EQ(csv[3][0], "cube.geo");

  EXPECT_EQ(csv[2][8].rfind("error (exit 3)", 0), 0u) << csv[2][8];
  EXPECT_NE(csv[2][8].find("broken.msh"), std::string::npos) << csv[2][8];
  EXPECT_FALSE(fs::exists(out / "broken_msh" / "report.json"));

  EXPECT_EQ(csv[1][1], "2");
  EXPECT_EQ(csv[3][1], "3");
  for (int i : {1, 3}) {
    EXPECT_EQ(csv[i][8], "ok") << csv[i][0];
    EXPECT_GT(std::stoi(csv[i][2]), 0) << csv[i][0];
    EXPECT_GE(std::stod(csv[i][3]), 0.0);
    EXPECT_LE(std::stod(csv[i][5]), std::stod(csv[i][4]) * (1 + 1e-9) + 1e-20);
    EXPECT_GE(std::stoi(csv[i][7]), 0);
  }
  EXPECT_EQ(std::count(csv[3][6].begin(), csv[3][6].end(), '/'), 2) << csv[3][6];  // v3/v5/other
  EXPECT_EQ(csv[1][6].find('/'), std::string::npos) << csv[1][6];                  // a count
  EXPECT_TRUE(fs::is_regular_file(out / "a_square_geo" / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "a_square_geo" / "singularities.vtu"));
  EXPECT_TRUE(fs::is_regular_file(out / "cube_geo" / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "cube_geo" / "singular_edges.vtu"));
  EXPECT_FALSE(fs::exists(out / "notes_txt"));
  EXPECT_FALSE(fs::exists(out / "ignored_geo"));

  const auto md = md_rows(read_all(out / "summary.md"));
  ASSERT_EQ(md.size(), 3u) << read_all(out / "summary.md");
  EXPECT_EQ(md[0].rfind("| a_square.geo | 2 | " + csv[1][2] + " |", 0), 0u) << md[0];
  EXPECT_EQ(md[1].rfind("| broken.msh |", 0), 0u) << md[1];
  EXPECT_NE(md[1].find("error (exit 3)"), std::string::npos) << md[1];
  EXPECT_EQ(md[2].rfind("| cube.geo | 3 | " + csv[3][2] + " |", 0), 0u) << md[2];
  for (const auto& line : md) EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 10) << line;
}

TEST(CliBatch, AllGoodGivesZeroAndQuotesCsvFields) {
  TempDir dir;
  const fs::path models = dir.path() / "good";
  fs::create_directories(models);
  write_temp_file(dir, "good/square, copy.geo", kUnitSquareGeo);
  write_temp_file(dir, "good/SQUARE.GEO", kUnitSquareGeo);
  const fs::path out = dir.path() / "out";
  const CliRun r = run_cli("batch " + models.string() + " -o " + out.string() + " --max-iterations 20", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // Not quiet: one progress line per model and a closing line, no MBO iteration lines.
  EXPECT_NE(r.err.find("[1/2] SQUARE.GEO ... ok, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/2] square, copy.geo ... ok, "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" triangles, "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("mbo "), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;

  const std::string text = read_all(out / "summary.csv");
  EXPECT_NE(text.find("\n\"square, copy.geo\","), std::string::npos) << text;
  const auto csv = parse_csv(text);
  ASSERT_EQ(csv.size(), 3u) << text;
  EXPECT_EQ(csv[1][0], "SQUARE.GEO");
  EXPECT_EQ(csv[2][0], "square, copy.geo");
  for (int i : {1, 2}) EXPECT_EQ(csv[i][8], "ok");
  EXPECT_TRUE(fs::is_regular_file(out / "SQUARE_GEO" / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "square, copy_geo" / "report.json"));
}

TEST(CliBatch, MissingOrEmptyFolderIsAnInputError) {
  TempDir dir;
  const std::string missing = dir.file("no_such_folder");
  const fs::path out = dir.path() / "out";
  CliRun r = run_cli("batch " + missing + " -o " + out.string(), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));

  fs::create_directories(dir.path() / "empty");
  write_temp_file(dir, "empty/readme.txt", "no models here\n");
  r = run_cli("batch " + dir.file("empty") + " -o " + out.string(), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("no mesh or model files"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // Bad usage: a missing -o, or a bad field option (stops before any summary).
  fs::create_directories(dir.path() / "one");
  write_temp_file(dir, "one/square.geo", kUnitSquareGeo);
  r = run_cli("batch " + dir.file("one"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_cli("batch " + dir.file("one") + " -o " + out.string() + " --lambda -1", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("lambda"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
}

TEST(CliBatch, ParallelJobsGiveTheSameSummary) {
  TempDir dir;
  const fs::path models = dir.path() / "models";
  fs::create_directories(models);
  write_temp_file(dir, "models/a.geo", kUnitSquareGeo);
  write_temp_file(dir, "models/b.geo", kUnitSquareGeo);
  write_temp_file(dir, "models/c_broken.obj", "v 0 0 0\nf 1 2 3\n");
  write_temp_file(dir, "models/d.geo", kUnitSquareGeo);
  const fs::path one = dir.path() / "one", two = dir.path() / "two";
  const CliRun r1 = run_cli("batch " + models.string() + " -o " + one.string() + " --threads 1 -q", dir);
  const CliRun r2 = run_cli("batch " + models.string() + " -o " + two.string() + " --threads 1 --jobs 3 -q", dir);
  EXPECT_EQ(r1.code, 3) << r1.err;
  EXPECT_EQ(r2.code, 3) << r2.err;
  const auto c1 = parse_csv(read_all(one / "summary.csv")), c2 = parse_csv(read_all(two / "summary.csv"));
  ASSERT_EQ(c1.size(), 5u);
  ASSERT_EQ(c2.size(), 5u);
  for (std::size_t i = 0; i < c1.size(); ++i) {
    for (std::size_t k : {0, 1, 2, 4, 5, 6, 7, 8}) EXPECT_EQ(c1[i][k], c2[i][k]) << i << " " << k;  // all but time_s
  }
  EXPECT_EQ(c2[3][8].rfind("error (exit 3)", 0), 0u) << c2[3][8];
}

TEST(CliBatch, TimeoutStopsALongModelAndQuadCommand) {
  TempDir dir;
  const fs::path models = dir.path() / "models";
  fs::create_directories(models);
  write_temp_file(dir, "models/a_square.geo", kUnitSquareGeo);
  // About 50k triangles of the demo plate: far longer than the limit.
  write_temp_file(dir, "models/b_plate.geo", skewframe::test::cad_plate_geo(0.05));
  const fs::path out = dir.path() / "out";
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun r = run_cli("batch " + models.string() + " -o " + out.string() + " --command quad --timeout 8 --jobs 2", dir);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_LT(s, 40) << r.err;
  const auto csv = parse_csv(read_all(out / "summary.csv"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[1][8], "ok");
  EXPECT_EQ(csv[2][8].rfind("timeout: stopped after", 0), 0u) << csv[2][8];
  EXPECT_TRUE(fs::is_regular_file(out / "a_square_geo" / "quad.obj"));
  EXPECT_FALSE(fs::exists(out / "b_plate_geo"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().filename().string().rfind(".skewframe", 0), 0u) << e.path();
  EXPECT_NE(r.err.find("b_plate.geo: timeout"), std::string::npos) << r.err;
}
