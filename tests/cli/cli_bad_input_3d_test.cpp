// Bad 3D input to `skewframe field` (README "Bad input and exit codes"): tet meshes
// with zero-volume, repeated-vertex, non-manifold, overlapping or duplicated elements,
// out-of-range indices, non-finite coordinates and bad 3D constraints; each must exit
// 3 with one line naming the file and the element or line, leave no output and leave
// the input unchanged. Inverted tets are reoriented with a warning (the documented
// policy), which this also checks.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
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

using P = std::array<double, 3>;
using T = std::array<int, 4>;  // 0-based

// The unit cube (vertex x + 2y + 4z) split into six positively oriented tets.
std::vector<P> cube_points() {
  std::vector<P> p;
  for (int v = 0; v < 8; ++v) p.push_back({double(v & 1), double((v >> 1) & 1), double((v >> 2) & 1)});
  return p;
}

double orient(const std::vector<P>& p, const T& t) {
  auto d = [&](int i, int k) { return p[t[i]][k] - p[t[0]][k]; };
  return d(1, 0) * (d(2, 1) * d(3, 2) - d(2, 2) * d(3, 1)) - d(1, 1) * (d(2, 0) * d(3, 2) - d(2, 2) * d(3, 0)) +
         d(1, 2) * (d(2, 0) * d(3, 1) - d(2, 1) * d(3, 0));
}

std::vector<T> cube_tets() {
  std::vector<T> t = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  const auto p = cube_points();
  for (auto& k : t)
    if (orient(p, k) < 0) std::swap(k[2], k[3]);
  return t;
}

// MEDIT text; `coords` lets a case write a coordinate verbatim (e.g. "nan").
std::string medit(const std::vector<P>& p, const std::vector<T>& t, const std::string& replace_first_x = "") {
  std::ostringstream os;
  os << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << p.size() << "\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i == 0 && !replace_first_x.empty()) os << replace_first_x;
    else os << p[i][0];
    os << " " << p[i][1] << " " << p[i][2] << " 0\n";
  }
  os << "Tetrahedra\n" << t.size() << "\n";
  for (const auto& k : t) os << k[0] + 1 << " " << k[1] + 1 << " " << k[2] + 1 << " " << k[3] + 1 << " 1\n";
  os << "End\n";
  return os.str();
}

struct Case {
  std::string what, file, content, extra;
  std::vector<std::string> message;
};

void run_case(const Case& c) {
  SCOPED_TRACE(c.what);
  TempDir dir;
  const std::string input = write_temp_file(dir, c.file, c.content);
  const std::string out = dir.file("out");
  BadRun r{"field " + input + " " + c.extra + " -q -o " + out, 3, c.message, {input}, out};
  r.message.push_back(input);
  expect_clean_failure(kCli, r, dir, c.what);
}

}  // namespace

TEST(CliBadInput3D, ZeroVolumeAndRepeatedVertexTets) {
  auto t = cube_tets();
  t.push_back({0, 1, 2, 3});  // the cube's bottom face: flat
  run_case({"flat tet", "flat.mesh", medit(cube_points(), t), "", {"tet 6 has zero volume"}});
  t = cube_tets();
  t[2] = {0, 2, 2, 7};
  run_case({"repeated vertex", "rep.mesh", medit(cube_points(), t), "", {"tet 2 repeats a vertex"}});
}

TEST(CliBadInput3D, NonManifoldAndOverlappingTets) {
  auto p = cube_points();
  p.push_back({0.5, 0.3, -1});
  p.push_back({0.5, 0.3, -2});
  auto t = cube_tets();
  t.push_back({0, 3, 1, 8});
  t.push_back({0, 3, 1, 9});  // a third tet on face (0, 1, 3)
  run_case({"face in three tets", "nonmanifold.mesh", medit(p, t), "", {"non-manifold face", "0, 1 and 3"}});
  p = cube_points();
  p.push_back({0.6, 0.3, 0.5});  // inside the cube, on the cube tet's side of face (0, 1, 3)
  t = cube_tets();
  T extra{0, 1, 3, 8};
  if (orient(p, extra) < 0) std::swap(extra[2], extra[3]);
  t.push_back(extra);
  run_case({"overlapping tets", "overlap.mesh", medit(p, t), "", {"overlap"}});
}

TEST(CliBadInput3D, DuplicateVertices) {
  auto p = cube_points();
  p.push_back(p[7]);  // a copy of the far corner, used by one tet
  auto t = cube_tets();
  for (int& v : t[5])
    if (v == 7) v = 8;
  run_case({"duplicate vertex", "dup.mesh", medit(p, t), "", {"duplicate vertices", "points 7 and 8"}});
}

TEST(CliBadInput3D, IndicesAndCoordinates) {
  auto t = cube_tets();
  t[1][3] = 19;
  run_case({"index out of range", "range.mesh", medit(cube_points(), t), "", {"line 16", "vertex index 20 out of range"}});
  run_case({"nan coordinate", "nan.mesh", medit(cube_points(), cube_tets(), "nan"), "", {"line 5", "non-finite"}});
  run_case({"VTK tet with three points", "tet3.vtk",
            "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n"
            "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n",
            "", {"line 10", "cell 0 of type 10 has 3 points, expected 4"}});
  run_case({"msh tet on an unknown node", "bad.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
            "$Elements\n1\n1 4 2 0 1 1 2 3 9\n$EndElements\n",
            "", {}});
}

