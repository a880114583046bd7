// Tet mesh construction and topology (MATH.md sec. 1 and 6): validation errors,
// orientation, outward boundary normals, edge rings, Euler characteristics of known
// solids, components.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

// The InputError message of f(), or "" when it does not throw.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RawMesh one_tet() {
  RawMesh r;
  r.source = "one.mesh";
  r.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  r.tets = {{0, 1, 2, 3}};
  return r;
}

double total_volume(const TetMesh& m) {
  double v = 0;
  for (int k = 0; k < m.num_facets(); ++k) v += m.volume(k);
  return v;
}

bool has_face_with_edge(const TetTopology& T, int k, const Seg& e, bool boundary_only) {
  for (int f : T.tet_faces[k]) {
    const Tri& t = T.faces[f];
    const bool has = std::count(t.begin(), t.end(), e[0]) && std::count(t.begin(), t.end(), e[1]);
    if (has && (!boundary_only || T.is_boundary_face(f))) return true;
  }
  return false;
}

// The face shared by tets k and l, -1 if none.
int common_face(const TetTopology& T, int k, int l) {
  for (int f : T.tet_faces[k])
    for (int g : T.tet_faces[l])
      if (f == g) return f;
  return -1;
}

// Checks every documented property of the topology against the mesh.
void check_topology(const TetMesh& m, const TetTopology& T) {
  const int nk = m.num_facets();
  ASSERT_EQ(static_cast<int>(T.tet_faces.size()), nk);
  ASSERT_EQ(T.faces.size(), T.face_tets.size());
  // Faces: sorted triples, each tet's face i is opposite its vertex i.
  for (int k = 0; k < nk; ++k)
    for (int i = 0; i < 4; ++i) {
      const Tri& f = T.faces[T.tet_faces[k][i]];
      EXPECT_TRUE(std::is_sorted(f.begin(), f.end()));
      EXPECT_EQ(std::count(f.begin(), f.end(), m.tets[k][i]), 0);
      const auto& ft = T.face_tets[T.tet_faces[k][i]];
      EXPECT_TRUE(ft[0] == k || ft[1] == k);
    }
  EXPECT_EQ(T.pairs.size() + T.boundary_faces.size(), T.faces.size());
  for (int f : T.pairs) EXPECT_GE(T.face_tets[f][1], 0);
  // Boundary: outward unit normals, area-weighted sum zero (a closed surface).
  Vec3 sum = Vec3::Zero();
  for (std::size_t j = 0; j < T.boundary_faces.size(); ++j) {
    const int f = T.boundary_faces[j];
    EXPECT_TRUE(T.is_boundary_face(f));
    const Tri& t = T.boundary_tri[j];
    Tri s = t;
    std::sort(s.begin(), s.end());
    EXPECT_EQ(s, T.faces[f]);
    const Vec3 a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Vec3 n = T.boundary_normal[j];
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    EXPECT_NEAR((b - a).cross(c - a).normalized().dot(n), 1.0, 1e-9);
    const Vec3 face_centre = (a + b + c) / 3.0;
    EXPECT_GT((face_centre - m.centroid(T.face_tets[f][0])).dot(n), 0);
    sum += 0.5 * (b - a).cross(c - a);
    for (int v : t) EXPECT_TRUE(T.boundary_vertex[v]);
  }
  EXPECT_LT(sum.norm(), 1e-9 * std::max(1.0, m.bbox_diagonal() * m.bbox_diagonal()));
  // Edges: a < b, rings.
  ASSERT_EQ(T.edges.size(), T.edge_tets.size());
  ASSERT_EQ(T.edges.size(), T.edge_boundary.size());
  for (std::size_t e = 0; e < T.edges.size(); ++e) {
    const Seg& ab = T.edges[e];
    EXPECT_LT(ab[0], ab[1]);
    const auto& ring = T.edge_tets[e];
    ASSERT_FALSE(ring.empty());
    std::set<int> distinct(ring.begin(), ring.end());
    EXPECT_EQ(distinct.size(), ring.size());
    for (int k : ring) {
      const Tet& t = m.tets[k];
      EXPECT_TRUE(std::count(t.begin(), t.end(), ab[0]) && std::count(t.begin(), t.end(), ab[1]));
    }
    const int n = static_cast<int>(ring.size());
    for (int s = 0; s + 1 < n; ++s) EXPECT_GE(common_face(T, ring[s], ring[s + 1]), 0) << "edge " << e;
    // Counter-clockwise about a -> b: each tet is entered through the face of its
    // wedge's first side (vertex y) and left through the second (x, shared with the next).
    const Vec3 xa = m.vertices[ab[0]], t = m.vertices[ab[1]] - xa;
    for (int s = 0; s + 1 < n; ++s) {
      const Tri& shared = T.faces[common_face(T, ring[s], ring[s + 1])];
      int x = -1, y = -1;
      for (int v : shared)
        if (v != ab[0] && v != ab[1]) x = v;
      for (int v : m.tets[ring[s]])
        if (v != ab[0] && v != ab[1] && v != x) y = v;
      EXPECT_GT(t.dot((m.vertices[y] - xa).cross(m.vertices[x] - xa)), 0) << "edge " << e;
    }
    if (T.edge_boundary[e]) {
      EXPECT_TRUE(has_face_with_edge(T, ring.front(), ab, true));
      EXPECT_TRUE(has_face_with_edge(T, ring.back(), ab, true));
      EXPECT_TRUE(T.boundary_vertex[ab[0]] && T.boundary_vertex[ab[1]]);
    } else {
      EXPECT_GE(n, 3);
      EXPECT_GE(common_face(T, ring.back(), ring.front()), 0) << "interior edge " << e << " ring not closed";
      for (int k : ring) EXPECT_FALSE(has_face_with_edge(T, k, ab, true));
    }
  }
  ASSERT_EQ(static_cast<int>(T.component.size()), nk);
}

}  // namespace

