// End-to-end 3D run of the skewframe command on a .geo volume: dimension inferred,
// every 3D output present and well-formed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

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

// A sheared box (face normals not orthogonal) with OpenCASCADE.
const char* kSkewedBlock = R"(SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Affine{1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0} { Volume{1}; }
)";

}  // namespace

TEST(CliField3D, GeoVolumeWritesEveryOutput) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "block.geo", kSkewedBlock);
  const std::string out = dir.file("out");
  const std::string cmd = std::string(SKEWFRAME_CLI) + " field " + geo + " --size 0.3 -o " + out + " 2> " +
                          dir.file("err.txt") + " > " + dir.file("out.txt");
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << read_all(dir.file("err.txt"));
  EXPECT_TRUE(read_all(dir.file("out.txt")).empty());  // nothing on stdout
  for (const char* f : {"report.json", "field.vtu", "singular_edges.vtu", "features.vtu", "field.msh", "field.txt", "field.png"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  }
  const auto j = nlohmann::json::parse(read_all(out + "/report.json"));
  EXPECT_EQ(j["dim"], 3);
  const int tets = j["facets"];
  EXPECT_GT(tets, 50);
  EXPECT_EQ(j["parameters"]["lambda"], 1.0);
  EXPECT_EQ(j["parameters"]["printed_lambda"], 20.25);
  EXPECT_EQ(j["parameters"]["tau"], 1.0);
  EXPECT_EQ(j["parameters"]["boundary_weight"], 100.0);
  for (const char* k : {"valence3", "valence5", "other", "edges", "polylines"}) EXPECT_TRUE(j["singular_edges"].contains(k)) << k;
  for (const char* k : {"min_angle_deg", "mean_min_angle_deg", "degenerate"}) EXPECT_TRUE(j["frames"].contains(k)) << k;
  // The constant skewed field of the face normals: no singular edge, energy ~ 0, the
  // normals of a box sheared by x += 0.5 y: (1, -0.5, 0)/|.| and y are 63.4 deg apart.
  EXPECT_EQ(j["singular_edges"]["valence3"], 0);
  EXPECT_EQ(j["singular_edges"]["valence5"], 0);
  EXPECT_EQ(j["singular_edges"]["other"], 0);
  // The other edges by type: every type listed, summing to the other count.
  int by_type = 0;
  for (const char* k : {"whole_turn", "half_turn", "three_quarter_turn", "quarter_turn_off_edge", "three_cycle", "jump"}) {
    ASSERT_TRUE(j["singular_edges"]["other_by_type"].contains(k)) << k;
    by_type += j["singular_edges"]["other_by_type"][k].get<int>();
  }
  EXPECT_EQ(by_type, j["singular_edges"]["other"].get<int>());
  EXPECT_EQ(j["singular_edges"]["other_by_type"].size(), 6u);
  // Against the orthogonal start's energy: the default PolyVector start is already it.
  EXPECT_EQ(j["start"]["used"], "polyvector");
  EXPECT_GT(j["start"]["polyvector_cg_iterations"].get<int>(), 0);
  EXPECT_TRUE(j["start"]["polyvector_skipped"].is_null());
  EXPECT_LT(j["energy"]["final"].get<double>(), 1e-8 * j["start"]["orthogonal_energy"].get<double>());
  EXPECT_NEAR(j["frames"]["min_angle_deg"].get<double>(), 63.435, 0.05);
  EXPECT_EQ(j["constraints"]["target_residual"], 0.0);  // fixed directions held exactly
  // Every boundary face's own normal is a frame direction of its tet (to round-off).
  EXPECT_LT(j["constraints"]["max_residual"].get<double>(), 1e-12);
  EXPECT_LT(j["constraints"]["max_face_deviation_deg"].get<double>(), 1e-5);
  EXPECT_EQ(j["constraints"]["faces_over_1deg"], 0);
  EXPECT_EQ(j["constraints"]["faces_skipped"], 0);
  EXPECT_GT(j["constraints"]["faces_checked"].get<int>(), 0);
  EXPECT_EQ(j["constraints"]["dropped"]["count"], 0);
  EXPECT_EQ(j["constraints"]["sharp_corners"], 8);
  const std::string vtu = read_all(out + "/field.vtu");
  EXPECT_NE(vtu.find("NumberOfCells=\"" + std::to_string(tets) + "\""), std::string::npos);
  EXPECT_EQ(read_all(out + "/field.png").substr(1, 3), "PNG");
}
