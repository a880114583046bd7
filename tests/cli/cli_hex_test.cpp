// End-to-end runs of `skewframe hex` on small gmsh models: the unit box gives the unit
// lattice (every output, report section, MEDIT file checked); a sheared box, a rhombus
// prism, a twisted bar and a block with a 45 deg corner give valid all-hex meshes with no
// irregular edge; the equilateral-triangle prism gets one valence-3 line; at a 30 deg
// corner the cross field fails and the skewed field gives hexes; --field reuses a run's
// field; bad usage and a 2D input fail cleanly with their exit codes and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli_run.h"
#include "support/tet_domains.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::CliRun;
using skewframe::test::TempDir;

namespace {

CliRun run_cli(const std::string& args, const TempDir& dir) { return skewframe::test::run_cli(SKEWFRAME_CLI, args, dir); }

nlohmann::json report(const std::string& out) {
  return nlohmann::json::parse(skewframe::test::read_bytes(out + "/report.json"));
}

const char* kBox = "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n";

// A unit cube sheared by x += 0.5 y.
const char* kShearedBox = R"(SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Affine{1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0} { Volume{1}; }
)";

// The 60 deg rhombus with unit sides extruded by 1: opposite side faces sin 60 apart.
const char* kRhombusPrism = R"(SetFactory("OpenCASCADE");
c = Cos(60 * Pi / 180); s = Sin(60 * Pi / 180);
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {1 + c, s, 0}; Point(4) = {c, s, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Extrude {0, 0, 1} { Surface{1}; }
)";

// A block whose section has a 45 deg corner at the origin (and 90, 90, 135 deg ones).
const char* kAcuteBlock = R"(SetFactory("OpenCASCADE");
Point(1) = {0, 0, 0}; Point(2) = {2, 0, 0}; Point(3) = {2, 1, 0}; Point(4) = {1, 1, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Extrude {0, 0, 1} { Surface{1}; }
)";

// A block whose section has a 30 deg corner (Desobry et al. Fig. 11 in 3D).
const char* kAcute30Block = R"(SetFactory("OpenCASCADE");
t = Tan(30 * Pi / 180);
Point(1) = {0, 0, 0}; Point(2) = {2, 0, 0}; Point(3) = {2, 0.8, 0}; Point(4) = {0.8 / t, 0.8, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Extrude {0, 0, 0.8} { Surface{1}; }
)";

// The equilateral triangle with unit sides extruded by 0.5: its field has a singular line.
const char* kTrianglePrism = R"(SetFactory("OpenCASCADE");
Point(1) = {0, 0, 0}; Point(2) = {1, 0, 0}; Point(3) = {0.5, Sqrt(3) / 2, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3}; Plane Surface(1) = {1};
Extrude {0, 0, 0.5} { Surface{1}; }
)";

// Checks the facts every written hex mesh must satisfy; returns the hex section.
nlohmann::json expect_valid_hexes(const std::string& out, const std::string& what) {
  const auto rep = report(out);
  const auto& h = rep.at("hex");
  EXPECT_TRUE(h.at("quality").at("valid").get<bool>()) << what;
  EXPECT_GT(h.at("quality").at("scaled_jacobian").at("min").get<double>(), 0.0) << what;
  EXPECT_EQ(h.at("quality").at("scaled_jacobian").at("non_positive_corners").get<int>(), 0) << what;
  EXPECT_LT(h.at("fit").at("volume_error").get<double>(), 0.01) << what;
  EXPECT_LT(h.at("fit").at("boundary_distance").get<double>(), 1e-6) << what;
  EXPECT_EQ(h.at("extraction").at("incomplete_cells").get<int>(), 0) << what;
  int hist = 0;
  for (const auto& b : h.at("quality").at("scaled_jacobian").at("histogram")) hist += b.at("count").get<int>();
  EXPECT_EQ(hist, h.at("counts").at("hexes").get<int>()) << what;
  for (const char* f : {"hex.mesh", "hex.msh", "hex.vtu", "hex.png", "report.json"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << what << " " << f;
  }
  return h;
}

}  // namespace