// Volume cells other than tets (a prism layer, hexahedra) are refused whole, beside
// tets or alone, by the field and hex commands: no field on the tets with holes where
// the other cells were, nor on the boundary faces of a prism mesh.
TEST(CliBadInput3D, VolumeCellsOtherThanTetsAreRefused) {
  auto p = cube_points();
  for (int v = 0; v < 4; ++v) p.push_back({p[v][0], p[v][1], -1.0});  // 8..11: a slab under the cube
  std::ostringstream hex;
  hex << "Hexahedra\n1\n9 10 12 11 1 2 4 3 1\n";
  std::string mixed = medit(p, cube_tets());
  mixed.insert(mixed.rfind("End"), hex.str());
  run_case({"tets and a hexahedron", "mixed.mesh", mixed, "", {"1 volume elements are not tetrahedra", "beside 6 tetrahedra"}});
  const std::string geo = "Point(1) = {0,0,0,0.5}; Point(2) = {1,0,0,0.5}; Point(3) = {1,1,0,0.5}; Point(4) = {0,1,0,0.5};\n"
                          "Line(1) = {1,2}; Line(2) = {2,3}; Line(3) = {3,4}; Line(4) = {4,1};\n"
                          "Curve Loop(1) = {1,2,3,4}; Plane Surface(1) = {1};\n"
                          "Extrude {0,0,0.5} { Surface{1}; Layers{2}; Recombine; }\n";
  run_case({"a prism mesh", "prisms.geo", geo, "", {"volume elements are not tetrahedra", "only tetrahedral meshes"}});
  TempDir dir;
  const std::string input = write_temp_file(dir, "prisms.geo", geo);
  const std::string out = dir.file("out_hex");
  expect_clean_failure(kCli, {"hex " + input + " -q -o " + out, 3, {input, "not tetrahedra"}, {input}, out}, dir, "hex");
}

TEST(CliBadInput3D, Constraints) {
  TempDir dir;
  const std::string mesh = write_temp_file(dir, "cube.mesh", medit(cube_points(), cube_tets()));
  const std::string out = dir.file("out");
  struct C { std::string what, text; std::vector<std::string> message; };
  for (const C& c : {C{"two numbers", "0 1 0\n", {"line 1", "3, 6 or 9 numbers"}},
                     C{"malformed number", "0 1 0 zero\n", {"line 1", "'zero' is not a number"}},
                     C{"out of range", "# c\n6 1 0 0\n", {"line 2", "facet id 6 out of range", "6 tets"}},
                     C{"zero vector", "0 0 0 0\n", {"line 1", "tet 0", "zero vector"}},
                     C{"parallel", "1 1 0 0 2 0 0\n", {"line 1", "tet 1", "parallel"}},
                     C{"coplanar", "2 1 0 0 0 1 0 1 1 0\n", {"line 1", "tet 2", "linearly dependent"}},
                     C{"twice", "3 1 0 0\n3 0 1 0\n", {"line 2", "tet 3 is constrained twice"}},
                     C{"infinite", "4 inf 0 0\n", {"line 1", "not finite"}}}) {
    const std::string cf = write_temp_file(dir, "c3.txt", c.text);
    BadRun r{"field " + mesh + " --constraints " + cf + " -q -o " + out, 3, c.message, {mesh, cf}, out};
    r.message.push_back(cf);
    expect_clean_failure(kCli, r, dir, "3D constraints: " + c.what);
  }
}

TEST(CliBadInput3D, OptionsOutOfRange) {
  TempDir dir;
  const std::string mesh = write_temp_file(dir, "cube.mesh", medit(cube_points(), cube_tets()));
  const std::string out = dir.file("out");
  for (const std::string& o : {"--lambda -0.5", "--tau 0", "--boundary-weight -3", "--continuation -0.1", "--dim 1"}) {
    expect_clean_failure(kCli, {"field " + mesh + " " + o + " -q -o " + out, 2, {o.substr(2, o.find(' ') - 2).substr(0, 3)}, {mesh}, out},
                         dir, "3D option " + o);
  }
}

// The documented policy: inverted tets are reoriented, with a warning on stderr and
// their count in report.json; the field is computed as for the oriented mesh.
TEST(CliBadInput3D, InvertedTetsAreReorientedWithAWarning) {
  TempDir dir;
  auto t = cube_tets();
  std::swap(t[1][2], t[1][3]);
  std::swap(t[4][0], t[4][1]);
  const std::string input = write_temp_file(dir, "inverted.mesh", medit(cube_points(), t));
  const std::string before = skewframe::test::read_bytes(input);
  const std::string out = dir.file("out");
  const auto r = skewframe::test::run_cli(kCli, "field " + input + " --max-iterations 20 -o " + out, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: 2 inverted tetrahedra were reoriented"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(skewframe::test::read_bytes(out + "/report.json"));
  EXPECT_EQ(j["reoriented_tets"], 2);
  EXPECT_EQ(skewframe::test::read_bytes(input), before);
  // The same mesh written consistently gives the same field.
  const std::string good = write_temp_file(dir, "good.mesh", medit(cube_points(), cube_tets()));
  const auto g = skewframe::test::run_cli(kCli, "field " + good + " --max-iterations 20 -q -o " + dir.file("out2"), dir);
  ASSERT_EQ(g.code, 0) << g.err;
  auto body = [](const std::string& txt) { return txt.substr(txt.find("# tets:")); };  // past the mesh name
  EXPECT_EQ(body(skewframe::test::read_bytes(out + "/field.txt")),
            body(skewframe::test::read_bytes(dir.file("out2") + "/field.txt")));
}
