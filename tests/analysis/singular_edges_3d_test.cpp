// Singular edges by matching around edge rings (MATH.md sec. 6) on synthetic fields
// whose type is known by construction: frames turning by k quarter turns about the
// axis of a fan of prisms (k = 1: valence 3, k = -1: valence 5, k = 0: regular,
// k = 2, 3: other), orthogonal and skewed, under rigid motions, reflections, ring
// starts and edge orientations. Also the polylines of the singular graph and the frame
// statistics.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <tuple>

#include "skewframe/analysis/frame_stats_3d.h"
#include "skewframe/analysis/singular_edges_3d.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

struct Fan {
  TetMesh mesh;
  TetTopology topo;
  std::vector<int> axis_edges;  // edges between axis vertices, bottom to top
};

Fan make_fan(const RawMesh& raw, int layers) {
  Fan f{build_tet_mesh(raw), {}, {}};
  f.topo = build_tet_topology(f.mesh);
  for (int l = 0; l < layers; ++l)
    for (std::size_t e = 0; e < f.topo.edges.size(); ++e) {
      const int a = f.mesh.raw_vertex[f.topo.edges[e][0]], b = f.mesh.raw_vertex[f.topo.edges[e][1]];
      if (std::min(a, b) == l && std::max(a, b) == l + 1) f.axis_edges.push_back(static_cast<int>(e));
    }
  return f;
}

// Frame at polar angle phi in [0, 2 pi) of the centroid (in the fan's own coordinates).
using FrameOf = std::function<std::array<Vec3, 3>(double phi)>;

// The field on a mesh that is the fan moved by p -> motion p + shift: each tet takes the
// frame of its preimage, moved by the linear part (directions renormalized).
FrameField3D field_on(const TetMesh& m, const FrameOf& frame,
                      const Eigen::Matrix3d& motion = Eigen::Matrix3d::Identity(), const Vec3& shift = Vec3::Zero()) {
  const Eigen::Matrix3d inv = motion.inverse();
  FrameField3D F;
  for (int k = 0; k < m.num_facets(); ++k) {
    const Vec3 c = inv * (m.centroid(k) - shift);
    double phi = std::atan2(c.y(), c.x());
    if (phi < 0) phi += 2 * kPi;
    auto f = frame(phi);
    for (auto& d : f) d = (motion * d).normalized();
    F.dirs.push_back(f);
  }
  return F;
}

// Orthogonal frame turning by k quarter turns about z over a full loop.
FrameOf quarter_turns(int k) {
  return [k](double phi) {
    const double a = k * phi / 4;
    return std::array<Vec3, 3>{Vec3(std::cos(a), std::sin(a), 0), Vec3(-std::sin(a), std::cos(a), 0), Vec3(0, 0, 1)};
  };
}

// The same frames through a fixed linear map (then normalized): u and v 60 deg apart
// at phi = 0, between 60 and 90 deg elsewhere, w tilted off the axis by about 13 deg.
FrameOf sheared(const FrameOf& f) {
  Eigen::Matrix3d M;
  M << 1, std::cos(kPi / 3), 0.2, 0, std::sin(kPi / 3), -0.1, 0, 0, 1;
  return [f, M](double phi) {
    auto d = f(phi);
    for (auto& x : d) x = (M * x).normalized();
    return d;
  };
}

// u and v exactly 60 deg apart at the start, turning by different amounts so that the
// loop ends with u on v's line and v on u's: u by 60 deg, v by 120 deg (k = 1), or u by
// -120, v by -60 (k = -1). Their average turns by +-90 deg.
FrameOf skew_swap(int k) {
  return [k](double phi) {
    const double f = phi / (2 * kPi);
    const double a = k > 0 ? deg2rad(60) * f : -deg2rad(120) * f;
    const double b = deg2rad(60) + (k > 0 ? deg2rad(120) * f : -deg2rad(60) * f);
    return std::array<Vec3, 3>{Vec3(std::cos(a), std::sin(a), 0), Vec3(std::cos(b), std::sin(b), 0), Vec3(0, 0, 1)};
  };
}