TEST(CliHex, UnitBoxGivesTheUnitLattice) {
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "box.geo", kBox);
  const std::string out = dir.file("out");
  const CliRun r = run_cli("hex " + geo + " --size 0.25 --edge-length 0.25 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto h = expect_valid_hexes(out, "box");
  EXPECT_EQ(h.at("counts").at("hexes").get<int>(), 64);
  EXPECT_EQ(h.at("counts").at("vertices").get<int>(), 125);
  EXPECT_EQ(h.at("counts").at("boundary_vertices").get<int>(), 98);
  EXPECT_EQ(h.at("counts").at("irregular_edges").at("interior").get<int>(), 0);
  EXPECT_EQ(h.at("counts").at("boundary_edges_by_valence").at("1").get<int>(), 48);  // the 12 box edges, 4 segments each
  EXPECT_GT(h.at("quality").at("scaled_jacobian").at("min").get<double>(), 0.999999);
  EXPECT_NEAR(h.at("fit").at("volume").get<double>(), 1.0, 1e-9);
  for (const char* s : {"parametrization", "extraction", "quality", "field", "write", "total"}) EXPECT_TRUE(h.at("time_s").contains(s)) << s;
  for (const char* f : {"field.txt", "mesh.msh"}) EXPECT_TRUE(fs::is_regular_file(fs::path(out) / f)) << f;
  // The repair rule in effect: the field step keeps the repaired field whatever its
  // energy (no slack: null), where `skewframe field` allows 5%.
  const auto repair = report(out)["parameters"]["repair"];
  EXPECT_TRUE(repair["energy_slack"].is_null()) << repair;
  EXPECT_EQ(repair["final_descent"], true) << repair;
  // The MEDIT file: 125 vertices on the 0.25 lattice, 64 hexes, positively oriented.
  std::istringstream in(skewframe::test::read_bytes(out + "/hex.mesh"));
  std::string word;
  int nv = -1, nh = -1;
  std::vector<std::array<double, 3>> v;
  while (in >> word) {
    if (word == "Vertices") {
      in >> nv;
      for (int i = 0; i < nv; ++i) {
        std::array<double, 3> p;
        int ref;
        in >> p[0] >> p[1] >> p[2] >> ref;
        for (double x : p) EXPECT_NEAR(x / 0.25, std::round(x / 0.25), 1e-9);
        v.push_back(p);
      }
    } else if (word == "Hexahedra") {
      in >> nh;
      for (int i = 0; i < nh; ++i) {
        int c[8], ref;
        for (int& k : c) in >> k;
        in >> ref;
        auto d = [&](int a, int b, int k) { return v[c[b] - 1][k] - v[c[a] - 1][k]; };
        const double det = d(0, 1, 0) * (d(0, 3, 1) * d(0, 4, 2) - d(0, 3, 2) * d(0, 4, 1)) -
                           d(0, 1, 1) * (d(0, 3, 0) * d(0, 4, 2) - d(0, 3, 2) * d(0, 4, 0)) +
                           d(0, 1, 2) * (d(0, 3, 0) * d(0, 4, 1) - d(0, 3, 1) * d(0, 4, 0));
        EXPECT_GT(det, 0);
      }
    }
  }
  EXPECT_EQ(nv, 125);
  EXPECT_EQ(nh, 64);
  // --field: the same hexes from the run's mesh.msh and field.txt.
  const std::string out2 = dir.file("out2");
  const CliRun r2 = run_cli("hex " + out + "/mesh.msh --field " + out + "/field.txt --edge-length 0.25 -q -o " + out2, dir);
  ASSERT_EQ(r2.code, 0) << r2.err;
  const auto h2 = expect_valid_hexes(out2, "box --field");
  EXPECT_EQ(h2.at("counts"), h.at("counts"));
}

