// Tests of the mesh readers: each format read from small literal files (exact counts,
// coordinates, tags), error messages (file name + problem, one line), robustness of the
// hand-written parsers on mutated input, gmsh quirks (quiet, state kept), and the test
// domains of tests/support.
#include <gmsh.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <filesystem>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <sstream>

#include "skewframe/core/errors.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/read_mesh.h"
#include "support/test_domains.h"

namespace skewframe {
namespace {

using test::TempDir;
using test::write_temp_file;

// Runs `f`, expects an InputError whose one-line message contains every piece.
void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& pieces) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const std::string& p : pieces) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

void expect_point(const RawMesh& m, int i, double x, double y, double z) {
  ASSERT_LT(i, static_cast<int>(m.points.size()));
  EXPECT_DOUBLE_EQ(m.points[i].x(), x);
  EXPECT_DOUBLE_EQ(m.points[i].y(), y);
  EXPECT_DOUBLE_EQ(m.points[i].z(), z);
}

// Every element refers to existing points and the tag vectors are empty or parallel.
void expect_consistent(const RawMesh& m) {
  const int n = static_cast<int>(m.points.size());
  auto ok = [n](int v) { return v >= 0 && v < n; };
  for (const Tri& t : m.triangles) for (int v : t) ASSERT_TRUE(ok(v));
  for (const Tet& t : m.tets) for (int v : t) ASSERT_TRUE(ok(v));
  for (const Seg& s : m.lines) for (int v : s) ASSERT_TRUE(ok(v));
  for (int v : m.corners) ASSERT_TRUE(ok(v));
  for (const Vec3& p : m.points) ASSERT_TRUE(p.allFinite());
  ASSERT_TRUE(m.triangle_tags.empty() || m.triangle_tags.size() == m.triangles.size());
  ASSERT_TRUE(m.line_tags.empty() || m.line_tags.size() == m.lines.size());
}

class ReadersTest : public ::testing::Test {
 protected:
  std::string file(const std::string& name, const std::string& content) {
    return write_temp_file(dir_, name, content);
  }
  TempDir dir_;
};

// ---------------------------------------------------------------- OBJ

TEST_F(ReadersTest, ObjVerticesFacesLinesAndIndexForms) {
  const std::string path = file("a.obj",
                                "# comment\n"
                                "o thing\n"
                                "v 0 0 0\n"
                                "v 1 0 0 1.0\n"  // w ignored
                                "v 1 1\n"        // 2D vertex: z = 0
                                "v 0 1 0.5 # trailing comment\n"
                                "vt 0.5 0.5\n"
                                "vn 0 0 1\n"
                                "f 1 2 3\n"
                                "f 1/1 3/1 4/1\n"
                                "f 1//1 2//1 4//1\n"
                                "f -4/1/1 -3/1/1 -1/1/1\n"  // relative: 1 2 4
                                "f 1 2 3 4\n"               // quad: two triangles, diagonal 1-3 (the shorter)
                                "l 1 2 3\n"
                                "p 4\n");
  const RawMesh m = read_mesh(path);
  EXPECT_EQ(m.source, path);
  ASSERT_EQ(m.points.size(), 4u);
  expect_point(m, 1, 1, 0, 0);
  expect_point(m, 2, 1, 1, 0);
  expect_point(m, 3, 0, 1, 0.5);
  ASSERT_EQ(m.triangles.size(), 6u);
  EXPECT_EQ(m.triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 3}));
  EXPECT_EQ(m.triangles[2], (Tri{0, 1, 3}));
  EXPECT_EQ(m.triangles[3], (Tri{0, 1, 3}));
  EXPECT_EQ(m.triangles[4], (Tri{0, 1, 2}));
  EXPECT_EQ(m.triangles[5], (Tri{0, 2, 3}));
  EXPECT_EQ(m.split_polygons, 1u);
  EXPECT_EQ(m.ignored_elements, 0u);
  ASSERT_EQ(m.lines.size(), 2u);
  EXPECT_EQ(m.lines[1], (Seg{1, 2}));
  EXPECT_EQ(m.corners, std::vector<int>{3});
  EXPECT_TRUE(m.triangle_tags.empty());
}

TEST_F(ReadersTest, ObjErrorsNameFileLineAndProblem) {
  expect_input_error([&] { read_mesh(file("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")); },
                     {"r.obj", "line 4", "out of range"});
  expect_input_error([&] { read_mesh(file("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")); },
                     {"z.obj", "line 4", "out of range"});
  expect_input_error([&] { read_mesh(file("neg.obj", "v 0 0 0\nf -1 -2 -3\n")); },
                     {"neg.obj", "line 2", "out of range"});
  expect_input_error([&] { read_mesh(file("nan.obj", "v 0 0 0\nv nan 0 0\n")); },
                     {"nan.obj", "line 2", "NaN"});
  expect_input_error([&] { read_mesh(file("inf.obj", "v 0 0 inf\n")); }, {"inf.obj", "line 1", "non-finite"});
  expect_input_error([&] { read_mesh(file("short.obj", "v 0\n")); }, {"short.obj", "line 1", "fewer than 2"});
  expect_input_error([&] { read_mesh(file("bad.obj", "v 0 zero 0\n")); }, {"bad.obj", "line 1", "expected a number"});
  expect_input_error([&] { read_mesh(file("f2.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")); },
                     {"f2.obj", "line 3", "fewer than 3"});
}

// ---------------------------------------------------------------- OFF

TEST_F(ReadersTest, OffTrianglesKeptQuadsSplit) {
  const RawMesh m = read_mesh(file("a.off",
                                   "OFF\n"
                                   "# a square split in two, plus a quad on top\n"
                                   "5 3 0\n"
                                   "0 0 0\n"
                                   "1 0 0\n"
                                   "1 1 0\n"
                                   "0 1 0\n"
                                   "0.5 0.5 2.5\n"
                                   "3 0 1 2\n"
                                   "3 0 2 3 255 0 0\n"  // face colour ignored
                                   "4 0 1 2 3\n"));
  ASSERT_EQ(m.points.size(), 5u);
  expect_point(m, 4, 0.5, 0.5, 2.5);
  ASSERT_EQ(m.triangles.size(), 4u);  // the quad split along 0-2
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 3}));
  EXPECT_EQ(m.triangles[2], (Tri{0, 1, 2}));
  EXPECT_EQ(m.triangles[3], (Tri{0, 2, 3}));
  EXPECT_EQ(m.split_polygons, 1u);
  EXPECT_EQ(m.ignored_elements, 0u);
}

TEST_F(ReadersTest, OffVariantsWithPerVertexData) {
  // COFF: a colour after each vertex; counts on the header line; no trailing newline.
  const RawMesh c = read_mesh(file("c.off", "COFF 3 1 0\n0 0 0 1 0 0 1\n2 0 0 0 1 0 1\n0 2 0 0 0 1 1\n3 0 1 2"));
  ASSERT_EQ(c.points.size(), 3u);
  expect_point(c, 1, 2, 0, 0);
  EXPECT_EQ(c.triangles.size(), 1u);
  // NOFF: a normal after each vertex.
  const RawMesh n = read_mesh(file("n.OFF", "NOFF\n3 1 3\n0 0 1 0 0 1\n1 0 1 0 0 1\n0 1 1 0 0 1\n3 2 1 0\n"));
  EXPECT_EQ(n.triangles.size(), 1u);
  EXPECT_EQ(n.triangles[0], (Tri{2, 1, 0}));
  expect_point(n, 2, 0, 1, 1);
}

TEST_F(ReadersTest, OffErrorsNameFileLineAndProblem) {
  expect_input_error([&] { read_mesh(file("t.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n")); },
                     {"t.off", "truncated"});
  expect_input_error([&] { read_mesh(file("neg.off", "OFF\n-3 1 0\n")); }, {"neg.off", "line 2", "negative"});
  expect_input_error([&] { read_mesh(file("huge.off", "OFF\n1000000000000 1 0\n0 0 0\n")); },
                     {"huge.off", "line 2", "truncated"});
  expect_input_error([&] { read_mesh(file("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")); },
                     {"r.off", "line 6", "out of range"});
  expect_input_error([&] { read_mesh(file("nan.off", "OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n")); },
                     {"nan.off", "line 4", "NaN"});
  expect_input_error([&] { read_mesh(file("h.off", "PLY\n3 1 0\n")); }, {"h.off", "line 1", "not an OFF file"});
  expect_input_error([&] { read_mesh(file("4.off", "4OFF\n3 1 0\n")); }, {"4.off", "unsupported"});
  expect_input_error([&] { read_mesh(file("fs.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0 1 2 3\n")); },
                     {"fs.off", "line 6", "bad face size"});
}