// Kind of every axis edge; every other interior edge must be regular.
std::vector<EdgeKind> axis_kinds(const Fan& f, const FrameField3D& F) {
  std::vector<EdgeKind> kinds;
  for (int e : f.axis_edges) kinds.push_back(classify_edge_3d(f.mesh, f.topo, F, e));
  const SingularEdges3D S = singular_edges_3d(f.mesh, f.topo, F);
  for (const auto& s : S.edges) {
    EXPECT_NE(std::find(f.axis_edges.begin(), f.axis_edges.end(), s.edge), f.axis_edges.end())
        << "edge " << s.edge << " off the axis is singular";
    EXPECT_FALSE(f.topo.edge_boundary[s.edge]);
  }
  return kinds;
}

EdgeKind axis_kind(const Fan& f, const FrameField3D& F) {
  const auto kinds = axis_kinds(f, F);
  for (EdgeKind k : kinds) EXPECT_EQ(k, kinds[0]);
  return kinds.at(0);
}

}  // namespace

TEST(SingularEdges3D, QuarterTurnsAboutTheAxis) {
  const Fan f = make_fan(test::prism_fan(16), 1);
  ASSERT_EQ(f.axis_edges.size(), 1u);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(0))), EdgeKind::Regular);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(1))), EdgeKind::Valence3);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(-1))), EdgeKind::Valence5);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(2))), EdgeKind::Other);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(-2))), EdgeKind::Other);
  // Three quarter turns: the same permutation as -1, but index 3/4: not valence 3 or 5.
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(3))), EdgeKind::Other);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(-3))), EdgeKind::Other);
  // Whole turns: the composed matching is the identity, but the index is +-1.
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(4))), EdgeKind::Other);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(-4))), EdgeKind::Other);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, sheared(quarter_turns(4)))), EdgeKind::Other);
}

TEST(SingularEdges3D, SkewedFramesClassifyTheSame) {
  const Fan f = make_fan(test::prism_fan(16), 1);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, sheared(quarter_turns(0)))), EdgeKind::Regular);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, sheared(quarter_turns(1)))), EdgeKind::Valence3);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, sheared(quarter_turns(-1)))), EdgeKind::Valence5);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, sheared(quarter_turns(2)))), EdgeKind::Other);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, skew_swap(1))), EdgeKind::Valence3);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, skew_swap(-1))), EdgeKind::Valence5);
}

TEST(SingularEdges3D, IndependentOfRingStartListingAndRigidMotion) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  for (int shift : {0, 5, 11}) {
    const Fan f = make_fan(test::prism_fan(12, 1, 1, 1, shift), 1);
    EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(1))), EdgeKind::Valence3) << shift;
    EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(-1))), EdgeKind::Valence5) << shift;
    const Vec3 shift3(1, 2, 3);
    const Fan g = make_fan(test::affine(test::prism_fan(12, 1, 1, 1, shift), 3 * R, shift3), 1);
    EXPECT_EQ(axis_kind(g, field_on(g.mesh, sheared(quarter_turns(1)), 3 * R, shift3)), EdgeKind::Valence3) << shift;
    EXPECT_EQ(axis_kind(g, field_on(g.mesh, sheared(quarter_turns(-1)), 3 * R, shift3)), EdgeKind::Valence5) << shift;
  }
}

TEST(SingularEdges3D, ReflectionsKeepTheValence) {
  // A mirrored hex mesh has the same valences: mirroring the fan and its field keeps
  // the type. Mirror z -> -z also flips the axis edge's orientation (it now points
  // down); mirror x -> -x reverses the sense of the ring about the edge.
  for (int axis : {2, 0}) {
    Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
    mirror(axis, axis) = -1;
    const Fan f = make_fan(test::affine(test::prism_fan(16), mirror), 1);
    EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(1), mirror)), EdgeKind::Valence3) << axis;
    EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(-1), mirror)), EdgeKind::Valence5) << axis;
    EXPECT_EQ(axis_kind(f, field_on(f.mesh, skew_swap(1), mirror)), EdgeKind::Valence3) << axis;
    EXPECT_EQ(axis_kind(f, field_on(f.mesh, sheared(quarter_turns(-1)), mirror)), EdgeKind::Valence5) << axis;
  }
  // The unmirrored field on the z-mirrored fan is the same field (w is a line), on an
  // edge that points the other way: still valence 3.
  Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
  flip(2, 2) = -1;
  const Fan f = make_fan(test::affine(test::prism_fan(16), flip), 1);
  EXPECT_EQ(axis_kind(f, field_on(f.mesh, quarter_turns(1))), EdgeKind::Valence3);
}

