// Bad input to `skewframe field` (and `batch`), one case per class of README "Bad
// input and exit codes": each run must exit with the documented code, print one line
// on stderr naming the file (and the line or element where it can) and the problem,
// leave no output folder behind and leave the input bytes unchanged. 2D and generic
// cases; the 3D ones are in cli_bad_input_3d_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using skewframe::test::BadRun;
using skewframe::test::expect_clean_failure;
using skewframe::test::TempDir;
using skewframe::test::write_temp_file;

namespace {

const std::string kCli = SKEWFRAME_CLI;

// A unit square of two triangles in each text format.
const char* kSquareObj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
const char* kSquareOff = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

struct Case {
  std::string what;
  std::string file;     // name of the bad input written into the temp folder
  std::string content;  // its bytes
  std::string extra;    // options after the input
  int code;
  std::vector<std::string> message;  // besides the file name
};

// Writes the case's file, runs `field FILE EXTRA -q -o OUT`, checks every guarantee.
void run_case(const Case& c) {
  SCOPED_TRACE(c.what);
  TempDir dir;
  const std::string input = write_temp_file(dir, c.file, c.content);
  const std::string out = dir.file("out");
  BadRun r;
  r.args = "field " + input + " " + c.extra + " -q -o " + out;
  r.code = c.code;
  r.message = c.message;
  r.message.push_back(input);
  r.inputs = {input};
  r.output = out;
  expect_clean_failure(kCli, r, dir, c.what);
}

std::string garbage(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& ch : s) ch = static_cast<char>(rng() & 0xff);
  return s;
}

}  // namespace

TEST(CliBadInput, MissingPathDirectoryAndSpecialFiles) {
  TempDir dir;
  const std::string out = dir.file("out");
  // Missing file, and a dangling symbolic link.
  expect_clean_failure(kCli, {"field " + dir.file("nope.obj") + " -o " + out, 3, {dir.file("nope.obj"), "no such file"}, {}, out},
                       dir, "missing");
  fs::create_symlink(dir.file("gone.off"), dir.file("link.off"));
  expect_clean_failure(kCli, {"field " + dir.file("link.off") + " -o " + out, 3, {"link.off", "no such file"}, {}, out},
                       dir, "dangling link");
  // A directory, even one named like a mesh.
  fs::create_directory(dir.file("folder.msh"));
  expect_clean_failure(kCli, {"field " + dir.file("folder.msh") + " -o " + out, 3, {"folder.msh", "is a directory"}, {}, out},
                       dir, "directory");
  // A FIFO: reading it could block forever.
  ASSERT_EQ(::mkfifo(dir.file("pipe.obj").c_str(), 0600), 0);
  expect_clean_failure(kCli, {"field " + dir.file("pipe.obj") + " -o " + out, 3, {"pipe.obj", "not a regular file"}, {}, out},
                       dir, "fifo");
}

TEST(CliBadInput, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their permissions";
  TempDir dir;
  const std::string f = write_temp_file(dir, "locked.obj", kSquareObj);
  fs::permissions(f, fs::perms::none);
  const std::string out = dir.file("out");
  expect_clean_failure(kCli, {"field " + f + " -o " + out, 3, {f, "cannot open"}, {}, out}, dir, "unreadable");
  fs::permissions(f, fs::perms::owner_all);
}

TEST(CliBadInput, UnknownFormat) {
  run_case({"unknown extension", "mesh.xyz", kSquareObj, "", 3, {"unknown mesh format '.xyz'"}});
  run_case({"no extension", "mesh", kSquareObj, "", 3, {"unknown mesh format"}});
}

TEST(CliBadInput, EmptyFiles) {
  for (const char* ext : {"obj", "off", "mesh", "vtk", "msh", "geo", "step"})
    run_case({std::string("empty .") + ext, std::string("empty.") + ext, "", "", 3, {"empty"}});
  run_case({"blanks only .msh", "blank.msh", "\n \n\t\n", "", 3, {"empty"}});
}

