// The STL reader: ASCII and binary, vertices welded by position, one-line errors naming
// the file (and the line in ASCII), and a surface read from STL solved as a surface.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"
#include "support/surface_meshes.h"
#include "support/test_domains.h"

using namespace skewframe;
using namespace skewframe::test;

namespace {

std::string binary_stl(const RawMesh& m, const std::string& header = "binary stl") {
  std::string s(80, ' ');
  s.replace(0, header.size(), header);
  const std::uint32_t n = static_cast<std::uint32_t>(m.triangles.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const Tri& t : m.triangles) {
    float rec[12] = {0, 0, 1};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) rec[3 + 3 * c + k] = static_cast<float>(m.points[t[c]][k]);
    s.append(reinterpret_cast<const char*>(rec), sizeof rec);
    s.append(2, '\0');
  }
  return s;
}

std::string error_of(const std::string& data, const std::string& name) {
  try {
    (void)parse_stl(data, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ReadStl, AsciiAndBinaryWeldToTheSameSurface) {
  const RawMesh torus_mesh = torus(2.0, 0.5, 12, 6);  // coordinates exact in float? no: compare counts
  for (const std::string& data : {ascii_stl(torus_mesh), binary_stl(torus_mesh), binary_stl(torus_mesh, "solid looks like ascii")}) {
    const RawMesh m = parse_stl(data, "torus.stl");
    EXPECT_EQ(m.triangles.size(), torus_mesh.triangles.size());
    EXPECT_EQ(m.points.size(), torus_mesh.points.size());  // 6 copies of each vertex welded into one
    EXPECT_EQ(m.ignored_elements, 0u);
    const TriMesh2D s = build_tri_mesh(m);
    EXPECT_TRUE(s.is_surface());
    EXPECT_EQ(build_tri_topology(s).euler_characteristic(), 0);  // closed: welded everywhere
  }
}

TEST(ReadStl, WeldsSignedZerosAndDropsSlivers) {
  const std::string data =
      "solid s\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex -0 1 -0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid s\n"
      "solid second\nfacet normal 0 0 1\nouter loop\nvertex 1 1 0\nvertex 2 1 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n";
  const RawMesh m = parse_stl(data, "s.stl");
  EXPECT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.triangles.size(), 3u);
  EXPECT_EQ(m.ignored_elements, 1u);  // the sliver repeating a vertex
}

TEST(ReadStl, BadFilesGiveOneLineErrorsNamingTheFile) {
  struct Case {
    std::string data, message;
  };
  const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  for (const Case& c : {
           Case{"hello world, not a mesh\n", "bad.stl: not an STL file"},
           Case{"solid x\n" + facet + "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n", "bad.stl: line 13: unexpected end of file"},
           Case{"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
                "bad.stl: line 6: a facet with 2 vertices"},
           Case{"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n",
                "bad.stl: line 7: a facet with more than 3 vertices"},
           Case{"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n", "bad.stl: line 4:"},
           Case{"solid x\n" + facet, "bad.stl: line 9:"},  // no endsolid
           Case{std::string(84, '\0') + "short", "bad.stl: not an STL file"},  // binary of the wrong size
       }) {
    const std::string msg = error_of(c.data, "bad.stl");
    EXPECT_EQ(msg.rfind(c.message, 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  // Binary with a non-finite coordinate.
  RawMesh tri;
  tri.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  std::string bin = binary_stl(tri);
  const float inf = INFINITY;
  std::memcpy(&bin[84 + 12], &inf, 4);
  EXPECT_EQ(error_of(bin, "bad.stl").rfind("bad.stl: binary STL: triangle 0 has a non-finite coordinate", 0), 0u);
}

TEST(ReadStl, ReadMeshDispatchesOnTheExtension) {
  TempDir dir;
  const RawMesh sphere = cube_sphere(3);
  const std::string path = write_temp_file(dir, "ball.STL", binary_stl(sphere));
  const RawMesh m = read_mesh(path);
  EXPECT_EQ(m.source, path);
  EXPECT_EQ(m.triangles.size(), sphere.triangles.size());
  EXPECT_EQ(m.points.size(), sphere.points.size());
  // Non-manifold: three triangles on one edge.
  const std::string fin = write_temp_file(dir, "fin.stl",
      "solid f\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 -1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0.5 0 1\nendloop\nendfacet\n"
      "endsolid f\n");
  try {
    (void)build_tri_mesh(read_mesh(fin));
    FAIL() << "a non-manifold STL was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(fin + ": non-manifold edge", 0), 0u) << e.what();
  }
}