TEST(SingularEdges3D, CountsAndPolylineAlongTheAxis) {
  const int layers = 3;
  const Fan f = make_fan(test::prism_fan(12, layers), layers);
  ASSERT_EQ(f.axis_edges.size(), std::size_t(layers));
  for (int k : {1, -1}) {
    const FrameField3D F = field_on(f.mesh, quarter_turns(k));
    const SingularEdges3D S = singular_edges_3d(f.mesh, f.topo, F);
    EXPECT_EQ(S.edges.size(), std::size_t(layers));
    EXPECT_EQ(S.valence3, k > 0 ? layers : 0);
    EXPECT_EQ(S.valence5, k < 0 ? layers : 0);
    EXPECT_EQ(S.other, 0);
    ASSERT_EQ(S.polylines.size(), 1u);
    std::vector<int> raw;
    for (int v : S.polylines[0]) raw.push_back(f.mesh.raw_vertex[v]);
    if (raw.front() > raw.back()) std::reverse(raw.begin(), raw.end());
    EXPECT_EQ(raw, (std::vector<int>{0, 1, 2, 3}));
    // Deterministic.
    const SingularEdges3D again = singular_edges_3d(f.mesh, f.topo, F);
    EXPECT_EQ(again.polylines, S.polylines);
  }
}

TEST(SingularEdges3D, PolylinesOfLoopsChainsAndJunctions) {
  const RawMesh raw = test::grid_box(4, 4, 4, 4, 4, 4);  // integer coordinates 0..4
  const TetMesh m = build_tet_mesh(raw);
  const TetTopology T = build_tet_topology(m);
  auto vid = [&](int x, int y, int z) {
    for (int v = 0; v < m.num_vertices(); ++v)
      if ((m.vertices[v] - Vec3(x, y, z)).norm() < 1e-12) return v;
    return -1;
  };
  auto edge = [&](std::array<int, 3> p, std::array<int, 3> q) {
    const int a = vid(p[0], p[1], p[2]), b = vid(q[0], q[1], q[2]);
    for (std::size_t e = 0; e < T.edges.size(); ++e)
      if (T.edges[e] == Seg{std::min(a, b), std::max(a, b)}) return static_cast<int>(e);
    ADD_FAILURE() << "no edge";
    return -1;
  };
  std::vector<SingularEdge> edges;
  // A closed square at z = 1 (listed out of order) ...
  for (int e : {edge({1, 1, 1}, {2, 1, 1}), edge({2, 2, 1}, {1, 2, 1}), edge({2, 1, 1}, {2, 2, 1}),
                edge({1, 2, 1}, {1, 1, 1})})
    edges.push_back({e, EdgeKind::Valence3});
  // ... and at z = 3 a chain 0-1-2 along x meeting a junction at (2, 1, 3) with two
  // more branches.
  for (int e : {edge({1, 1, 3}, {2, 1, 3}), edge({0, 1, 3}, {1, 1, 3}), edge({2, 1, 3}, {3, 1, 3}),
                edge({2, 1, 3}, {2, 2, 3})})
    edges.push_back({e, EdgeKind::Valence5});
  const auto lines = singular_polylines(T, edges);
  ASSERT_EQ(lines.size(), 4u);
  auto same = [](std::vector<int> a, std::vector<int> b) {
    if (a == b) return true;
    std::reverse(b.begin(), b.end());
    return a == b;
  };
  const int j = vid(2, 1, 3);
  int loops = 0, found_chain = 0, branches = 0;
  for (const auto& l : lines) {
    if (l.front() == l.back()) {
      ++loops;
      EXPECT_EQ(l.size(), 5u);
      for (std::size_t i = 0; i + 1 < l.size(); ++i) EXPECT_NEAR(m.vertices[l[i]].z(), 1.0, 1e-12);
    } else if (same(l, {vid(0, 1, 3), vid(1, 1, 3), j})) {
      ++found_chain;
    } else if (same(l, {j, vid(3, 1, 3)}) || same(l, {j, vid(2, 2, 3)})) {
      ++branches;
    } else {
      ADD_FAILURE() << "unexpected polyline of " << l.size() << " vertices";
    }
  }
  EXPECT_EQ(loops, 1);
  EXPECT_EQ(found_chain, 1);
  EXPECT_EQ(branches, 2);
  EXPECT_EQ(singular_polylines(T, edges), lines);
}