// ---------------------------------------------------------------- MEDIT

TEST_F(ReadersTest, Medit2DWithReferences) {
  const RawMesh m = read_mesh(file("a.mesh",
                                   "MeshVersionFormatted 2\n"
                                   "Dimension\n2\n"
                                   "Vertices\n4\n"
                                   "0 0 1\n1 0 1\n1 1 2\n0 1 2\n"
                                   "# comment line\n"
                                   "Edges 2\n1 2 10\n2 3 11\n"
                                   "Triangles 2\n1 2 3 7\n1 3 4 8\n"
                                   "Quadrilaterals 1\n1 2 3 4 0\n"
                                   "Corners 2\n1 3\n"
                                   "RequiredVertices 1\n2\n"
                                   "Ridges 1\n1\n"
                                   "End\n"));
  ASSERT_EQ(m.points.size(), 4u);
  expect_point(m, 2, 1, 1, 0);
  ASSERT_EQ(m.triangles.size(), 4u);  // the quadrilateral split in two, its reference kept
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 3}));
  EXPECT_EQ(m.triangles[3], (Tri{0, 2, 3}));
  EXPECT_EQ(m.triangle_tags, (std::vector<int>{7, 8, 0, 0}));
  EXPECT_EQ(m.split_polygons, 1u);
  ASSERT_EQ(m.lines.size(), 2u);
  EXPECT_EQ(m.lines[1], (Seg{1, 2}));
  EXPECT_EQ(m.line_tags, (std::vector<int>{10, 11}));
  EXPECT_EQ(m.corners, (std::vector<int>{0, 2}));
  EXPECT_EQ(m.ignored_elements, 0u);
}

TEST_F(ReadersTest, Medit3DTetsAndIgnoredHexes) {
  const RawMesh m = read_mesh(file("b.MESH",
                                   "MeshVersionFormatted 1\nDimension 3\n"
                                   "Vertices 5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 1 1 0\n"
                                   "Tetrahedra 2\n1 2 3 4 1\n2 3 4 5 1\n"
                                   "Hexahedra 1\n1 2 3 4 5 1 2 3 0\n"
                                   "Prisms 1\n1 2 3 4 5 1 0\n"
                                   "End\n"));
  ASSERT_EQ(m.points.size(), 5u);
  expect_point(m, 4, 1, 1, 1);
  ASSERT_EQ(m.tets.size(), 2u);
  EXPECT_EQ(m.tets[1], (Tet{1, 2, 3, 4}));
  EXPECT_EQ(m.ignored_volumes, 2u);
  EXPECT_EQ(m.ignored_elements, 0u);
  EXPECT_TRUE(m.triangles.empty());
}

TEST_F(ReadersTest, MeditErrorsNameFileLineAndProblem) {
  const std::string head = "MeshVersionFormatted 2\nDimension 2\nVertices 3\n0 0 0\n1 0 0\n0 1 0\n";
  expect_input_error([&] { read_mesh(file("r.mesh", head + "Triangles 1\n1 2 4 0\nEnd\n")); },
                     {"r.mesh", "line 8", "out of range"});
  expect_input_error([&] { read_mesh(file("n.mesh", head + "Triangles -1\nEnd\n")); },
                     {"n.mesh", "line 7", "negative"});
  expect_input_error([&] { read_mesh(file("t.mesh", head + "Triangles 2\n1 2 3 0\n")); },
                     {"t.mesh", "truncated"});
  expect_input_error([&] { read_mesh(file("nan.mesh", "Dimension 2\nVertices 1\nnan 0 0\n")); },
                     {"nan.mesh", "line 3", "NaN"});
  expect_input_error([&] { read_mesh(file("d.mesh", "Dimension 4\n")); }, {"d.mesh", "line 1", "Dimension"});
  expect_input_error([&] { read_mesh(file("nd.mesh", "Vertices 1\n0 0 0 0\n")); }, {"nd.mesh", "Dimension"});
}

// ---------------------------------------------------------------- VTK

constexpr const char* kVtkMixed =
    "# vtk DataFile Version 3.0\n"
    "mixed cells\n"
    "ASCII\n"
    "DATASET UNSTRUCTURED_GRID\n"
    "POINTS 5 double\n"
    "0 0 0  1 0 0  1 1 0\n"
    "0 1 0  0.5 0.5 1\n"
    "CELLS 7 27\n"
    "1 4\n"           // vertex
    "2 0 1\n"         // line
    "3 0 1 2\n"       // triangle
    "3 0 2 3\n"       // triangle
    "4 0 1 2 3\n"     // quad: two triangles
    "4 0 1 2 4\n"     // tetra
    "3 0 1 2\n"       // polyline: two segments
    "CELL_TYPES 7\n"
    "1 3 5 5 9 10 4\n"
    "CELL_DATA 7\n"
    "SCALARS id int 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6\n";

TEST_F(ReadersTest, VtkAsciiMixedCells) {
  const RawMesh m = read_mesh(file("mixed.vtk", kVtkMixed));
  ASSERT_EQ(m.points.size(), 5u);
  expect_point(m, 4, 0.5, 0.5, 1);
  EXPECT_EQ(m.corners, std::vector<int>{4});
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 3}));
  EXPECT_EQ(m.triangles[3], (Tri{0, 2, 3}));
  ASSERT_EQ(m.tets.size(), 1u);
  EXPECT_EQ(m.tets[0], (Tet{0, 1, 2, 4}));
  ASSERT_EQ(m.lines.size(), 3u);
  EXPECT_EQ(m.lines[2], (Seg{1, 2}));
  EXPECT_EQ(m.split_polygons, 1u);
  EXPECT_EQ(m.ignored_elements, 0u);
}

TEST_F(ReadersTest, VtkPolydataWithFieldAndMetadata) {
  const RawMesh m = read_mesh(file("poly.vtk",
                                   "# vtk DataFile Version 4.2\n"
                                   "polydata\n"
                                   "ASCII\n"
                                   "DATASET POLYDATA\n"
                                   "FIELD FieldData 1\nTIME 1 1 double\n0.5\n"
                                   "POINTS 4 float\n0 0 0 2 0 0 2 2 0 0 2 0\n"
                                   "METADATA\nINFORMATION 0\n\n"
                                   "VERTICES 1 2\n1 3\n"
                                   "LINES 1 4\n3 0 1 2\n"
                                   "POLYGONS 2 9\n3 0 1 2\n4 0 1 2 3\n"
                                   "POINT_DATA 4\nSCALARS s float\nLOOKUP_TABLE default\n1 2 3 4\n"));
  ASSERT_EQ(m.points.size(), 4u);
  expect_point(m, 2, 2, 2, 0);
  EXPECT_EQ(m.corners, std::vector<int>{3});
  EXPECT_EQ(m.lines.size(), 2u);
  ASSERT_EQ(m.triangles.size(), 3u);  // the 4-gon split in two
  EXPECT_EQ(m.split_polygons, 1u);
  EXPECT_EQ(m.ignored_elements, 0u);
}

TEST_F(ReadersTest, Vtk51OffsetsConnectivity) {
  const RawMesh m = read_mesh(file("new.vtk",
                                   "# vtk DataFile Version 5.1\n"
                                   "vtk output\n"
                                   "ASCII\n"
                                   "DATASET UNSTRUCTURED_GRID\n"
                                   "POINTS 4 float\n0 0 0 1 0 0 1 1 0 0 1 0\n"
                                   "CELLS 4 8\n"
                                   "OFFSETS vtktypeint64\n0 3 6 8\n"
                                   "CONNECTIVITY vtktypeint64\n0 1 2 0 2 3 3 0\n"
                                   "CELL_TYPES 3\n5\n5\n3\n"));
  EXPECT_EQ(m.triangles.size(), 2u);
  ASSERT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.lines[0], (Seg{3, 0}));
}

// Big-endian binary writers for the VTK tests.
void put32(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>(v >> (8 * i)));
}
void put64(std::string& s, std::uint64_t v) {
  for (int i = 7; i >= 0; --i) s.push_back(static_cast<char>(v >> (8 * i)));
}
void put_float(std::string& s, float f) { put32(s, std::bit_cast<std::uint32_t>(f)); }
void put_double(std::string& s, double d) { put64(s, std::bit_cast<std::uint64_t>(d)); }