TEST(CliHex, SkewedAndTwistedModelsGiveValidRegularHexMeshes) {
  struct Case {
    const char* name;
    const char* geo;
    const char* args;
    int hexes;  // -1: not checked
  };
  // Rhombus prism at H 0.25: round(sin 60 / 0.25) = 3 layers across each pair of side faces, 4 along z.
  const Case cases[] = {{"sheared", kShearedBox, "--size 0.25 --edge-length 0.25", 64},
                        {"rhombus", kRhombusPrism, "--size 0.25 --edge-length 0.25", 36},
                        {"twisted", nullptr, "--size 0.25 --edge-length 0.25", -1},  // twisted_bar_geo(6, 2)
                        {"acute", kAcuteBlock, "--size 0.25 --edge-length 0.25", -1}};
  for (const Case& c : cases) {
    TempDir dir;
    const std::string geo = skewframe::test::write_temp_file(
        dir, std::string(c.name) + ".geo", c.geo ? std::string(c.geo) : skewframe::test::twisted_bar_geo(6, 2));
    const std::string out = dir.file("out");
    const CliRun r = run_cli("hex " + geo + " " + c.args + " -q -o " + out, dir);
    ASSERT_EQ(r.code, 0) << c.name << ": " << r.err;
    const auto h = expect_valid_hexes(out, c.name);
    EXPECT_EQ(h.at("counts").at("irregular_edges").at("interior").get<int>(), 0) << c.name;
    EXPECT_EQ(h.at("parametrization").at("singular_edges").get<int>(), 0) << c.name;
    if (c.hexes >= 0) EXPECT_EQ(h.at("counts").at("hexes").get<int>(), c.hexes) << c.name;
  }
}

TEST(CliHex, TrianglePrismHasOneValence3Line) {
  // The field of the equilateral-triangle prism has one singular line through the prism:
  // the hexes have one line of valence-3 edges across the thickness and no other
  // irregular interior edge.
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "tri.geo", kTrianglePrism);
  const std::string out = dir.file("out");
  const CliRun r = run_cli("hex " + geo + " --size 0.15 --edge-length 0.2 -q -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto h = expect_valid_hexes(out, "triangle prism");
  EXPECT_GT(h.at("parametrization").at("singular_edges").get<int>(), 0);
  EXPECT_GT(h.at("cut_faces").get<int>(), 0);
  const auto& irr = h.at("counts").at("irregular_edges").at("interior_by_valence");
  ASSERT_EQ(irr.size(), 1u) << irr.dump();
  ASSERT_TRUE(irr.contains("3")) << irr.dump();
  // One line across the thickness: as many valence-3 edges as hex layers, and every layer
  // holds the same number of hexes.
  const int line = irr.at("3").get<int>(), hexes = h.at("counts").at("hexes").get<int>();
  EXPECT_GE(line, 1);
  EXPECT_EQ(hexes % line, 0) << hexes << " hexes, " << line << " valence-3 edges";
  // The section (an equilateral triangle) is three quad patches around the line: a
  // multiple of 3 hexes per layer.
  EXPECT_EQ((hexes / line) % 3, 0) << hexes << " hexes, " << line << " layers";
}