TEST(SingularEdges3D, SmoothFieldsOnABoxHaveNoSingularEdges) {
  const TetMesh m = build_tet_mesh(test::grid_box(3, 3, 3));
  const TetTopology T = build_tet_topology(m);
  FrameField3D F;
  for (int k = 0; k < m.num_facets(); ++k) {
    const Vec3 c = m.centroid(k);
    // Skewed frame slowly rotating about a tilted axis.
    const double angle = 0.8 * c.x() + 0.3 * c.y();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, Vec3(0.2, 0.3, 1).normalized()).toRotationMatrix();
    F.dirs.push_back({R * Vec3(1, 0, 0), (R * Vec3(0.5, 0.8, 0.1)).normalized(), (R * Vec3(0.1, 0.2, 1)).normalized()});
  }
  const SingularEdges3D S = singular_edges_3d(m, T, F);
  EXPECT_TRUE(S.edges.empty());
  EXPECT_TRUE(S.polylines.empty());
  // Boundary edges are not classified.
  for (std::size_t e = 0; e < T.edges.size(); ++e)
    if (T.edge_boundary[e]) EXPECT_EQ(classify_edge_3d(m, T, F, static_cast<int>(e)), EdgeKind::Regular);
}

namespace {

// A sector of prisms around the z axis (its axis edge on the boundary) and a field that
// turns by k quarter turns about z from the first prism to the last, frames held
// exactly on the two end prisms (as boundary constraints hold them): `base` at the
// first, base turned by k pi / 2 at the last. Under a linear map `motion` (rigid or a
// reflection) of mesh and frames.
struct SectorCase {
  TetMesh mesh;
  TetTopology topo;
  FrameField3D field;
  std::vector<int> axis_edges;
};

// The same with the turn given as an angle (k quarter turns: k pi / 2).
SectorCase sector_turn(double sector, double turn, const std::array<Vec3, 3>& base,
                       const Eigen::Matrix3d& motion = Eigen::Matrix3d::Identity());

SectorCase sector_case(double sector, int k, const std::array<Vec3, 3>& base,
                       const Eigen::Matrix3d& motion = Eigen::Matrix3d::Identity()) {
  return sector_turn(sector, k * kPi / 2, base, motion);
}

SectorCase sector_turn(double sector, double turn, const std::array<Vec3, 3>& base, const Eigen::Matrix3d& motion) {
  const int n = 12;
  SectorCase c;
  c.mesh = build_tet_mesh(test::affine(test::prism_sector(n, sector), motion));
  c.topo = build_tet_topology(c.mesh);
  const Eigen::Matrix3d inv = motion.inverse();
  const double first = sector / n, last = sector * (n - 1) / n;
  for (int t = 0; t < c.mesh.num_facets(); ++t) {
    const Vec3 p = inv * c.mesh.centroid(t);
    double phi = std::atan2(p.y(), p.x());
    if (phi < -1e-9) phi += 2 * kPi;
    const double s = std::clamp((phi - first) / (last - first), 0.0, 1.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(turn * s, Vec3::UnitZ()).toRotationMatrix();
    c.field.dirs.push_back({(motion * R * base[0]).normalized(), (motion * R * base[1]).normalized(),
                            (motion * R * base[2]).normalized()});
  }
  for (std::size_t e = 0; e < c.topo.edges.size(); ++e) {
    const int a = c.mesh.raw_vertex[c.topo.edges[e][0]], b = c.mesh.raw_vertex[c.topo.edges[e][1]];
    if (std::min(a, b) == 0 && std::max(a, b) == 1) c.axis_edges.push_back(static_cast<int>(e));
  }
  return c;
}

const std::array<Vec3, 3> kAxisFrame{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};

}  // namespace

TEST(SingularEdges3D, BoundaryEdgesOnAFlatBoundaryCountTheirHexes) {
  // A half disk of prisms: the axis edge lies on the flat face y = 0. A field turning by
  // k quarter turns across it puts 2 - k hexes around the edge: k = 0 regular, k = 1 one
  // hex (+1/4), k = -1 three (-1/4), k = +-2 other.
  const std::vector<std::pair<int, BoundaryEdgeKind>> cases{{0, BoundaryEdgeKind::Regular},
                                                            {1, BoundaryEdgeKind::PlusQuarter},
                                                            {-1, BoundaryEdgeKind::MinusQuarter},
                                                            {2, BoundaryEdgeKind::Other},
                                                            {-2, BoundaryEdgeKind::Other}};
  for (const auto& [k, kind] : cases) {
    const SectorCase c = sector_case(kPi, k, kAxisFrame);
    ASSERT_EQ(c.axis_edges.size(), 1u);
    const int e = c.axis_edges[0];
    ASSERT_TRUE(c.topo.edge_boundary[e]);
    int hexes = -5;
    EXPECT_EQ(classify_boundary_edge_3d(c.mesh, c.topo, c.field, e, 30.0, &hexes), kind) << "k = " << k;
    if (k >= -1 && k <= 1) EXPECT_EQ(hexes, 2 - k) << "k = " << k;
    // In the whole analysis: listed apart from the interior edges, with its kind (the
    // synthetic field does not hold the normals of the curved rim, so only the axis
    // edge is looked at).
    const SingularEdges3D S = singular_edges_3d(c.mesh, c.topo, c.field);
    for (const auto& s : S.edges) EXPECT_FALSE(c.topo.edge_boundary[s.edge]);
    int listed = 0;
    for (const auto& b : S.boundary_edges) {
      if (b.edge != e) continue;
      ++listed;
      EXPECT_EQ(b.kind, kind) << "k = " << k;
    }
    EXPECT_EQ(listed, kind == BoundaryEdgeKind::Regular ? 0 : 1) << "k = " << k;
    EXPECT_GT(S.boundary_checked, 0);
    EXPECT_EQ(S.boundary_plus + S.boundary_minus + S.boundary_other, static_cast<int>(S.boundary_edges.size()));
  }
}

TEST(SingularEdges3D, BoundaryEdgeHexCountIsInvariantUnderMotionsAndReflections) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(0, 0) = -1;
  for (const Eigen::Matrix3d& M : {rot, mirror, Eigen::Matrix3d(rot * mirror)}) {
    for (int k : {0, 1, -1}) {
      const SectorCase c = sector_case(kPi, k, kAxisFrame, M);
      int hexes = 0;
      classify_boundary_edge_3d(c.mesh, c.topo, c.field, c.axis_edges.at(0), 30.0, &hexes);
      EXPECT_EQ(hexes, 2 - k) << "k = " << k;
    }
  }
}