// Points 0..3 of a unit square with one odd x (bytes 0x0a: newlines inside the data).
const float kOddX = std::bit_cast<float>(0x410A0A0Au);

std::string binary_vtk(bool doubles, const std::vector<std::uint32_t>& cells, std::size_t ncells,
                       const std::vector<std::uint32_t>& types) {
  std::string s = "# vtk DataFile Version 3.0\nbinary\nBINARY\nDATASET UNSTRUCTURED_GRID\n";
  s += doubles ? "POINTS 4 double\n" : "POINTS 4 float\n";
  const double xyz[4][3] = {{0, 0, 0}, {kOddX, 0, 0}, {1, 1, 0}, {0, 1, 0.25}};
  for (const auto& p : xyz)
    for (double c : p) doubles ? put_double(s, c) : put_float(s, static_cast<float>(c));
  s += "\nCELLS " + std::to_string(ncells) + " " + std::to_string(cells.size()) + "\n";
  for (std::uint32_t v : cells) put32(s, v);
  s += "\nCELL_TYPES " + std::to_string(types.size()) + "\n";
  for (std::uint32_t v : types) put32(s, v);
  s += "\nCELL_DATA 3\nSCALARS a int 1\nLOOKUP_TABLE default\n";
  put32(s, 7);
  return s;
}

TEST_F(ReadersTest, VtkBinaryBigEndianFloatAndDouble) {
  for (bool doubles : {false, true}) {
    const std::vector<std::uint32_t> cells = {3, 0, 1, 2, 2, 0, 3, 4, 0, 1, 2, 3};
    const RawMesh m = read_mesh(file("bin.vtk", binary_vtk(doubles, cells, 3, {5, 3, 9})));
    ASSERT_EQ(m.points.size(), 4u);
    expect_point(m, 1, kOddX, 0, 0);
    expect_point(m, 3, 0, 1, 0.25);
    ASSERT_EQ(m.triangles.size(), 3u);  // the quad (type 9) split in two
    EXPECT_EQ(m.triangles[0], (Tri{0, 1, 2}));
    ASSERT_EQ(m.lines.size(), 1u);
    EXPECT_EQ(m.lines[0], (Seg{0, 3}));
    EXPECT_EQ(m.split_polygons, 1u);
    EXPECT_EQ(m.ignored_elements, 0u);
  }
}

TEST_F(ReadersTest, VtkBinary51Layout) {
  std::string s = "# vtk DataFile Version 5.1\nbinary\nBINARY\nDATASET POLYDATA\nPOINTS 3 float\n";
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put_float(s, c);
  s += "\nPOLYGONS 2 3\nOFFSETS vtktypeint64\n";
  for (std::uint64_t o : {0, 3}) put64(s, o);
  s += "\nCONNECTIVITY vtktypeint64\n";
  for (std::uint64_t c : {0, 1, 2}) put64(s, c);
  s += "\n";
  const RawMesh m = read_mesh(file("b51.vtk", s));
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.triangles[0], (Tri{0, 1, 2}));
}