TEST(TetMesh, RejectsBadInputNamingFileAndElement) {
  {
    RawMesh r = one_tet();
    r.tets.clear();
    r.triangles = {{0, 1, 2}};
    const std::string msg = input_error([&] { build_tet_mesh(r); });
    EXPECT_NE(msg.find("one.mesh: no tetrahedra to work on (1 triangles"), std::string::npos) << msg;
  }
  {
    RawMesh r = one_tet();
    r.tets.push_back({0, 1, 2, 7});
    const std::string msg = input_error([&] { build_tet_mesh(r); });
    EXPECT_NE(msg.find("one.mesh: tet 1: vertex index 7 out of range"), std::string::npos) << msg;
  }
  {
    RawMesh r = one_tet();
    r.points[2].y() = NAN;
    const std::string msg = input_error([&] { build_tet_mesh(r); });
    EXPECT_NE(msg.find("point 2 has a non-finite coordinate"), std::string::npos) << msg;
  }
  {
    RawMesh r = one_tet();
    r.tets.push_back({0, 1, 1, 3});
    const std::string msg = input_error([&] { build_tet_mesh(r); });
    EXPECT_NE(msg.find("tet 1 repeats a vertex"), std::string::npos) << msg;
  }
  {
    RawMesh r = one_tet();
    r.points.push_back(Vec3(1, 1, 0));  // coplanar with 0, 1, 2
    r.tets.push_back({0, 1, 2, 4});
    const std::string msg = input_error([&] { build_tet_mesh(r); });
    EXPECT_NE(msg.find("one.mesh: tet 1 has zero volume"), std::string::npos) << msg;
  }
}

TEST(TetMesh, ReorientsInvertedTetsAndDropsUnreferencedPoints) {
  RawMesh r = one_tet();
  r.points.insert(r.points.begin(), Vec3(5, 5, 5));  // unreferenced, raw index 0
  r.tets = {{1, 2, 4, 3}};                          // negative orientation
  r.triangles = {{1, 2, 3}, {0, 1, 2}};             // the second uses the dropped point
  r.triangle_tags = {7, 8};
  const TetMesh m = build_tet_mesh(r);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.reoriented, 1);
  EXPECT_NEAR(m.volume(0), 1.0 / 6, 1e-15);
  EXPECT_EQ(m.raw_vertex, (std::vector<int>{1, 2, 4, 3}));
  for (int v = 0; v < 4; ++v) EXPECT_EQ(m.vertices[v], r.points[m.raw_vertex[v]]);
  ASSERT_EQ(m.surface_hints.size(), 1u);
  EXPECT_EQ(m.surface_hint_tags, (std::vector<int>{7}));
  EXPECT_EQ(m.surface_hints[0], (Tri{0, 1, 3}));
  EXPECT_NEAR(m.centroid(0).x(), 0.25, 1e-15);
  EXPECT_NEAR(m.bbox_diagonal(), std::sqrt(3.0), 1e-15);
}