TEST(CliBadInput, TruncatedFiles) {
  run_case({"OFF cut in the vertices", "cut.off", "OFF\n4 2 0\n0 0 0\n1 0", "", 3,
            {"line 2", "4 vertices declared", "truncated"}});
  run_case({"OFF cut in a vertex", "cut2.off", "OFF\n1 0 0\n0 0      \n", "", 3,
            {"line 4", "unexpected end of file", "truncated"}});
  run_case({"OFF counts larger than the file", "big.off", "OFF\n100000000 2 0\n0 0 0\n", "", 3,
            {"line 2", "100000000 vertices declared", "truncated"}});
  run_case({"MEDIT cut in the triangles", "cut.mesh",
            "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2", "", 3,
            {"line 9", "1 triangles declared", "truncated"}});
  run_case({"VTK binary block cut", "cut.vtk",
            "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n" + std::string(20, '\0'),
            "", 3, {"line 5", "3 points declared", "truncated"}});
  run_case({"msh declaring 1e8 nodes", "huge.msh",
            "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 100000000 1 100000000\n2 1 0 100000000\n1\n0 0 0\n", "", 3,
            {"line 5", "$Nodes declares 100000000", "truncated"}});
  run_case({"msh 2.2 declaring 1e9 elements", "huge22.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1000000000\n1 2 0 1 2 3\n",
            "", 3, {"line 11", "$Elements declares 1000000000"}});
  run_case({"msh cut after the nodes", "cut.msh",
            "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 2 1\n", "", 3,
            {"line 16", "$Elements: 1 elements in a block declared", "truncated"}});
}

TEST(CliBadInput, BinaryGarbage) {
  for (const char* ext : {"obj", "off", "mesh", "vtk", "msh"}) {
    for (unsigned seed : {1u, 2u}) {
      run_case({std::string("garbage .") + ext, std::string("garbage.") + ext, garbage(3000, seed), "", 3, {}});
    }
  }
  run_case({"garbage .obj says where", "noise.obj", std::string("v 0 0 0\nv \xff\xfe 0 0\n"), "", 3,
            {"line 2", "expected a number"}});
  run_case({"NUL and high bytes", "nul.off", std::string("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\0\0 \xff\n3 0 1 2\n", 39), "", 3,
            {"line 5", "expected a number"}});
}