TEST_F(ReadersTest, VtkErrorsNameFileLineAndProblem) {
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  const std::string pts = "POINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  expect_input_error([&] { read_mesh(file("r.vtk", head + pts + "CELLS 1 4\n3 0 1 3\nCELL_TYPES 1\n5\n")); },
                     {"r.vtk", "line 8", "out of range"});
  expect_input_error([&] { read_mesh(file("nan.vtk", head + "POINTS 1 float\n0 nan 0\n")); },
                     {"nan.vtk", "line 6", "NaN"});
  expect_input_error([&] { read_mesh(file("neg.vtk", head + "POINTS -2 float\n")); },
                     {"neg.vtk", "line 5", "negative"});
  expect_input_error([&] { read_mesh(file("t.vtk", head + "POINTS 3 float\n0 0 0 1 0 0\n")); },
                     {"t.vtk", "truncated"});
  expect_input_error([&] { read_mesh(file("ct.vtk", head + pts + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 2\n5 5\n")); },
                     {"ct.vtk", "line 9", "CELL_TYPES count"});
  expect_input_error([&] { read_mesh(file("tt.vtk", head + pts + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n")); },
                     {"tt.vtk", "line 10", "expected 4"});
  expect_input_error([&] { read_mesh(file("sz.vtk", head + pts + "CELLS 1 5\n3 0 1 2 2\nCELL_TYPES 1\n5\n")); },
                     {"sz.vtk", "entries"});
  expect_input_error([&] {
    read_mesh(file("sp.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n"));
  }, {"sp.vtk", "line 4", "unsupported DATASET"});
  expect_input_error([&] { read_mesh(file("hd.vtk", "hello\n")); }, {"hd.vtk", "line 1", "not a legacy VTK"});

  // Binary: NaN coordinate, truncated data, point index out of range.
  std::string s = binary_vtk(false, {3, 0, 1, 2}, 1, {5});
  const std::size_t at = s.find("POINTS 4 float\n") + 15;
  std::string nan = s;
  nan.replace(at + 4, 4, "\x7f\xc0\x00\x00", 4);
  expect_input_error([&] { read_mesh(file("bnan.vtk", nan)); }, {"bnan.vtk", "line 5", "NaN"});
  expect_input_error([&] { read_mesh(file("btr.vtk", s.substr(0, at + 20))); }, {"btr.vtk", "truncated"});
  expect_input_error([&] { read_mesh(file("bidx.vtk", binary_vtk(false, {3, 0, 1, 4}, 1, {5}))); },
                     {"bidx.vtk", "out of range"});
}

// ---------------------------------------------------------------- gmsh .msh / .geo

constexpr const char* kMsh22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$Nodes\n5\n10 0 0 0\n20 1 0 0\n30 1 1 0\n40 0 1 0\n50 2 0.5 0.75\n$EndNodes\n"
    "$Elements\n6\n"
    "1 15 2 0 1 10\n"         // point
    "2 1 2 0 7 10 20\n"       // line on curve 7
    "3 2 2 0 3 10 20 30\n"    // triangles on surfaces 3 and 4
    "4 2 2 0 4 10 30 40\n"
    "5 3 2 0 5 10 20 50 30\n" // quad on surface 5: two triangles
    "6 4 2 0 6 10 20 30 50\n" // tet
    "$EndElements\n";

TEST_F(ReadersTest, Msh22AsciiSparseNodeTags) {
  const RawMesh m = read_mesh(file("a.msh", kMsh22));
  ASSERT_EQ(m.points.size(), 5u);
  // Node tags map to the order of the points: check through the elements.
  ASSERT_EQ(m.triangles.size(), 4u);
  std::vector<int> tags = m.triangle_tags;
  std::sort(tags.begin(), tags.end());
  EXPECT_EQ(tags, (std::vector<int>{3, 4, 5, 5}));
  EXPECT_EQ(m.split_polygons, 1u);
  for (std::size_t t = 0; t < 4; ++t) {
    const Tri& tri = m.triangles[t];
    const Vec3 c = m.points[tri[2]];
    if (m.triangle_tags[t] == 3) EXPECT_EQ(c, Vec3(1, 1, 0));
    else if (m.triangle_tags[t] == 4) EXPECT_EQ(c, Vec3(0, 1, 0));
  }
  ASSERT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.line_tags, std::vector<int>{7});
  EXPECT_EQ(m.points[m.lines[0][1]], Vec3(1, 0, 0));
  ASSERT_EQ(m.corners.size(), 1u);
  EXPECT_EQ(m.points[m.corners[0]], Vec3(0, 0, 0));
  ASSERT_EQ(m.tets.size(), 1u);
  EXPECT_EQ(m.points[m.tets[0][3]], Vec3(2, 0.5, 0.75));
  EXPECT_EQ(m.ignored_elements, 0u);
}

TEST_F(ReadersTest, Msh41Ascii) {
  const RawMesh m = read_mesh(file("b.msh",
                                   "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                                   "$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n"
                                   "$Elements\n1 2 1 2\n2 1 2 2\n1 1 2 3\n2 1 3 4\n$EndElements\n"));
  ASSERT_EQ(m.points.size(), 4u);
  expect_point(m, 2, 1, 1, 0);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[1], (Tri{0, 2, 3}));
  EXPECT_EQ(m.triangle_tags, (std::vector<int>{1, 1}));
}

constexpr const char* kSquareGeo =
    "Point(1) = {0, 0, 0, 0.25};\nPoint(2) = {1, 0, 0, 0.25};\n"
    "Point(3) = {1, 1, 0, 0.25};\nPoint(4) = {0, 1, 0, 0.25};\n"
    "Line(1) = {1, 2};\nLine(2) = {2, 3};\nLine(3) = {3, 4};\nLine(4) = {4, 1};\n"
    "Curve Loop(1) = {1, 2, 3, 4};\nPlane Surface(1) = {1};\n";

TEST_F(ReadersTest, MshVersionsAndBinaryWrittenByGmshAgree) {
  const std::string geo = file("sq.geo", kSquareGeo);
  const std::string v41 = dir_.file("v41.msh"), bin = dir_.file("bin.msh"), v22 = dir_.file("v22.msh");
  {
    GmshSession session;
    gmsh::open(geo);
    gmsh::model::mesh::generate(2);
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::write(v41);
    gmsh::option::setNumber("Mesh.Binary", 1);
    gmsh::write(bin);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
    gmsh::write(v22);
    EXPECT_TRUE(session.errors().empty());
  }
  std::ifstream in(bin, std::ios::binary);
  std::string head(12, '\0');
  in.read(head.data(), 12);
  EXPECT_EQ(head, "$MeshFormat\n");
  const RawMesh a = read_mesh(v41), b = read_mesh(bin), c = read_mesh(v22);
  ASSERT_GT(a.triangles.size(), 10u);
  for (const RawMesh* m : {&b, &c}) {
    ASSERT_EQ(m->points.size(), a.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_LT((m->points[i] - a.points[i]).norm(), 1e-15);
    EXPECT_EQ(m->triangles, a.triangles);
    EXPECT_EQ(m->lines, a.lines);
    EXPECT_EQ(m->corners.size(), 4u);
  }
  EXPECT_NEAR(test::total_area(b), 1.0, 1e-12);
}

// Every .msh version gmsh 4.8 writes and skewframe reads gives the same mesh: 1.0,
// 2.2 and 4.1 (ASCII and binary), 4.0 ASCII, and partitioned 2.2 and 4.1 files (extra
// element tags, partition entities). MSH 3 is refused with the way out.
TEST_F(ReadersTest, EveryMshVersionGmshWritesReadsAlike) {
  const std::string geo = file("sq.geo", kSquareGeo);
  struct Version {
    const char* name;
    double version;
    int binary;
    int partitions;
  };
  const Version versions[] = {{"v41", 4.1, 0, 0}, {"v1", 1.0, 0, 0},   {"v22", 2.2, 0, 0},   {"v22b", 2.2, 1, 0},
                              {"v40", 4.0, 0, 0}, {"v41b", 4.1, 1, 0}, {"v22p", 2.2, 0, 3}, {"v41p", 4.1, 1, 3},
                              {"v3", 3.0, 0, 0}};
  {
    GmshSession session;
    gmsh::open(geo);
    gmsh::model::mesh::generate(2);
    for (const Version& v : versions) {
      if (v.partitions > 0) gmsh::model::mesh::partition(v.partitions);
      gmsh::option::setNumber("Mesh.MshFileVersion", v.version);
      gmsh::option::setNumber("Mesh.Binary", v.binary);
      gmsh::write(dir_.file(std::string(v.name) + ".msh"));
      if (v.partitions > 0) gmsh::model::mesh::unpartition();
    }
  }
  const RawMesh ref = read_mesh(dir_.file("v41.msh"));
  ASSERT_GT(ref.triangles.size(), 10u);
  auto sorted = [](const RawMesh& m) {  // triangles as sorted point triples
    std::vector<std::array<double, 9>> t;
    for (const Tri& tri : m.triangles) {
      std::array<Vec3, 3> p = {m.points[tri[0]], m.points[tri[1]], m.points[tri[2]]};
      std::sort(p.begin(), p.end(), [](const Vec3& a, const Vec3& b) {
        return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
      });
      t.push_back({p[0].x(), p[0].y(), p[0].z(), p[1].x(), p[1].y(), p[1].z(), p[2].x(), p[2].y(), p[2].z()});
    }
    std::sort(t.begin(), t.end());
    return t;
  };
  for (const Version& v : versions) {
    const std::string path = dir_.file(std::string(v.name) + ".msh");
    SCOPED_TRACE(v.name);
    if (v.version == 3.0) {
      expect_input_error([&] { read_mesh(path); }, {"v3.msh: MSH 3 files are not read", "-format msh41"});
      continue;
    }
    const RawMesh m = read_mesh(path);
    EXPECT_EQ(m.points.size(), ref.points.size());
    EXPECT_EQ(m.triangles.size(), ref.triangles.size());
    EXPECT_NEAR(test::total_area(m), 1.0, 1e-12);
    if (v.partitions > 0) continue;  // partition interfaces add lines and points
    // ASCII files hold 16 significant digits, binary ones every bit.
    const auto a = sorted(m), b = sorted(ref);
    ASSERT_EQ(a.size(), b.size());
    double gap = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < 9; ++k) gap = std::max(gap, std::abs(a[i][k] - b[i][k]));
    EXPECT_LT(gap, 1e-14);
    EXPECT_EQ(m.lines.size(), ref.lines.size());
    EXPECT_EQ(m.corners.size(), 4u);
  }
}

// The checks before gmsh reads a .msh file (MshWalker): gmsh 4.8 trusts the counts and
// tags a file declares and reads or writes outside its arrays when they are wrong.
TEST_F(ReadersTest, MshFilesGmshWouldMisreadAreRefusedFirst) {
  const std::string head41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string tri_elements = "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n";
  // Node blocks holding fewer or more nodes than the header's total.
  expect_input_error([&] {
    read_mesh(file("few.msh", head41 + "$Nodes\n1 4 1 4\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n" + tri_elements));
  }, {"few.msh: line 12: $Nodes: the node blocks hold 3 nodes, the section declares 4"});
  expect_input_error([&] {
    read_mesh(file("many.msh", head41 + "$Nodes\n2 2 1 3\n2 1 0 2\n1\n2\n0 0 0\n1 0 0\n2 1 0 1\n3\n0 1 0\n$EndNodes\n" +
                                   tri_elements));
  }, {"many.msh: line 11: $Nodes: the node blocks hold more nodes than the 2 the section declares"});
  const std::string nodes3 = "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n";
  expect_input_error([&] {
    read_mesh(file("elems.msh", head41 + nodes3 + "$Elements\n2 1 1 2\n2 1 2 1\n1 1 2 3\n2 1 2 1\n2 1 2 3\n$EndElements\n"));
  }, {"elems.msh", "$Elements: the element blocks hold more elements than the 1 the section declares"});
  // Tags beyond gmsh's int lookups, unknown nodes, nodes across lines.
  expect_input_error([&] {
    read_mesh(file("big.msh", head41 + "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n2147483648\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n" +
                                  tri_elements));
  }, {"big.msh", "$Nodes: node tag 2147483648 out of range (0 to 2147483647)"});
  expect_input_error([&] {
    read_mesh(file("wrap.msh", head41 + nodes3 + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 4294967297\n$EndElements\n"));
  }, {"wrap.msh: line 17: $Elements: element 1 uses node 4294967297, which is not a node of the file"});
  expect_input_error([&] {  // gmsh's sscanf would read "2-3" as 2 and -3
    read_mesh(file("dash.msh", head41 + nodes3 + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2-3 3\n$EndElements\n"));
  }, {"dash.msh: line 17: $Elements: expected an unsigned integer (node tag), got '2-3'"});
  expect_input_error([&] {
    read_mesh(file("split.msh", head41 + nodes3 + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2\n3\n$EndElements\n"));
  }, {"split.msh", "element 1: expected its 3 node tags on its line"});
  // gmsh reads a second section over the first.
  expect_input_error([&] {
    read_mesh(file("twice.msh", head41 + nodes3 + nodes3 + tri_elements));
  }, {"twice.msh: 2 node sections ($Nodes), one expected"});
  // The header again (as gmsh writes it before appended views) is fine; another one is
  // not (gmsh's 2.x reader would switch format on the way).
  EXPECT_EQ(read_mesh(file("same_headers.msh", head41 + nodes3 + head41 + tri_elements)).triangles.size(), 1u);
  expect_input_error([&] {
    read_mesh(file("two_headers.msh", head41 + nodes3 + "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + tri_elements));
  }, {"two_headers.msh: line 14: a $MeshFormat header unlike the first one"});
  // 2.2: an element naming a node one past the last (gmsh 4.8 checks its node array
  // bound off by one and read past it: tests/io/fuzz_regressions/msh-heapread-*).
  expect_input_error([&] {
    read_mesh(file("past.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
                               "$Elements\n1\n1 2 2 0 1 1 2 4\n$EndElements\n"));
  }, {"past.msh: line 12: $Elements: element 1 uses node 4, which is not a node of the file"});
  // 2.2 partition tags: count, owner (positive), ghosts (negative); gmsh's own
  // partitioned files read (EveryMshVersionGmshWritesReadsAlike, v22p).
  const std::string v22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n";
  expect_input_error([&] { read_mesh(file("ghost0.msh", v22 + "$Elements\n1\n1 2 5 0 1 2 1 0 1 2 3\n$EndElements\n")); },
                     {"ghost0.msh: line 12: $Elements: element 1: ghost partition 0"});
  expect_input_error([&] { read_mesh(file("parent.msh", v22 + "$Elements\n1\n1 2 4 0 1 0 7 1 2 3\n$EndElements\n")); },
                     {"parent.msh: line 12: $Elements: element 1: 4 tags with a partition count of 0"});
  // 1.0: the element's node count must be its type's.
  expect_input_error([&] {
    read_mesh(file("v1.msh", "$NOD\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$ENDNOD\n$ELM\n1\n1 2 1 1 2 1 2\n$ENDELM\n"));
  }, {"v1.msh: line 9: $ELM: element 1 declares 2 nodes, its type has 3"});
  expect_input_error([&] { read_mesh(file("bin40.msh", std::string("$MeshFormat\n4 1 8\n\x01\0\0\0\n$EndMeshFormat\n", 36))); },
                     {"bin40.msh: binary MSH 4.0 files are not read"});
  expect_input_error([&] {
    read_mesh(file("type.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
                               "$Elements\n1\n1 999 2 0 1 1 2 3\n$EndElements\n"));
  }, {"type.msh: line 12: $Elements: unknown element type 999"});
  // Binary 2.2: an element block whose tags per element cannot fit in the file.
  std::string bin = std::string("$MeshFormat\n2.2 1 8\n") + std::string("\x01\0\0\0", 4) + "\n$EndMeshFormat\n$Nodes\n3\n";
  auto put = [&bin](const auto& v) { bin.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (int i = 1; i <= 3; ++i) {
    put(std::int32_t{i});
    for (double c : {double(i == 2), double(i == 3), 0.0}) put(c);
  }
  bin += "\n$EndNodes\n$Elements\n1\n";
  for (std::int32_t v : {2, 1, 1000000, 1, 7, 1, 2, 3}) put(v);  // type count tags; tag, one tag, nodes
  bin += "\n$EndElements\n";
  expect_input_error([&] { read_mesh(file("tags.msh", bin)); },
                     {"tags.msh: $Elements: 1000000 element tags declared, more than the rest of the file can hold"});
  // The same file with one tag reads.
  const std::size_t at = bin.find("$Elements\n1\n") + 12 + 8;
  const std::int32_t one = 1;
  std::memcpy(bin.data() + at, &one, 4);
  EXPECT_EQ(read_mesh(file("tags1.msh", bin)).triangles.size(), 1u);
}

// gmsh reads a private copy of a .msh file without its post-processing sections: a
// mesh carrying views reads as the mesh alone, gmsh's errors name the input file, and
// no copy is left behind.
TEST_F(ReadersTest, MshIsReadFromAPrivateCopyWithoutItsViews) {
  const std::string geo = file("sq.geo", kSquareGeo);
  const std::string plain = dir_.file("plain.msh"), views = dir_.file("views.msh");
  {
    GmshSession session;
    gmsh::open(geo);
    gmsh::model::mesh::generate(2);
    gmsh::write(plain);
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> tags, nodes;
    gmsh::model::mesh::getElements(types, tags, nodes, 2);
    ASSERT_FALSE(tags.empty());
    const int view = gmsh::view::add("u");
    std::vector<std::vector<double>> data(tags[0].size(), std::vector<double>{1.5});
    gmsh::view::addModelData(view, 0, "", "ElementData", tags[0], data);
    gmsh::view::write(view, views);  // the mesh and the view
  }
  std::ifstream in(views);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(text.find("$ElementData"), std::string::npos);
  const RawMesh a = read_mesh(plain), b = read_mesh(views);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(b.source, views);
  // An error of gmsh's own (an element block on an entity no node block made).
  const std::string bad = file("entity.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n"
                                             "0 0 0\n1 0 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 99 2 1\n1 1 2 3\n"
                                             "$EndElements\n");
  try {
    read_mesh(bad);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(bad + ": gmsh could not read it", 0), 0u) << msg;
    std::string rest = msg;  // no other .msh path (the private copy) in it
    for (std::size_t p = rest.find(bad); p != std::string::npos; p = rest.find(bad)) rest.erase(p, bad.size());
    EXPECT_EQ(rest.find(".msh"), std::string::npos) << msg;
  }
  // The copies go to TMPDIR: none is left there after reads that succeed or fail.
  TempDir tmp;
  const char* saved = std::getenv("TMPDIR");
  const std::string before = saved ? saved : "";
  setenv("TMPDIR", (tmp.path() / "missing").c_str(), 1);  // the copy is made there
  expect_input_error([&] { read_mesh(views); }, {"cannot create a temporary .msh file"});
  setenv("TMPDIR", tmp.path().c_str(), 1);
  read_mesh(views);
  EXPECT_THROW(read_mesh(bad), InputError);
  if (saved) setenv("TMPDIR", before.c_str(), 1);
  else unsetenv("TMPDIR");
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

// gmsh reads a .msh file that does not start as a mesh as a .geo script, which can run
// shell commands: such a file is refused before gmsh sees it.
TEST_F(ReadersTest, MshFileThatIsAScriptIsNotRun) {
  const std::string marker = dir_.file("ran");
  for (const std::string& prefix : {std::string(""), std::string("\n$MeshFormat\n")}) {
    const std::string script = prefix + "SystemCall \"touch " + marker + "\";\nPoint(1) = {0, 0, 0};\n";
    expect_input_error([&] { read_mesh(file("script.msh", script)); },
                       {"script.msh: not a gmsh mesh: the first line must be $MeshFormat"});
    EXPECT_FALSE(std::filesystem::exists(marker));
  }
}

// A $Comments section before the header is a mesh to gmsh too; a header that does not
// start its line is not.
TEST_F(ReadersTest, MshWithCommentsBeforeTheHeader) {
  const std::string body = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"
                           "$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n";
  EXPECT_EQ(read_mesh(file("c.msh", "$Comments\nwritten by hand\n$EndComments\n" + body)).triangles.size(), 1u);
  expect_input_error([&] { read_mesh(file("d.msh", "$Comments\nsee $MeshFormat below\n$EndComments\n" + body)); },
                     {"d.msh: line 2: $MeshFormat does not start its line"});
  expect_input_error([&] { read_mesh(file("e.msh", "$Comments\n$EndComments x $MeshFormat\n2.2 0 8\n")); },
                     {"e.msh: line 2: $MeshFormat does not start its line"});
}

// MSH 1.0 (gmsh's first format, still read): nodes and elements with their node count.
TEST_F(ReadersTest, Msh10Ascii) {
  const RawMesh m = read_mesh(file("v1.msh", "$NOD\n4\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n$ENDNOD\n$ELM\n3\n"
                                             "1 2 1 5 3 1 2 3\n2 2 1 5 3 1 3 4\n3 1 2 7 2 1 2\n$ENDELM\n"));
  ASSERT_EQ(m.points.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.points[m.triangles[1][2]], Vec3(0, 1, 0));
  EXPECT_EQ(m.triangle_tags, (std::vector<int>{5, 5}));
  ASSERT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.line_tags, std::vector<int>{7});
}

TEST_F(ReadersTest, GeoMeshedWithSizeOverride) {
  const std::string geo = file("sq.GEO", kSquareGeo);  // extension case does not matter
  const RawMesh base = read_mesh(geo);
  ReadOptions fine, coarse;
  fine.size = 0.05;
  coarse.size = 0.5;
  const RawMesh f = read_mesh(geo, fine), c = read_mesh(geo, coarse);
  EXPECT_GT(f.triangles.size(), 2 * base.triangles.size());
  EXPECT_LT(c.triangles.size(), base.triangles.size());  // coarser than the file's 0.25
  for (const RawMesh* m : {&base, &f, &c}) {
    expect_consistent(*m);
    EXPECT_NEAR(test::total_area(*m), 1.0, 1e-12);
    EXPECT_EQ(m->corners.size(), 4u);
    EXPECT_TRUE(m->tets.empty());
  }
  EXPECT_EQ(base.source, geo);
  // Entity tags: the surface for triangles, the curves for lines.
  EXPECT_EQ(base.triangle_tags, std::vector<int>(base.triangles.size(), 1));
  ASSERT_EQ(base.line_tags.size(), base.lines.size());
  for (int t : base.line_tags) EXPECT_TRUE(t >= 1 && t <= 4) << t;
  // Edge lengths near the requested size.
  double longest = 0;
  for (const Seg& s : f.lines) longest = std::max(longest, (f.points[s[0]] - f.points[s[1]]).norm());
  EXPECT_LT(longest, 0.05 * 1.01);
  EXPECT_GT(longest, 0.05 * 0.5);
}

TEST_F(ReadersTest, GeoIn3DGivesTets) {
  const std::string geo = file("box.geo", "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 2, 3};\n");
  ReadOptions opt;
  opt.dim = 3;
  opt.size = 0.5;
  const RawMesh m = read_mesh(geo, opt);
  expect_consistent(m);
  ASSERT_GT(m.tets.size(), 20u);
  double volume = 0;
  for (const Tet& t : m.tets)
    volume += std::abs((m.points[t[1]] - m.points[t[0]])
                           .cross(m.points[t[2]] - m.points[t[0]])
                           .dot(m.points[t[3]] - m.points[t[0]])) / 6;
  EXPECT_NEAR(volume, 6.0, 1e-9);
  EXPECT_GT(m.triangles.size(), 0u);  // the boundary
}

TEST_F(ReadersTest, StepFileMeshedThroughOpenCascade) {
  const std::string step = dir_.file("plate.step");
  {
    GmshSession session;
    gmsh::model::occ::addRectangle(0, 0, 0, 2, 1);
    gmsh::model::occ::synchronize();
    testing::internal::CaptureStdout();  // OpenCASCADE's STEP writer talks on stdout
    gmsh::write(step);
    testing::internal::GetCapturedStdout();
    ASSERT_TRUE(session.errors().empty());
  }
  ReadOptions opt;
  opt.size = 0.2;
  testing::internal::CaptureStdout();
  const RawMesh m = read_mesh(step, opt);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "");
  expect_consistent(m);
  EXPECT_GT(m.triangles.size(), 40u);
  EXPECT_NEAR(test::total_area(m), 2.0, 1e-9);
}

TEST_F(ReadersTest, MeshGeoSourceNamesTheSourceNotTheTempFile) {
  const RawMesh m = mesh_geo_source(kSquareGeo, ReadOptions{}, "my-square");
  EXPECT_EQ(m.source, "my-square");
  EXPECT_GT(m.triangles.size(), 10u);
  try {
    mesh_geo_source("Point(1) = {0, 0, 0};\nLine(1) = {1, 2, 3\n", ReadOptions{}, "broken-geo");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("broken-geo: gmsh could not read it", 0), 0u) << msg;
    EXPECT_EQ(msg.find("skewframe-"), std::string::npos) << msg;
  }
}

TEST_F(ReadersTest, GmshFailuresAreQuietInputErrorsAndLeaveGmshUsable) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  std::string rnd;
  std::mt19937 gen(3);
  for (int i = 0; i < 3000; ++i) rnd.push_back(static_cast<char>(gen()));
  expect_input_error([&] { read_mesh(file("garbage.msh", rnd)); }, {"garbage.msh", "not a gmsh mesh", "first line"});
  expect_input_error([&] { read_mesh(file("g.geo", rnd)); }, {"g.geo", "gmsh could not read it"});
  expect_input_error([&] {
    read_mesh(file("trunc.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 5 1 5\n2 1 0 5\n1\n2\n"));
  }, {"trunc.msh", "line 6: $Nodes: 5 nodes in a block declared", "truncated"});  // caught before gmsh
  expect_input_error([&] {
    read_mesh(file("idx.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
                              "$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 99\n$EndElements\n"));
  }, {"idx.msh", "line 12: $Elements: element 1 uses node 99, which is not a node of the file"});  // before gmsh
  expect_input_error([&] {
    read_mesh(file("nan.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 nan 0 0\n3 0 1 0\n"
                              "$EndNodes\n$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n"));
  }, {"nan.msh", "non-finite"});
  expect_input_error([&] { read_mesh(file("syntax.geo", "Point(1) = {0, 0, 0};\nPoint(2) = {1, 0, 0}\nLine(1) = {1, 2};\n")); },
                     {"syntax.geo", "gmsh could not read it", "syntax error"});
  // A self-intersecting outline: gmsh reads it but cannot mesh it.
  expect_input_error([&] {
    read_mesh(file("bowtie.geo", "Point(1) = {0, 0, 0};\nPoint(2) = {1, 0, 0};\nPoint(3) = {1, 1, 0};\n"
                                 "Point(4) = {0, 1, 0};\nLine(1) = {1, 3};\nLine(2) = {3, 2};\nLine(3) = {2, 4};\n"
                                 "Line(4) = {4, 1};\nCurve Loop(1) = {1, 2, 3, 4};\nPlane Surface(1) = {1};\n"));
  }, {"bowtie.geo", "gmsh could not mesh it"});
  expect_input_error([&] { read_mesh(file("e.msh", "")); }, {"e.msh", "empty"});
  expect_input_error([&] { read_mesh(file("g.step", rnd)); }, {"g.step", "gmsh could not read it"});
  expect_input_error([&] { read_mesh(file("g.brep", "not a brep\n")); }, {"g.brep", "gmsh could not read it"});
  expect_input_error([&] { read_mesh(file("g.IGES", "not an iges file\n")); }, {"g.IGES", "gmsh could not read it"});
  // After all that, gmsh still reads and meshes.
  const RawMesh ok = read_mesh(file("after.geo", kSquareGeo));
  EXPECT_GT(ok.triangles.size(), 10u);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST_F(ReadersTest, SecondOrderElementsKeepTheirCorners) {
  const RawMesh m = read_mesh(file("p2.msh",
                                   "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n6\n1 0 0 0\n2 2 0 0\n3 0 2 0\n"
                                   "4 1 0 0\n5 1 1 0\n6 0 1 0\n$EndNodes\n$Elements\n2\n"
                                   "1 9 2 0 1 1 2 3 4 5 6\n2 8 2 0 2 1 2 4\n$EndElements\n"));
  EXPECT_EQ(m.points.size(), 6u);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.points[m.triangles[0][1]], Vec3(2, 0, 0));
  EXPECT_EQ(m.points[m.triangles[0][2]], Vec3(0, 2, 0));
  ASSERT_EQ(m.lines.size(), 1u);
  EXPECT_EQ(m.points[m.lines[0][1]], Vec3(2, 0, 0));
}

TEST_F(ReadersTest, MshWithoutUsableElementsStillReturnsAMesh) {
  // One hexahedron (type 5): counted, not kept (the tet pipelines refuse the mesh).
  const RawMesh m = read_mesh(file("hex.msh",
                                   "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n"
                                   "5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n"
                                   "$EndNodes\n$Elements\n1\n1 5 2 0 1 1 2 3 4 5 6 7 8\n$EndElements\n"));
  EXPECT_EQ(m.points.size(), 8u);
  EXPECT_TRUE(m.triangles.empty());
  EXPECT_TRUE(m.tets.empty());
  EXPECT_EQ(m.ignored_volumes, 1u);
  EXPECT_EQ(m.ignored_elements, 0u);
}

// Quads and polygons become triangles that cover the face exactly once: the same area,
// every triangle turning the face's way (a non-convex quad has one valid diagonal, a
// convex one takes its shorter), whatever the format. Quad-dominant meshes from gmsh's
// recombination cover the domain.
namespace {
double signed_area_z(const RawMesh& m, const Tri& t) {
  const Vec3 a = m.points[t[0]], b = m.points[t[1]], c = m.points[t[2]];
  return 0.5 * (b - a).cross(c - a).z();
}
}  // namespace

TEST_F(ReadersTest, FacesOfMoreCornersAreSplitIntoTrianglesOfTheSameArea) {
  // A dart (reflex corner 4, area 1.5), a convex quad whose diagonal 2-4 is the shorter
  // (area 3.1), a regular pentagon (area 5/2 sin 72 deg).
  const RawMesh obj = read_mesh(file("faces.obj",
                                     "v 0 0 0\nv 2 1 0\nv 0 2 0\nv 0.5 1 0\n"
                                     "v 10 0 0\nv 13 0 0\nv 13.2 1 0\nv 10 1 0\n"
                                     "f 1 2 3 4\nf 5 6 7 8\n"));
  ASSERT_EQ(obj.triangles.size(), 4u);
  EXPECT_EQ(obj.split_polygons, 2u);
  for (const Tri& t : obj.triangles) EXPECT_GT(signed_area_z(obj, t), 0);
  EXPECT_NEAR(signed_area_z(obj, obj.triangles[0]) + signed_area_z(obj, obj.triangles[1]), 1.5, 1e-14);
  EXPECT_NEAR(signed_area_z(obj, obj.triangles[2]) + signed_area_z(obj, obj.triangles[3]), 3.1, 1e-14);
  EXPECT_EQ(obj.triangles[0], (Tri{1, 2, 3}));  // the dart along 2-4 (1-based)
  EXPECT_EQ(obj.triangles[2], (Tri{5, 6, 7}));  // the convex quad along 6-8

  std::ostringstream off;
  off << "OFF\n5 1 0\n";
  for (int k = 0; k < 5; ++k) off << std::cos(2 * M_PI * k / 5) << " " << std::sin(2 * M_PI * k / 5) << " 0\n";
  off << "5 0 1 2 3 4\n";
  const RawMesh pent = read_mesh(file("pent.off", off.str()));
  ASSERT_EQ(pent.triangles.size(), 3u);
  double area = 0;
  for (const Tri& t : pent.triangles) {
    EXPECT_GT(signed_area_z(pent, t), 0);
    area += signed_area_z(pent, t);
  }
  EXPECT_NEAR(area, 2.5 * std::sin(2 * M_PI / 5), 1e-6);

  // VTK: a pixel (corners in x-then-y order, not around), a quadratic triangle by its
  // corners, a hexahedron counted apart.
  const RawMesh vtk = read_mesh(file("cells.vtk",
                                     "# vtk DataFile Version 3.0\nc\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                     "POINTS 8 double\n0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1\n"
                                     "CELLS 3 21\n4 0 1 2 3\n6 0 1 2 4 5 6\n8 0 1 3 2 4 5 7 6\n"
                                     "CELL_TYPES 3\n8\n22\n12\n"));
  ASSERT_EQ(vtk.triangles.size(), 3u);
  EXPECT_NEAR(signed_area_z(vtk, vtk.triangles[0]) + signed_area_z(vtk, vtk.triangles[1]), 1.0, 1e-14);
  EXPECT_GT(signed_area_z(vtk, vtk.triangles[0]), 0);
  EXPECT_GT(signed_area_z(vtk, vtk.triangles[1]), 0);
  EXPECT_EQ(vtk.triangles[2], (Tri{0, 1, 2}));
  EXPECT_EQ(vtk.ignored_volumes, 1u);
  EXPECT_EQ(vtk.split_polygons, 1u);

  // Two VTK triangle strips (POLYDATA) over a 4 x 1 band: their 7 triangles turn one way
  // (every second one reversed) and cover the band but its last half square.
  const RawMesh strip = read_mesh(file("strip.vtk",
                                       "# vtk DataFile Version 3.0\ns\nASCII\nDATASET POLYDATA\n"
                                       "POINTS 10 double\n0 0 0 0 1 0 1 0 0 1 1 0 2 0 0 2 1 0 3 0 0 3 1 0 4 0 0 4 1 0\n"
                                       "TRIANGLE_STRIPS 2 13\n6 0 1 2 3 4 5\n5 4 5 6 7 8\n"));
  ASSERT_EQ(strip.triangles.size(), 7u);
  double strip_area = 0;
  for (const Tri& t : strip.triangles) {
    EXPECT_LT(signed_area_z(strip, t), 0);  // the strip starts clockwise: (0,0), (0,1), (1,0)
    strip_area += std::abs(signed_area_z(strip, t));
  }
  EXPECT_NEAR(strip_area, 3.5, 1e-14);

  // gmsh's recombined quads of a unit square with a hole: the triangles all turn one way
  // (the sum of their signed areas is the sum of their areas: nothing folds over), and
  // cover the domain (its area, less the circle's chords).
  const RawMesh g = read_mesh(file("quads.geo",
                                   "SetFactory(\"OpenCASCADE\");\nRectangle(1) = {0, 0, 0, 1, 1};\nDisk(2) = {0.5, 0.5, 0, 0.2};\n"
                                   "BooleanDifference(3) = {Surface{1}; Delete;}{Surface{2}; Delete;};\n"
                                   "Mesh.MeshSizeMax = 0.1;\nMesh.RecombineAll = 1;\n"));
  EXPECT_GT(g.split_polygons, 20u);
  double sum = 0, sum_abs = 0;
  for (const Tri& f : g.triangles) {
    EXPECT_GT(std::abs(signed_area_z(g, f)), 1e-4);
    sum += signed_area_z(g, f);
    sum_abs += std::abs(signed_area_z(g, f));
  }
  EXPECT_NEAR(std::abs(sum), sum_abs, 1e-12);
  EXPECT_NEAR(sum_abs, 1 - M_PI * 0.04, 1e-2);
  ASSERT_EQ(g.triangle_tags.size(), g.triangles.size());
}

TEST_F(ReadersTest, ReadingInsideACallersSessionKeepsItsModel) {
  GmshSession session;
  gmsh::model::add("caller_model");
  gmsh::model::geo::addPoint(0, 0, 0);
  gmsh::model::geo::synchronize();
  std::vector<std::string> before, after;
  gmsh::model::list(before);
  double size_max = 0;
  gmsh::option::getNumber("Mesh.MeshSizeMax", size_max);

  EXPECT_EQ(read_mesh(file("a.msh", kMsh22)).triangles.size(), 4u);
  ReadOptions opt;
  opt.size = 0.3;
  EXPECT_GT(read_mesh(file("sq.geo", kSquareGeo), opt).triangles.size(), 4u);

  std::string current;
  gmsh::model::getCurrent(current);
  EXPECT_EQ(current, "caller_model");
  gmsh::model::list(after);
  EXPECT_EQ(after, before);
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  EXPECT_EQ(entities.size(), 1u);
  double size_after = 0;
  gmsh::option::getNumber("Mesh.MeshSizeMax", size_after);
  EXPECT_EQ(size_after, size_max);
  EXPECT_TRUE(session.errors().empty());
}

TEST_F(ReadersTest, GeoOptionsDoNotLeakIntoTheNextRead) {
  // The first file sets a tiny global size; the second must not inherit it.
  const RawMesh a = read_mesh(file("tiny.geo", std::string("Mesh.MeshSizeMax = 0.05;\n") + kSquareGeo));
  const RawMesh b = read_mesh(file("plain.geo", kSquareGeo));
  EXPECT_GT(a.triangles.size(), 4 * b.triangles.size());
}

// ---------------------------------------------------------------- dispatch and files

TEST_F(ReadersTest, FileProblemsAreInputErrors) {
  expect_input_error([&] { read_mesh(dir_.file("missing.obj")); }, {"missing.obj", "no such file"});
  expect_input_error([&] { read_mesh(dir_.file("missing.msh")); }, {"missing.msh", "no such file"});
  expect_input_error([&] { read_mesh(dir_.path().string()); }, {dir_.path().string(), "directory"});
  std::filesystem::create_directory(dir_.path() / "folder.msh");
  expect_input_error([&] { read_mesh(dir_.file("folder.msh")); }, {"folder.msh", "directory"});
  const std::string xyz = file("points.xyz", "0 0 0\n");
  try {
    read_mesh(xyz);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              xyz + ": unknown mesh format '.xyz' (expected a mesh: .msh, .mesh, .obj, .off, .vtk, .stl; or a model gmsh meshes: .geo, "
              "CAD .step, .stp, .brep, .iges, .igs)");
  }
  expect_input_error([&] { read_mesh(file("noext", "v 0 0 0\n")); }, {"noext", "unknown mesh format"});
  for (const char* name : {"e.obj", "e.off", "e.mesh", "e.vtk", "e.msh", "e.geo"})
    expect_input_error([&] { read_mesh(file(name, "")); }, {name, "empty"});
}

TEST_F(ReadersTest, ParsersRejectGarbageBytes) {
  std::string junk;
  std::mt19937 gen(11);
  for (int i = 0; i < 4000; ++i) junk.push_back(static_cast<char>(gen()));
  for (const char* name : {"j.obj", "j.off", "j.mesh", "j.vtk"}) {
    try {
      const RawMesh m = read_mesh(file(name, junk));
      expect_consistent(m);  // OBJ skips unknown statements: may succeed, but consistently
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  expect_input_error([&] { read_mesh(file("j2.off", junk)); }, {"j2.off", "line 1"});
  expect_input_error([&] { read_mesh(file("j2.vtk", junk)); }, {"j2.vtk", "line 1"});
}

// Mutations of valid files (truncations, byte changes, inserted tokens): the parsers
// either succeed with a consistent mesh or throw InputError, and never take long.
void fuzz(const std::string& name, const std::string& valid,
          RawMesh (*parse)(std::string_view, const std::string&)) {
  std::mt19937 gen(42);
  auto run = [&](const std::string& data) {
    try {
      expect_consistent(parse(data, name));
    } catch (const InputError& e) {
      const std::string msg = e.what();
      ASSERT_EQ(msg.rfind(name + ": ", 0), 0u) << msg;
      ASSERT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  };
  for (std::size_t n = 0; n <= valid.size(); ++n) run(valid.substr(0, n));
  const char* tokens[] = {" -1 ", " 0 ", " 999999999999 ", " nan ", " 1e400 ", "\n", " ", "#", "\0", " 3 ", "OFFSETS"};
  for (int i = 0; i < 3000; ++i) {
    std::string d = valid;
    const int edits = 1 + static_cast<int>(gen() % 4);
    for (int k = 0; k < edits && !d.empty(); ++k) {
      const std::size_t at = gen() % d.size();
      switch (gen() % 3) {
        case 0: d[at] = static_cast<char>(gen()); break;
        case 1: d.erase(at, 1 + gen() % 8); break;
        default: d.insert(at, tokens[gen() % std::size(tokens)]); break;
      }
    }
    run(d);
  }
}

TEST(ReadersFuzz, HandWrittenParsersSurviveMutations) {
  fuzz("f.obj", "v 0 0 0\nv 1 0 0\nv 1 1\nv 0 1 0 1\nf 1 2 3\nf 1/1/1 -2//1 4\nf 1 2 3 4\nl 1 2 3\np 2\n", parse_obj);
  fuzz("f.off", "OFF\n# c\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n", parse_off);
  fuzz("f.mesh",
       "MeshVersionFormatted 2\nDimension 2\nVertices 3\n0 0 1\n1 0 1\n0 1 1\nEdges 1\n1 2 5\n"
       "Triangles 1\n1 2 3 4\nQuadrilaterals 1\n1 2 3 1 0\nCorners 1\n2\nRidges 1\n1\nEnd\n",
       parse_medit);
  fuzz("f.vtk", kVtkMixed, parse_vtk);
  fuzz("f51.vtk",
       "# vtk DataFile Version 5.1\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
       "POLYGONS 2 3\nOFFSETS vtktypeint64\n0 3\nCONNECTIVITY vtktypeint64\n0 1 2\n",
       parse_vtk);
  fuzz("fb.vtk", binary_vtk(false, {3, 0, 1, 2, 2, 0, 3, 4, 0, 1, 2, 3}, 3, {5, 3, 9}), parse_vtk);
}

// ---------------------------------------------------------------- test domains

void expect_good_triangles(const RawMesh& m, double h) {
  expect_consistent(m);
  ASSERT_FALSE(m.triangles.empty());
  EXPECT_GT(test::min_triangle_area(m), 0.05 * h * h);
  for (const Vec3& p : m.points) EXPECT_EQ(p.z(), 0.0);
}

TEST(TestDomains, PolygonalDomainsHaveExactAreas) {
  const RawMesh sq = test::unit_square(0.1);
  expect_good_triangles(sq, 0.1);
  EXPECT_NEAR(test::total_area(sq), 1.0, 1e-12);
  EXPECT_EQ(sq.corners.size(), 4u);
  EXPECT_EQ(sq.source, "unit_square");

  const RawMesh l = test::l_shape(0.1);
  expect_good_triangles(l, 0.1);
  EXPECT_NEAR(test::total_area(l), 0.75, 1e-12);

  const RawMesh tri = test::equilateral_triangle(0.1);
  expect_good_triangles(tri, 0.1);
  EXPECT_NEAR(test::total_area(tri), std::sqrt(3.0) / 4, 1e-12);

  for (double angle : {30.0, 60.0, 90.0, 120.0}) {
    const RawMesh p = test::parallelogram(angle, 0.1);
    expect_good_triangles(p, 0.1 * std::sin(deg2rad(angle)));
    EXPECT_NEAR(test::total_area(p), std::sin(deg2rad(angle)), 1e-12);
  }
  EXPECT_NEAR(test::total_area(test::rhombus(60, 0.1)), std::sin(deg2rad(60)), 1e-12);
}

TEST(TestDomains, CurvedDomainsApproximateTheirAreas) {
  const RawMesh d = test::disk(2.0, 0.1);
  expect_good_triangles(d, 0.1);
  EXPECT_NEAR(test::total_area(d), kPi * 4, kPi * 4 * 2e-3);
  EXPECT_LT(test::total_area(d), kPi * 4);  // inscribed polygon

  const RawMesh a = test::annulus(0.5, 1.0, 0.05);
  expect_good_triangles(a, 0.05);
  EXPECT_NEAR(test::total_area(a), kPi * 0.75, kPi * 0.75 * 5e-3);

  const RawMesh r = test::rectangle_with_hole(10, 5, 1, 0.25);
  expect_good_triangles(r, 0.25);
  EXPECT_GT(test::total_area(r), 50 - kPi);  // the hole is an inscribed polygon
  EXPECT_LT(test::total_area(r), 50 - kPi + 0.05);
}

TEST(TestDomains, CadPlateMatchesDataPlateGeo) {
  const RawMesh p = test::cad_plate(0.3);
  expect_good_triangles(p, 0.3);
  EXPECT_GT(test::total_area(p), test::cad_plate_area());
  EXPECT_LT(test::total_area(p), test::cad_plate_area() + 0.1);
  EXPECT_EQ(p.corners.size(), 13u);  // 8 outline corners, hole centre + 4 arc ends

  // data/plate.geo is the same text with h = 0.15 (after its comment header).
  std::ifstream in(std::string(SKEWFRAME_SOURCE_DIR) + "/data/plate.geo");
  std::stringstream text;
  text << in.rdbuf();
  const std::string geo = text.str();
  const std::string body = test::cad_plate_geo(0.15);
  ASSERT_NE(geo.find("h = 0.15;\n"), std::string::npos);
  EXPECT_EQ(geo.substr(geo.find("h = 0.15;\n")), body);

  // --size overrides h: the file meshed at 0.3 matches cad_plate(0.3).
  ReadOptions opt;
  opt.size = 0.3;
  const RawMesh f = read_mesh(std::string(SKEWFRAME_SOURCE_DIR) + "/data/plate.geo", opt);
  EXPECT_NEAR(test::total_area(f), test::total_area(p), 1e-9);
  EXPECT_NEAR(static_cast<double>(f.triangles.size()), static_cast<double>(p.triangles.size()),
              0.2 * p.triangles.size());
}

TEST(TestDomains, TempDirIsRemovedWithItsFiles) {
  std::filesystem::path where;
  {
    TempDir dir;
    where = dir.path();
    ASSERT_TRUE(std::filesystem::is_directory(where));
    const std::string f = write_temp_file(dir, "x.txt", std::string("a\0b", 3));
    EXPECT_EQ(std::filesystem::file_size(f), 3u);
    TempDir other;
    EXPECT_NE(other.path(), where);
  }
  EXPECT_FALSE(std::filesystem::exists(where));
}

}  // namespace
}  // namespace skewframe