TEST(TetTopology, SingleTetIsAllBoundary) {
  const TetMesh m = build_tet_mesh(one_tet());
  const TetTopology T = build_tet_topology(m);
  check_topology(m, T);
  EXPECT_EQ(T.faces.size(), 4u);
  EXPECT_EQ(T.boundary_faces.size(), 4u);
  EXPECT_EQ(T.edges.size(), 6u);
  EXPECT_EQ(T.euler_characteristic(), 1);
  for (char b : T.edge_boundary) EXPECT_TRUE(b);
}

TEST(TetTopology, StructuredBoxExactCounts) {
  // 2 x 2 x 2 cubes, 6 tets each: V 27, T 48; faces 4T/2 + boundary/2 with 48 boundary
  // triangles: F = (192 + 48) / 2 = 120; chi = 1 gives E = 27 + 120 - 48 - 1 = 98.
  const TetMesh m = build_tet_mesh(test::grid_box(2, 2, 2));
  EXPECT_EQ(m.reoriented, 0);
  const TetTopology T = build_tet_topology(m);
  check_topology(m, T);
  EXPECT_EQ(m.num_vertices(), 27);
  EXPECT_EQ(m.num_facets(), 48);
  EXPECT_EQ(T.boundary_faces.size(), 48u);
  EXPECT_EQ(T.faces.size(), 120u);
  EXPECT_EQ(T.edges.size(), 98u);
  EXPECT_EQ(T.euler_characteristic(), 1);
  EXPECT_EQ(T.num_components, 1);
  EXPECT_NEAR(total_volume(m), 1.0, 1e-12);
  int interior = 0;
  for (char b : T.edge_boundary) interior += !b;
  // Interior edges: the 6 edges at the centre vertex along the axes, plus diagonals.
  EXPECT_GT(interior, 0);
  // Boundary normals are the six axis directions.
  for (const Vec3& n : T.boundary_normal) EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-12);
}

TEST(TetTopology, IdsInOrderOfFirstOccurrenceAndDeterministic) {
  const TetMesh m = build_tet_mesh(test::grid_box(2, 1, 1));
  const TetTopology A = build_tet_topology(m), B = build_tet_topology(m);
  EXPECT_EQ(A.faces, B.faces);
  EXPECT_EQ(A.edges, B.edges);
  EXPECT_EQ(A.edge_tets, B.edge_tets);
  std::vector<int> first(A.tet_faces[0].begin(), A.tet_faces[0].end());
  std::sort(first.begin(), first.end());
  EXPECT_EQ(first, (std::vector<int>{0, 1, 2, 3}));
  // The interior ring starts at the tet of smallest id around the edge.
  for (std::size_t e = 0; e < A.edges.size(); ++e)
    if (!A.edge_boundary[e])
      EXPECT_EQ(A.edge_tets[e][0], *std::min_element(A.edge_tets[e].begin(), A.edge_tets[e].end()));
}

TEST(TetTopology, PrismFanAxisEdgeIsInteriorWithFullRing) {
  const RawMesh raw = test::prism_fan(10, 2);
  const TetMesh m = build_tet_mesh(raw);
  const TetTopology T = build_tet_topology(m);
  check_topology(m, T);
  EXPECT_EQ(T.euler_characteristic(), 1);
  int axis = 0;
  for (std::size_t e = 0; e < T.edges.size(); ++e) {
    if (m.raw_vertex[T.edges[e][0]] <= 2 && m.raw_vertex[T.edges[e][1]] <= 2) {
      ++axis;
      EXPECT_FALSE(T.edge_boundary[e]);
      EXPECT_EQ(T.edge_tets[e].size(), 10u);
    }
  }
  EXPECT_EQ(axis, 2);
}

TEST(TetTopology, GmshCubeIsABall) {
  const TetMesh m = build_tet_mesh(test::unit_box(0.3));
  const TetTopology T = build_tet_topology(m);
  check_topology(m, T);
  EXPECT_NEAR(total_volume(m), 1.0, 1e-9);
  EXPECT_EQ(T.euler_characteristic(), 1);
  EXPECT_EQ(T.num_components, 1);
  // Each boundary normal is one of the six axis directions, pointing out of the cube.
  for (std::size_t j = 0; j < T.boundary_faces.size(); ++j) {
    const Vec3& n = T.boundary_normal[j];
    int axis;
    EXPECT_NEAR(n.cwiseAbs().maxCoeff(&axis), 1.0, 1e-9);
    const double coord = m.vertices[T.boundary_tri[j][0]][axis];
    EXPECT_NEAR(coord, n[axis] > 0 ? 1.0 : 0.0, 1e-9);
  }
}