TEST(SingularEdges3D, SkewedBoundaryFramesCountHexesByTheirOwnSectors) {
  // A frame holding the face normal y, its second direction beta (ccw about z) from it
  // in the plane across the edge, its third along the edge. Its transverse lines cut
  // the plane into sectors of beta and 180 - beta deg. Turned across the half disk by
  // 180 - beta it ends with the second direction on the normal, one sector taken
  // away: 1 hex (+1/4); turned by -beta, one sector added: 3 hexes (-1/4); by 180 deg,
  // two sectors: other. Rounded to quarter turns, beta = 30 deg would read -30 deg as
  // no turn and 150 deg as two.
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity();
  mirror(0, 0) = -1;
  for (double beta_deg : {15.0, 30.0, 60.0, 120.0, 160.0}) {
    const double beta = deg2rad(beta_deg);
    // y turned by beta counter-clockwise about z: (-sin beta, cos beta, 0).
    const std::array<Vec3, 3> frame{Vec3(0, 1, 0), Vec3(-std::sin(beta), std::cos(beta), 0),
                                    Vec3(0.1, -0.05, 1).normalized()};
    const std::vector<std::tuple<double, BoundaryEdgeKind, int>> cases{
        {0.0, BoundaryEdgeKind::Regular, 2},
        {kPi - beta, BoundaryEdgeKind::PlusQuarter, 1},
        {-beta, BoundaryEdgeKind::MinusQuarter, 3},
        {kPi, BoundaryEdgeKind::Other, -1},
        {-kPi, BoundaryEdgeKind::Other, 4}};
    for (const auto& [turn, kind, n] : cases) {
      for (const Eigen::Matrix3d& M : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), rot, mirror}) {
        const SectorCase c = sector_turn(kPi, turn, frame, M);
        int hexes = -5;
        EXPECT_EQ(classify_boundary_edge_3d(c.mesh, c.topo, c.field, c.axis_edges.at(0), 30.0, &hexes), kind)
            << "beta " << beta_deg << " turn " << rad2deg(turn);
        EXPECT_EQ(hexes, n) << "beta " << beta_deg << " turn " << rad2deg(turn);
      }
    }
  }
}