TEST(CliBadInput, IndicesOutOfRange) {
  run_case({"OBJ index past the vertices", "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "", 3,
            {"line 4", "vertex index 9 out of range"}});
  run_case({"OBJ index 0", "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "", 3, {"line 4", "vertex index 0"}});
  run_case({"OFF negative index", "neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "", 3,
            {"line 6", "vertex index -1 out of range"}});
  run_case({"MEDIT index past the vertices", "bad.mesh",
            "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 4 0\nEnd\n", "", 3,
            {"line 10", "vertex index 4 out of range"}});
  run_case({"VTK index past the points", "bad.vtk",
            "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 3\n", "",
            3, {"line 8", "point index 3 out of range"}});
  run_case({"msh element on an unknown node", "bad.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 7\n$EndElements\n",
            "", 3, {}});
}

TEST(CliBadInput, NonFiniteCoordinates) {
  run_case({"OBJ nan", "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "", 3, {"line 2", "non-finite"}});
  run_case({"OFF inf", "inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n", "", 3, {"line 5", "non-finite"}});
  run_case({"OFF overflow", "big.off", "OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n", "", 3, {"line 4", "out of range"}});
  run_case({"MEDIT -inf", "inf.mesh", "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n-inf 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n",
            "", 3, {"line 6", "non-finite"}});
  run_case({"msh nan", "nan.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n",
            "", 3, {}});
  // Finite but so large that areas overflow: rejected with the point named.
  run_case({"coordinates 1e300", "huge.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1e300 0\nf 1 2 3\n", "", 3,
            {"point 1", "beyond 1e100"}});
}

TEST(CliBadInput, NoUsableElements) {
  run_case({"vertices only", "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "", 3, {"no triangles to work on"}});
  run_case({"nothing at all", "comments.obj", "# just a comment\n", "", 3, {"no triangles to work on"}});
  run_case({"OFF with no faces", "nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "", 3, {"no triangles to work on"}});
}

TEST(CliBadInput, MixedElementsWithNothingToWorkOn) {
  run_case({"lines only", "lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nl 1 2\n", "", 3,
            {"no triangles to work on", "1 lines"}});
  run_case({"a two-corner face only", "edge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "", 3,
            {"no triangles to work on", "1 other elements"}});
  run_case({"--dim 3 on triangles", "tris.off", kSquareOff, "--dim 3", 3, {"no tetrahedra to work on", "2 triangles"}});
  run_case({"MEDIT hexahedra", "hex.mesh",
            "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n1 1 1 0\n0 1 1 0\n"
            "Hexahedra\n1\n1 2 3 4 5 6 7 8 0\nEnd\n",
            "", 3, {"1 volume elements are not tetrahedra", "only tetrahedral meshes"}});
}

TEST(CliBadInput, DuplicateVertices) {
  // Two triangles that would share an edge, but through copies of its vertices.
  run_case({"duplicate vertices", "dup.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n", "", 3,
            {"duplicate vertices", "points 0 and 3"}});
}

TEST(CliBadInput, ZeroAreaTriangles) {
  run_case({"collinear triangle", "flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 3 4\nf 1 2 5\n", "", 3,
            {"triangle 2", "zero area"}});
  run_case({"repeated vertex", "rep.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", "", 3, {"triangle 0", "repeats a vertex"}});
}

TEST(CliBadInput, NonManifoldAndOverlappingTriangles) {
  run_case({"edge in three triangles", "fan.obj",
            "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 2 0\nf 1 2 3\nf 1 2 4\nf 1 2 5\n", "", 3,
            {"non-manifold edge", "vertices 0 and 1"}});
  run_case({"triangles on the same side", "fold.obj", "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 2 0\nf 1 2 3\nf 1 2 4\n", "", 3,
            {"triangles 0 and 1 overlap"}});
  run_case({"bow-tie vertex", "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n", "", 3,
            {"non-manifold vertex"}});
}

TEST(CliBadInput, NonOrientableAndNonManifoldSurfaces) {
  // A curved surface is solved as one (tests/cli/cli_surface_test.cpp); a Moebius strip
  // has no consistent orientation, and two cones touching at their apex no manifold
  // neighbourhood there.
  std::string strip;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979 * i / n;
    for (int s : {-1, 1}) {
      const double w = 0.3 * s;
      strip += "v " + std::to_string((1 + w * std::cos(a / 2)) * std::cos(a)) + " " +
               std::to_string((1 + w * std::cos(a / 2)) * std::sin(a)) + " " + std::to_string(w * std::sin(a / 2)) + "\n";
    }
  }
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i + 1, a1 = 2 * i + 2;
    const bool last = i == n - 1;
    const int b0 = last ? 2 : 2 * i + 3, b1 = last ? 1 : 2 * i + 4;
    strip += "f " + std::to_string(a0) + " " + std::to_string(b0) + " " + std::to_string(b1) + "\n";
    strip += "f " + std::to_string(a0) + " " + std::to_string(b1) + " " + std::to_string(a1) + "\n";
  }
  run_case({"Moebius strip", "moebius.obj", strip, "", 3, {"the surface is not orientable"}});
  run_case({"cones touching", "cones.obj",
            "v 0 0 0\nv 1 0 1\nv -1 1 1\nv -1 -1 1\nv 1 0 -1\nv -1 1 -1\nv -1 -1 -1\n"
            "f 1 2 3\nf 1 3 4\nf 1 4 2\nf 1 6 5\nf 1 7 6\nf 1 5 7\n",
            "", 3, {"non-manifold vertex 0"}});
}

TEST(CliBadInput, Constraints) {
  TempDir dir;
  const std::string mesh = write_temp_file(dir, "square.obj", kSquareObj);
  const std::string out = dir.file("out");
  struct C { std::string what, text; std::vector<std::string> message; };
  for (const C& c : {C{"malformed id", "# ok\nx 30\n", {"line 2", "facet id 'x' is not an integer"}},
                     C{"malformed angle", "0 3o\n", {"line 1", "angle '3o' is not a number"}},
                     C{"too many fields", "0 10 20 30\n", {"line 1", "expected 'facet_id angle_deg [angle_deg]'"}},
                     C{"out of range", "\n\n7 30\n", {"line 3", "facet id 7 out of range", "2 facets"}},
                     C{"negative id", "-1 30\n", {"line 1", "out of range"}},
                     C{"twice", "0 30\n1 0\n0 40\n", {"line 3", "facet 0 is constrained twice"}},
                     C{"parallel directions", "1 30 30.5\n", {"line 1", "parallel"}},
                     C{"non-finite angle", "0 nan\n", {"line 1", "not finite"}},
                     C{"huge angle", "0 1e300\n", {"line 1", "out of range"}},
                     C{"binary garbage", std::string("0 30\n\x01\x02\xff\xfe\x80 7\n"), {"line 2", "not an integer"}}}) {
    const std::string cf = write_temp_file(dir, "c.txt", c.text);
    expect_clean_failure(kCli, {"field " + mesh + " --constraints " + cf + " -q -o " + out, 3, [&] {
                                  auto m = c.message;
                                  m.push_back(cf);
                                  return m;
                                }(), {mesh, cf}, out},
                         dir, "constraints: " + c.what);
  }
  expect_clean_failure(kCli, {"field " + mesh + " --constraints " + dir.file("none.txt") + " -q -o " + out, 3,
                              {"none.txt", "cannot open the constraints file: no such file"}, {mesh}, out},
                       dir, "missing constraints");
  expect_clean_failure(kCli, {"field " + mesh + " --constraints " + dir.path().string() + " -q -o " + out, 3,
                              {"cannot open the constraints file: it is a directory"}, {mesh}, out},
                       dir, "constraints directory");
}

TEST(CliBadInput, OptionsOutOfRange) {
  TempDir dir;
  const std::string mesh = write_temp_file(dir, "square.obj", kSquareObj);
  const std::string out = dir.file("out");
  struct O { std::string args, message; };
  for (const O& o : {O{"--lambda -1", "lambda"}, O{"--lambda nan", "lambda"}, O{"--lambda inf", "lambda"},
                     O{"--tau 0", "tau"}, O{"--tau -2", "tau"}, O{"--dim 4", "--dim"}, O{"--dim x", "--dim"},
                     O{"--boundary-weight -1", "boundary weight"}, O{"--feature-angle 0", "feature angle"},
                     O{"--feature-angle 180", "feature angle"}, O{"--size -1", "--size"}, O{"--size 0%", "--size"},
                     O{"--max-iterations -1", "--max-iterations"}, O{"--window 0", "--window"},
                     O{"--continuation 1", "--continuation"}, O{"--png-size 10", "--png-size"},
                     O{"--init nope", "--init"}, O{"--weights nope", "--weights"}, O{"--energy nope", "--energy"},
                     O{"--tolerance -1", "--tolerance"}, O{"--inner-iterations 0", "--inner-iterations"},
                     O{"--no-such-option", "no-such-option"}}) {
    expect_clean_failure(kCli, {"field " + mesh + " " + o.args + " -q -o " + out, 2, {o.message}, {mesh}, out}, dir,
                         "option " + o.args);
  }
  // No input at all, and no subcommand.
  expect_clean_failure(kCli, {"field -o " + out, 2, {"input"}, {}, out}, dir, "no input");
  expect_clean_failure(kCli, {"", 2, {}, {}, ""}, dir, "no subcommand");
}

TEST(CliBadInput, ModelsGmshCannotReadOrMesh) {
  run_case({"STEP garbage", "part.step", "ISO-10303-21;\nthis is not a STEP file\n", "", 3, {"gmsh could not read it"}});
  run_case({"BREP garbage", "part.brep", garbage(500, 3), "", 3, {"gmsh could not read it"}});
  run_case({"geo syntax error", "part.geo", "Point(1) = {0, 0, 0;\nLine(1) = {1, 2;\n", "", 3, {"gmsh could not read it"}});
  // A surface on a curve loop through a point that does not exist.
  run_case({"geo with a broken loop", "loop.geo",
            "Point(1) = {0, 0, 0, 0.1}; Point(2) = {1, 0, 0, 0.1}; Point(3) = {0, 1, 0, 0.1};\n"
            "Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 7};\nCurve Loop(1) = {1, 2, 3}; Plane Surface(1) = {1};\n",
            "", 3, {"gmsh could not"}});
  // A model with no surface: gmsh meshes nothing.
  run_case({"geo with only points", "points.geo", "Point(1) = {0, 0, 0, 0.1}; Point(2) = {1, 0, 0, 0.1};\n", "", 3, {}});
}

TEST(CliBadInput, UnwritableOutput) {
  TempDir dir;
  const std::string mesh = write_temp_file(dir, "square.obj", kSquareObj);
  // -o names an existing regular file: the results cannot go there.
  const std::string blocker = write_temp_file(dir, "blocker", "x");
  const skewframe::test::CliRun r = expect_clean_failure(
      kCli, {"field " + mesh + " -q -o " + blocker + "/sub", 3, {"blocker"}, {mesh, blocker}, ""}, dir, "unwritable");
  EXPECT_EQ(skewframe::test::read_bytes(blocker), "x");
}

TEST(CliBadInput, Batch) {
  TempDir dir;
  fs::create_directory(dir.file("models"));
  const std::string good = write_temp_file(dir, "models/a_square.obj", kSquareObj);
  const std::string bad = write_temp_file(dir, "models/b_broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  const std::string out = dir.file("out");
  // A bad option value stops the batch with 2 and no summary.
  expect_clean_failure(kCli, {"batch " + dir.file("models") + " --tau 0 -q -o " + out, 2, {"tau"}, {good, bad}, ""}, dir,
                       "batch bad option");
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.csv"));
  // A missing folder.
  expect_clean_failure(kCli, {"batch " + dir.file("nothing") + " -q -o " + out, 3, {"nothing"}, {}, out}, dir,
                       "batch missing folder");
  // A broken model: reported with its line, the batch goes on, exit 3, no output for it.
  const skewframe::test::CliRun r =
      skewframe::test::run_cli(kCli, "batch " + dir.file("models") + " -q --max-iterations 5 -o " + out, dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("b_broken.off: line 6: vertex index 9 out of range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "b_broken_off"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "a_square_obj" / "report.json"));
  EXPECT_EQ(skewframe::test::read_bytes(bad), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
}