TEST(TetTopology, EulerCharacteristicOfBallCavityAndTorus) {
  {
    const TetMesh m = build_tet_mesh(test::ball(1.0, 0.4));
    const TetTopology T = build_tet_topology(m);
    check_topology(m, T);
    EXPECT_EQ(T.euler_characteristic(), 1);
    // An inscribed polyhedron: a little under the ball's volume.
    EXPECT_LT(total_volume(m), 4.0 / 3 * kPi);
    EXPECT_GT(total_volume(m), 0.9 * 4.0 / 3 * kPi);
  }
  {
    // A box with a spherical cavity: chi = 1 + 1.
    const TetMesh m = build_tet_mesh(mesh_geo_source(
        "SetFactory(\"OpenCASCADE\");\nBox(1) = {-1, -1, -1, 2, 2, 2};\nSphere(2) = {0, 0, 0, 0.5};\n"
        "BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };\n",
        ReadOptions{0.35, 3}, "cavity"));
    const TetTopology T = build_tet_topology(m);
    check_topology(m, T);
    EXPECT_EQ(T.euler_characteristic(), 2);
  }
  {
    const TetMesh m = build_tet_mesh(mesh_geo_source("SetFactory(\"OpenCASCADE\");\nTorus(1) = {0, 0, 0, 1, 0.4};\n",
                                                     ReadOptions{0.25, 3}, "torus"));
    const TetTopology T = build_tet_topology(m);
    check_topology(m, T);
    EXPECT_EQ(T.euler_characteristic(), 0);
  }
}

TEST(TetTopology, TwistedBarVolumeAndTopology) {
  const TetMesh m = build_tet_mesh(test::twisted_bar(0.3));
  const TetTopology T = build_tet_topology(m);
  check_topology(m, T);
  EXPECT_EQ(T.euler_characteristic(), 1);
  EXPECT_NEAR(total_volume(m), 4.0, 0.04);
}

TEST(TetTopology, InvariantUnderRotationAndScale) {
  const RawMesh raw = test::grid_box(2, 2, 1);
  const TetTopology ref = build_tet_topology(build_tet_mesh(raw));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (double s : {1e-8, 1e8}) {
    const TetMesh m = build_tet_mesh(test::affine(raw, s * R, Vec3(3, -1, 2) * s));
    const TetTopology T = build_tet_topology(m);
    check_topology(m, T);
    EXPECT_EQ(T.faces, ref.faces);
    EXPECT_EQ(T.edge_tets, ref.edge_tets);
    EXPECT_EQ(T.boundary_tri, ref.boundary_tri);
  }
  // A reflection inverts every tet: build_tet_mesh reorients them, the topology stays valid.
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(0, 0) = -1;
  const TetMesh m = build_tet_mesh(test::affine(raw, mirror));
  EXPECT_EQ(m.reoriented, m.num_facets());
  check_topology(m, build_tet_topology(m));
}

TEST(TetTopology, ComponentsByFaceAdjacency) {
  RawMesh a = test::grid_box(1, 1, 1);
  const RawMesh b = test::affine(test::grid_box(1, 1, 1), Eigen::Matrix3d::Identity(), Vec3(3, 0, 0));
  const int off = static_cast<int>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (Tet t : b.tets) {
    for (int& v : t) v += off;
    a.tets.push_back(t);
  }
  const TetMesh m = build_tet_mesh(a);
  const TetTopology T = build_tet_topology(m);
  EXPECT_EQ(T.num_components, 2);
  for (int k = 0; k < m.num_facets(); ++k) EXPECT_EQ(T.component[k], k < 6 ? 0 : 1);
  EXPECT_EQ(T.euler_characteristic(), 2);
}

TEST(TetTopology, RejectsNonManifoldAndOverlappingTets) {
  {
    // Three tets on one triangle.
    RawMesh r;
    r.source = "fin.mesh";
    r.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 1, 1)};
    r.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}, {0, 1, 2, 5}};
    const TetMesh m = build_tet_mesh(r);
    const std::string msg = input_error([&] { build_tet_topology(m); });
    EXPECT_NE(msg.find("fin.mesh: non-manifold face"), std::string::npos) << msg;
  }
  {
    // Two tets on the same side of their common face.
    RawMesh r;
    r.source = "fold.mesh";
    r.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.2, 0.2, 2)};
    r.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
    const TetMesh m = build_tet_mesh(r);
    const std::string msg = input_error([&] { build_tet_topology(m); });
    EXPECT_NE(msg.find("fold.mesh: tets 0 and 1 overlap"), std::string::npos) << msg;
  }
}
