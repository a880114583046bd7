// Constraints a facet cannot hold reach the user: counted by reason in report.json
// (constraints.dropped) and named in a stderr warning, in 2D and 3D; a 3D wedge narrower
// than the feature angle keeps both face normals, end to end.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_run.h"
#include "support/test_domains.h"

using skewframe::test::TempDir;

namespace {

nlohmann::json report(const std::string& out) {
  std::ifstream in(out + "/report.json");
  return nlohmann::json::parse(in);
}

}  // namespace

// One triangle: three sharp corners, three tangent lines, and a frame holds two.
TEST(CliConstraints, DroppedDirectionsAreReportedAndWarned2D) {
  TempDir dir;
  const std::string obj = skewframe::test::write_temp_file(dir, "tri.obj", "v 0 0 0\nv 1 0 0\nv 0.5 0.8660254 0\nf 1 2 3\n");
  const std::string out = dir.file("out");
  const auto r = skewframe::test::run_cli(SKEWFRAME_CLI, "field " + obj + " -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = report(out);
  EXPECT_GT(j["constraints"]["dropped"]["count"].get<int>(), 0);
  EXPECT_EQ(j["constraints"]["dropped"]["first_facet"], 0);
  EXPECT_TRUE(j["constraints"]["dropped"]["by_reason"].contains("a triangle at two corners"));
  EXPECT_NE(r.err.find("warning: " + obj + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not held (a triangle at two corners; first at triangle 0)"), std::string::npos) << r.err;
  bool listed = false;  // and among report.json's warnings
  for (const auto& w : j["warnings"]) listed = listed || w.get<std::string>().find("a triangle at two corners") != std::string::npos;
  EXPECT_TRUE(listed) << j["warnings"].dump();
}

// A 20 deg wedge (a rhombus prism): both side normals are kept, every boundary face is
// a frame direction of its tet, nothing is dropped, and the field is the constant one.
TEST(CliConstraints, AcuteWedgeKeepsBothNormals3D) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "wedge.geo", R"(SetFactory("OpenCASCADE");
a = 20 * Pi / 180;
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {1 + Cos(a), Sin(a), 0}; Point(4) = {Cos(a), Sin(a), 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Extrude {0, 0, 0.5} { Surface{1}; }
)");
  const std::string out = dir.file("out");
  const auto r = skewframe::test::run_cli(SKEWFRAME_CLI, "field " + geo + " --size 0.12 --threads 1 -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = report(out);
  EXPECT_EQ(j["constraints"]["dropped"]["count"], 0);
  EXPECT_EQ(j["constraints"]["faces_over_1deg"], 0);
  EXPECT_LT(j["constraints"]["max_face_deviation_deg"].get<double>(), 1e-5);
  EXPECT_NEAR(j["frames"]["min_angle_deg"].get<double>(), 20.0, 0.05);
  EXPECT_EQ(j["frames"]["degenerate"], 0);
  EXPECT_EQ(r.err.find("not held"), std::string::npos) << r.err;
}