TEST(SingularEdges3D, SkewedFramesOnABoundaryAndSharpEdges) {
  // A skewed frame holding the face normal y (the second direction 60 deg from it, the
  // third tilted off the axis) is regular on a flat boundary; a sector of 90 or 300 deg
  // is a sharp feature edge and is left to the constraints (hexes = 0).
  const std::array<Vec3, 3> skewed{Vec3(0, 1, 0), Vec3(std::sin(deg2rad(60)), std::cos(deg2rad(60)), 0),
                                   Vec3(0.1, 0.2, 1).normalized()};
  const SectorCase flat = sector_case(kPi, 0, skewed);
  int hexes = 0;
  EXPECT_EQ(classify_boundary_edge_3d(flat.mesh, flat.topo, flat.field, flat.axis_edges.at(0), 30.0, &hexes),
            BoundaryEdgeKind::Regular);
  EXPECT_EQ(hexes, 2);
  // Slightly curved (dihedral 170 deg, under the feature angle): still checked.
  const SectorCase bent = sector_case(deg2rad(170), 0, kAxisFrame);
  EXPECT_EQ(classify_boundary_edge_3d(bent.mesh, bent.topo, bent.field, bent.axis_edges.at(0), 30.0, &hexes),
            BoundaryEdgeKind::Regular);
  EXPECT_EQ(hexes, 2);
  for (double deg : {90.0, 300.0}) {
    const SectorCase sharp = sector_case(deg2rad(deg), 0, kAxisFrame);
    EXPECT_EQ(classify_boundary_edge_3d(sharp.mesh, sharp.topo, sharp.field, sharp.axis_edges.at(0), 30.0, &hexes),
              BoundaryEdgeKind::Regular);
    EXPECT_EQ(hexes, 0) << deg << " deg";
    EXPECT_GT(singular_edges_3d(sharp.mesh, sharp.topo, sharp.field).boundary_skipped, 0);
  }
}