TEST(CliHex, ThirtyDegreeCornerNeedsTheSkewedField) {
  // The orthogonal cross field (the smooth start kept) makes singular lines at the 30 deg
  // corner, and its map folds there: no hex mesh, nothing written. The skewed field
  // (lambda 0.3) has none there and gives valid hexes whose corner is the 30 deg one
  // (scaled Jacobian below sin 45 deg).
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(dir, "acute30.geo", kAcute30Block);
  const std::string cross = dir.file("cross");
  skewframe::test::BadRun c;
  c.args = "hex " + geo + " --size 0.15 --edge-length 0.2 --init smooth --max-iterations 0 --continuation 0 -q -o " + cross;
  c.code = 4;
  c.message = {"acute30.geo", "no valid hex mesh"};
  c.inputs = {geo};
  c.output = cross;
  skewframe::test::expect_clean_failure(SKEWFRAME_CLI, c, dir, "cross field at 30 deg");
  const std::string skewed = dir.file("skewed");
  const CliRun r = run_cli("hex " + geo + " --size 0.15 --edge-length 0.2 --lambda 0.3 -q -o " + skewed, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto h = expect_valid_hexes(skewed, "skewed field at 30 deg");
  EXPECT_EQ(h.at("counts").at("irregular_edges").at("interior").get<int>(), 0);
  EXPECT_LT(h.at("quality").at("scaled_jacobian").at("min").get<double>(), std::sin(45 * 3.14159265358979 / 180));
}

// Progress: one stderr line per size tried, with its outcome and the time so far. A
// cylinder whose map folds a few tets (4 to 6) at every size lists all seven before the
// error; the 30 deg block's cross field folds hundreds at the first two sizes, which
// ends the search there (folds from the field: HexResult3D::folds_from_field) and says
// why; a valid mesh stops at the first valid size. -q prints none of them.
TEST(CliHex, ProgressNamesEverySizeTried) {
  TempDir dir;
  // The lines "skewframe: hex: size k of at most 7: ..." in order, without the prefix.
  auto size_lines = [](const std::string& err) {
    std::vector<std::string> lines;
    for (std::size_t at = 0; (at = err.find("skewframe: hex: size ", at)) != std::string::npos;) {
      const std::size_t end = err.find('\n', at);
      lines.push_back(err.substr(at + 21, end - at - 21));
      at = end;
    }
    return lines;
  };
  const std::string cyl = skewframe::test::write_temp_file(
      dir, "cyl.geo", "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 0, 0, 1, 0.5, 2*Pi};\n");
  const CliRun few = run_cli("hex " + cyl + " --size 0.1 --edge-length 0.15 -o " + dir.file("cyl"), dir);
  ASSERT_EQ(few.code, 4) << few.err;
  const auto seven = size_lines(few.err);
  ASSERT_EQ(seven.size(), 7u) << few.err;
  for (int k = 1; k <= 7; ++k) {
    const std::string& l = seven[k - 1];
    EXPECT_EQ(l.rfind(std::to_string(k) + " of at most 7: ", 0), 0u) << l;
    EXPECT_NE(l.find("tets flipped in the parametrization"), std::string::npos) << l;
    EXPECT_NE(l.find(" at H "), std::string::npos) << l;
    EXPECT_EQ(l.substr(l.size() - 2), " s") << l;
  }
  EXPECT_NE(few.err.find("(7 sizes from 0.85 H to 1.15 H tried)"), std::string::npos) << few.err;
  EXPECT_LT(few.err.find("size 7 of at most 7"), few.err.find("no valid hex mesh")) << few.err;

  const std::string acute = skewframe::test::write_temp_file(dir, "acute30.geo", kAcute30Block);
  const CliRun many = run_cli("hex " + acute + " --size 0.15 --edge-length 0.2 --init smooth --max-iterations 0 "
                              "--continuation 0 -o " + dir.file("cross"), dir);
  ASSERT_EQ(many.code, 4) << many.err;
  const auto two = size_lines(many.err);
  ASSERT_EQ(two.size(), 2u) << many.err;
  for (const std::string& l : two) {
    const int folds = std::stoi(l.substr(l.find(": ") + 2));
    EXPECT_GT(folds, 20) << l;
  }
  EXPECT_NE(many.err.find("(2 sizes tried, the last two folding more than 20 tets each: folds that come from the field"),
            std::string::npos) << many.err;

  const std::string box = skewframe::test::write_temp_file(dir, "sheared.geo", kShearedBox);
  const CliRun ok = run_cli("hex " + box + " --size 0.25 --edge-length 0.25 -o " + dir.file("ok"), dir);
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto one = size_lines(ok.err);
  ASSERT_EQ(one.size(), 1u) << ok.err;
  EXPECT_EQ(one[0].rfind("1 of at most 7: valid at H 0.25, 64 hexes, ", 0), 0u) << one[0];
  const CliRun quiet = run_cli("hex " + box + " --size 0.25 --edge-length 0.25 -q -o " + dir.file("quiet"), dir);
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

TEST(CliHex, FailuresWriteNothing) {
  TempDir dir;
  const std::string box = skewframe::test::write_temp_file(dir, "box.geo", kBox);
  const std::string plate = skewframe::test::write_temp_file(dir, "plate.geo", skewframe::test::plate_with_hole_geo(0.2));
  const std::string out = dir.file("out");
  skewframe::test::BadRun usage;
  usage.args = "hex " + box + " --edge-length -1 -q -o " + out;
  usage.code = 2;
  usage.message = {"--edge-length"};
  usage.inputs = {box};
  usage.output = out;
  skewframe::test::expect_clean_failure(SKEWFRAME_CLI, usage, dir, "negative edge length");
  skewframe::test::BadRun planar;
  planar.args = "hex " + plate + " -q -o " + out;
  planar.code = 3;
  planar.message = {"plate.geo", "no tetrahedra"};
  planar.inputs = {plate};
  planar.output = out;
  skewframe::test::expect_clean_failure(SKEWFRAME_CLI, planar, dir, "2D input");
}

TEST(CliHex, RepairsDegenerateFramesWhateverTheirCost) {
  // A 10 deg sector of a cylinder at size 0.1: in `skewframe field` the repair descent
  // leaves 117 degenerate frames there, because repairing them raises E_s by 15%, over
  // the 5% it allows (Optimizer3D.RepairIsKeptOrRejectedOnTheNarrowSectorByItsCost); the
  // field then comes from its final stage on valid frames. A hex mesh cannot follow a
  // degenerate frame at all, so `skewframe hex` keeps the repaired field: it gets to the
  // parametrization, which folds on so thin a wedge (exit 4, nothing written), instead
  // of stopping at a degenerate frame.
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(
      dir, "sector.geo", "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 1, 0, 0, 1, 10 * Pi / 180};\n");
  const std::string field_out = dir.file("field"), hex_out = dir.file("hex");
  const CliRun f = run_cli("field " + geo + " --size 0.1 -q -o " + field_out, dir);
  ASSERT_EQ(f.code, 0) << f.err;
  ASSERT_EQ(report(field_out)["continuation"]["final_stage_on_valid_frames"], "kept")
      << "the repair was kept within 5%: the test checks nothing";
  EXPECT_EQ(report(field_out)["frames"]["degenerate"].get<int>(), 0);
  const CliRun h = run_cli("hex " + geo + " --size 0.1 -q -o " + hex_out, dir);
  EXPECT_EQ(h.code, 4) << h.err;
  EXPECT_EQ(h.err.find("degenerate frame"), std::string::npos) << h.err;
  EXPECT_NE(h.err.find("flipped"), std::string::npos) << h.err;
  EXPECT_FALSE(fs::exists(hex_out));
}

TEST(CliHex, GeoTooCoarseForHexesIsMeshedAgain) {
  // A box whose .geo point sizes (1) give a few dozen tets: hex meshes it again at the
  // CAD default size (ReadOptions::min_elements) and says so; --size keeps the user's.
  TempDir dir;
  const std::string geo = skewframe::test::write_temp_file(
      dir, "coarse_box.geo",
      "Point(1) = {0, 0, 0, 1}; Point(2) = {1, 0, 0, 1}; Point(3) = {1, 1, 0, 1}; Point(4) = {0, 1, 0, 1};\n"
      "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
      "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};\nExtrude {0, 0, 1} { Surface{1}; }\n");
  const std::string out = dir.file("out");
  const CliRun r = run_cli("hex " + geo + " --edge-length 0.25 -o " + out + " --threads 2", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("coarse_box.geo: the .geo file's own sizes gave "), std::string::npos) << r.err;
  const auto j = report(out);
  EXPECT_GE(j["facets"].get<int>(), 1000);
  const std::string rule = j["parameters"]["mesh_size_rule"].get<std::string>();
  EXPECT_EQ(rule.rfind("the .geo file's own sizes gave ", 0), 0u) << rule;
  EXPECT_NE(rule.find(" tetrahedra, under 1000; meshed again at "), std::string::npos) << rule;
  expect_valid_hexes(out, "coarse box, meshed again");
  const CliRun kept = run_cli("hex " + geo + " --size 0.25 --edge-length 0.25 -q -o " + out, dir);
  ASSERT_EQ(kept.code, 0) << kept.err;
  EXPECT_EQ(report(out)["parameters"]["mesh_size_rule"], "the size given");
}