TEST(FrameStats3D, AnglesDegenerateFramesAndResiduals) {
  FrameField3D F;
  F.dirs.push_back({Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
  F.dirs.push_back({Vec3(1, 0, 0), Vec3(std::cos(deg2rad(60)), std::sin(deg2rad(60)), 0), Vec3(0, 0, 1)});
  F.dirs.push_back({Vec3(1, 0, 0), Vec3(std::cos(deg2rad(5)), -std::sin(deg2rad(5)), 0), Vec3(0, 0, 1)});
  Constraints3D C;
  C.facets.resize(3);
  for (auto& c : C.facets) c.dir.fill(Vec3::Zero());
  C.facets[0].count = 2;
  C.facets[0].dir[0] = Vec3(-2, 0, 0);  // same line as the field's first direction
  C.facets[0].dir[1] = Vec3(0, std::cos(0.01), std::sin(0.01));
  const FrameStats3D s = frame_stats_3d(F, C);
  EXPECT_NEAR(s.min_angle_deg, 5, 1e-9);
  EXPECT_NEAR(s.max_min_angle_deg, 90, 1e-9);
  EXPECT_NEAR(s.mean_min_angle_deg, (90 + 60 + 5) / 3.0, 1e-9);
  EXPECT_EQ(s.degenerate, 1);
  EXPECT_EQ(s.fixed_directions, 2);
  EXPECT_NEAR(s.max_residual, 1 - std::cos(0.01), 1e-12);
  EXPECT_EQ(frame_stats_3d(F, C, 4.0).degenerate, 0);
}

namespace {

// Orthogonal frame turning by a third of a turn about the diagonal (1, 1, 1) over a
// full loop: the loop ends with the three directions cyclically exchanged.
FrameOf diagonal_third_turn() {
  return [](double phi) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(phi / 3, Vec3(1, 1, 1).normalized()).toRotationMatrix();
    return std::array<Vec3, 3>{R.col(0), R.col(1), R.col(2)};
  };
}

// Five unrelated skewed frames, one per fifth of the loop; with `flat` >= 0 that frame's
// third direction is put in the plane of its first two (no orientation).
FrameOf five_unrelated_frames(int flat = -1) {
  static const double d[5][3][3] = {
      {{-0.381, -0.504, -0.775}, {-0.192, 0.647, -0.738}, {-0.143, 0.597, 0.79}},
      {{0.729, 0.222, -0.647}, {-0.671, 0.027, -0.741}, {-0.463, 0.613, 0.64}},
      {{-0.062, 0.935, -0.349}, {-0.176, 0.241, 0.954}, {-0.669, 0.615, 0.418}},
      {{0.829, -0.275, -0.487}, {-0.648, -0.513, 0.563}, {0.208, 0.817, 0.538}},
      {{-0.411, -0.207, 0.888}, {0.715, 0.54, 0.445}, {-0.335, -0.796, 0.505}}};
  return [flat](double phi) {
    const int r = std::min(4, static_cast<int>(phi / (2 * kPi / 5)));
    std::array<Vec3, 3> f;
    for (int i = 0; i < 3; ++i) f[i] = Vec3(d[r][i][0], d[r][i][1], d[r][i][2]).normalized();
    if (r == flat) f[2] = (f[0] + f[1]).normalized();
    return f;
  };
}

// Four valid narrow frames (two directions 15 to 21 deg apart, the third across), one
// per quarter of the loop: the same frame with every direction moved by a few degrees.
// The largest dots alone exchange the two narrow directions on the way round and
// compose to a mirror image (u and v exchanged, every sign kept); matched as frames,
// by orientation, the loop closes on the identity.
FrameOf four_noisy_narrow_frames() {
  static const double d[4][3][3] = {
      {{0.9818, -0.046, -0.1845}, {0.9685, 0.2488, -0.0021}, {0.1706, 0.0102, 0.9853}},
      {{0.9955, 0.0437, -0.0837}, {0.939, 0.3375, 0.0664}, {-0.051, -0.0382, 0.998}},
      {{0.9909, -0.0214, 0.1332}, {0.9809, 0.1929, -0.0239}, {0.0135, 0.12, 0.9927}},
      {{0.9353, -0.0764, 0.3456}, {0.9931, 0.1128, 0.0324}, {0.0981, 0.0526, 0.9938}}};
  return [](double phi) {
    const int r = std::min(3, static_cast<int>(phi / (kPi / 2)));
    std::array<Vec3, 3> f;
    for (int i = 0; i < 3; ++i) f[i] = Vec3(d[r][i][0], d[r][i][1], d[r][i][2]).normalized();
    return f;
  };
}

OtherEdgeType axis_other_type(const Fan& f, const FrameField3D& F) {
  OtherEdgeType t = OtherEdgeType::None;
  EXPECT_EQ(classify_edge_3d(f.mesh, f.topo, F, f.axis_edges.at(0), &t), EdgeKind::Other);
  const SingularEdges3D S = singular_edges_3d(f.mesh, f.topo, F);
  EXPECT_EQ(S.other, 1);
  EXPECT_EQ(S.other_by_type[static_cast<int>(t)], 1);
  int sum = 0;
  for (int n : S.other_by_type) sum += n;
  EXPECT_EQ(sum, S.other);
  return t;
}

}  // namespace

// Every "other" edge is typed by what its composed matching is (OtherEdgeType), and the
// counts by type add up to the other count.
TEST(SingularEdges3D, OtherEdgesAreTypedByTheirComposedMatching) {
  const Fan f = make_fan(test::prism_fan(16), 1);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, quarter_turns(2))), OtherEdgeType::HalfTurn);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, quarter_turns(-2))), OtherEdgeType::HalfTurn);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, quarter_turns(3))), OtherEdgeType::ThreeQuarterTurn);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, quarter_turns(-3))), OtherEdgeType::ThreeQuarterTurn);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, quarter_turns(4))), OtherEdgeType::WholeTurn);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, sheared(quarter_turns(4)))), OtherEdgeType::WholeTurn);
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, diagonal_third_turn())), OtherEdgeType::ThreeCycle);
  // An improper composition needs a frame without orientation on the ring.
  EXPECT_EQ(axis_other_type(f, field_on(f.mesh, five_unrelated_frames(1))), OtherEdgeType::Jump);
  // A valence 3 or 5 edge, or a regular one, has no type.
  for (int k : {0, 1, -1}) {
    OtherEdgeType t = OtherEdgeType::HalfTurn;
    classify_edge_3d(f.mesh, f.topo, field_on(f.mesh, quarter_turns(k)), f.axis_edges.at(0), &t);
    EXPECT_EQ(t, OtherEdgeType::None) << k;
  }
  EXPECT_STREQ(other_edge_type_name(OtherEdgeType::ThreeCycle), "three_cycle");
  EXPECT_STREQ(other_edge_type_name(OtherEdgeType::Jump), "jump");
}

// The matching keeps the orientation of valid frames (singular_edges_3d.cpp), so no ring
// of them composes to a mirror image: narrow frames that each direction's largest dot
// would exchange close on the identity, and even unrelated valid frames compose to a
// proper matching.
TEST(SingularEdges3D, FramesAreMatchedWholeSoNarrowFramesDoNotJump) {
  const Fan f = make_fan(test::prism_fan(16), 1);
  const FrameField3D narrow = field_on(f.mesh, four_noisy_narrow_frames());
  for (const auto& fr : narrow.dirs) ASSERT_FALSE(degenerate_frame_3d(fr, deg2rad(10.0)));
  EXPECT_EQ(axis_kind(f, narrow), EdgeKind::Regular);
  // The same under a rotation and a scaling of the whole (the matching uses the frames
  // alone).
  const Eigen::Matrix3d R = 2.5 * Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  RawMesh moved = test::prism_fan(16);
  for (auto& p : moved.points) p = R * p + Vec3(3, -1, 2);
  const Fan g = make_fan(moved, 1);
  EXPECT_EQ(axis_kind(g, field_on(g.mesh, four_noisy_narrow_frames(), R, Vec3(3, -1, 2))), EdgeKind::Regular);
  OtherEdgeType t = OtherEdgeType::None;
  classify_edge_3d(f.mesh, f.topo, field_on(f.mesh, five_unrelated_frames()), f.axis_edges.at(0), &t);
  EXPECT_NE(t, OtherEdgeType::Jump);
}
