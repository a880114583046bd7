// Singularity indices by matched rotation (MATH.md sec. 6) on synthetic fields whose
// index is known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "skewframe/analysis/singularities_2d.h"
#include "support/grid_mesh.h"

using namespace skewframe;

namespace {

// Frames given by their two line angles as functions of the polar angle of the centroid.
template <class A, class B>
FrameField2D field_on(const TriMesh2D& m, A ua, B va) {
  FrameField2D F;
  F.resize(m.num_facets());
  for (int t = 0; t < m.num_facets(); ++t) {
    const Vec2 c = m.centroid(t);
    double phi = std::atan2(c.y(), c.x());
    if (phi < 0) phi += 2 * kPi;
    F.ub[t] = double_angle_of(ua(phi));
    F.vb[t] = double_angle_of(va(phi));
  }
  return F;
}

// Reference: winding number of the PolyVector constant coefficient ub * vb, over 4.
double winding_index(const TriMesh2D& m, const FrameField2D& F) {
  // The fan's triangles are already in counter-clockwise order around the centre.
  double w = 0;
  const int n = m.num_facets();
  for (int t = 0; t < n; ++t) {
    const int s = (t + 1) % n;
    const std::complex<double> a(F.ub[t].x(), F.ub[t].y()), b(F.vb[t].x(), F.vb[t].y());
    const std::complex<double> c(F.ub[s].x(), F.ub[s].y()), d(F.vb[s].x(), F.vb[s].y());
    w += std::arg((c * d) / (a * b));
  }
  return w / (2 * kPi) / 4;
}

// The interior singularities only (the fans' boundaries carry fields that are not
// aligned with them, so their boundary terms are arbitrary).
std::vector<Singularity2D> interior(std::vector<Singularity2D> s) {
  std::erase_if(s, [](const Singularity2D& x) { return x.boundary; });
  return s;
}

}  // namespace

TEST(Singularities2D, ConstantFieldIsRegular) {
  const TriMesh2D m = test::polygon_fan(24);
  const TriTopology T = build_tri_topology(m);
  const auto F = field_on(m, [](double) { return 0.2; }, [](double) { return 1.0; });
  EXPECT_EQ(vertex_index_quarters_2d(m, T, F, 0), 0);
  EXPECT_TRUE(interior(singularities_2d(m, T, F)).empty());
}

TEST(Singularities2D, OrthogonalCrossIndices) {
  const TriMesh2D m = test::polygon_fan(40);
  const TriTopology T = build_tri_topology(m);
  for (int k = -3; k <= 3; ++k) {
    // Cross field turning by k pi/2 around the loop: index k/4.
    auto a = [k](double phi) { return k * phi / 4; };
    auto b = [k](double phi) { return k * phi / 4 + kPi / 2; };
    const auto F = field_on(m, a, b);
    EXPECT_EQ(vertex_index_quarters_2d(m, T, F, 0), k) << "k = " << k;
    EXPECT_NEAR(winding_index(m, F), k / 4.0, 1e-9);
  }
}

TEST(Singularities2D, SkewedFrameWhoseDirectionsSwapHasAQuarterIndex) {
  // u turns from 0 to 60 deg while v turns from 60 to 180 deg: after the loop the two
  // directions have swapped. Neither rotation alone (60 or 120 deg) is a multiple of
  // 90 deg, but their average is 90 deg: index +1/4.
  const TriMesh2D m = test::polygon_fan(60);
  const TriTopology T = build_tri_topology(m);
  const double s = kPi / 3;
  auto u = [s](double phi) { return s * phi / (2 * kPi); };
  auto v = [s](double phi) { return s + (kPi - s) * phi / (2 * kPi); };
  const auto F = field_on(m, u, v);
  EXPECT_EQ(vertex_index_quarters_2d(m, T, F, 0), 1);
  EXPECT_NEAR(winding_index(m, F), 0.25, 1e-9);
  // The mirrored field has index -1/4.
  const auto G = field_on(m, [&](double phi) { return -u(phi); }, [&](double phi) { return -v(phi); });
  EXPECT_EQ(vertex_index_quarters_2d(m, T, G, 0), -1);
  const auto sing = interior(singularities_2d(m, T, G));
  ASSERT_EQ(sing.size(), 1u);
  EXPECT_EQ(sing[0].vertex, 0);
  EXPECT_DOUBLE_EQ(sing[0].index, -0.25);
  EXPECT_FALSE(sing[0].boundary);
}

TEST(Singularities2D, HalfIndexWhenBothLinesTurnByPiWithoutSwap) {
  const TriMesh2D m = test::polygon_fan(60);
  const TriTopology T = build_tri_topology(m);
  const auto F = field_on(m, [](double phi) { return phi / 2; }, [](double phi) { return phi / 2 + 1.0; });
  EXPECT_EQ(vertex_index_quarters_2d(m, T, F, 0), 2);
}

TEST(Singularities2D, IndexDoesNotDependOnWhereTheLoopStarts) {
  // Skewed swap field with the fan's triangle order rotated: same index.
  for (int shift : {0, 7, 23}) {
    const TriMesh2D m = test::polygon_fan(36, shift);
    const TriTopology T = build_tri_topology(m);
    const double s = 0.4;
    const auto F = field_on(m, [s](double phi) { return s * phi / (2 * kPi); },
                            [s](double phi) { return s + (kPi - s) * phi / (2 * kPi); });
    EXPECT_EQ(vertex_index_quarters_2d(m, T, F, 0), 1) << "shift " << shift;
  }
}

namespace {

// Frames on a grid mesh, given by two line angles as functions of the position.
template <class A, class B>
FrameField2D field_at(const TriMesh2D& m, A ua, B va) {
  FrameField2D F;
  F.resize(m.num_facets());
  for (int t = 0; t < m.num_facets(); ++t) {
    const Vec2 c = m.centroid(t);
    F.ub[t] = double_angle_of(ua(c));
    F.vb[t] = double_angle_of(va(c));
  }
  return F;
}

int vertex_at(const TriMesh2D& m, Vec2 p) {
  for (int v = 0; v < m.num_vertices(); ++v) {
    if ((m.vertices[v] - p).norm() < 1e-12) return v;
  }
  return -1;
}

}  // namespace

TEST(Singularities2D, BoundaryTermsOfAConstantFieldAreTheCornerTermsAndSumToChi) {
  // Square, constant axis-aligned cross: every corner is filled by one quad (+1/4),
  // every other boundary point by two (0); Poincare-Hopf: the terms sum to chi = 1.
  const TriMesh2D m = test::grid_mesh(6, 6);
  const TriTopology T = build_tri_topology(m);
  const auto F = field_at(m, [](Vec2) { return 0.0; }, [](Vec2) { return kPi / 2; });
  int sum = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (!T.boundary_vertex[v]) continue;
    const int q = boundary_vertex_index_quarters_2d(m, T, F, v);
    const Vec2 p = m.vertices[v];
    const bool corner = (p.x() == 0 || p.x() == 1) && (p.y() == 0 || p.y() == 1);
    EXPECT_EQ(q, corner ? 1 : 0) << "vertex " << v;
    sum += q;
  }
  EXPECT_EQ(sum, 4 * T.euler_characteristic());
}

TEST(Singularities2D, SkewedCornersCountTheSectorsOfTheFrame) {
  // A 60 deg parallelogram with the constant frame of its edges: the 60 and the 120 deg
  // corners are each filled by one skewed quad (+1/4), so the terms still sum to 4 chi.
  const Vec2 e2(std::cos(kPi / 3), std::sin(kPi / 3));
  const TriMesh2D m = test::grid_mesh(5, 5, Vec2(1, 0), e2);
  const TriTopology T = build_tri_topology(m);
  const auto F = field_at(m, [](Vec2) { return 0.0; }, [](Vec2) { return kPi / 3; });
  for (const Vec2& c : std::vector<Vec2>{Vec2(0, 0), Vec2(1, 0), e2, Vec2(Vec2(1, 0) + e2)}) {
    EXPECT_EQ(boundary_vertex_index_quarters_2d(m, T, F, vertex_at(m, c)), 1) << c.transpose();
  }
  int sum = 0;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (T.boundary_vertex[v]) sum += boundary_vertex_index_quarters_2d(m, T, F, v);
  }
  EXPECT_EQ(sum, 4);
}

TEST(Singularities2D, BoundarySingularitiesOnAStraightEdge) {
  // A half disk fanned around the centre of its straight edge; the cross is aligned with
  // the edge on its first and last triangles and turns by +-pi/2 in between: one quad
  // (+1/4) or three quads (-1/4) at the centre, a boundary singularity.
  const int n = 24;
  RawMesh raw;
  raw.source = "half fan";
  raw.points.emplace_back(0, 0, 0);
  for (int j = 0; j <= n; ++j) raw.points.emplace_back(std::cos(kPi * j / n), std::sin(kPi * j / n), 0);
  for (int j = 0; j < n; ++j) raw.triangles.push_back({0, j + 1, j + 2});
  const TriMesh2D m = planar_tri_mesh(raw);
  const TriTopology T = build_tri_topology(m);
  const int v = vertex_at(m, Vec2(0, 0));
  ASSERT_GE(v, 0);
  for (int sense : {1, -1}) {
    FrameField2D F;
    F.resize(m.num_facets());
    for (int t = 0; t < m.num_facets(); ++t) {
      const Vec2 c = m.centroid(t);
      const int j = std::clamp(static_cast<int>(std::atan2(c.y(), c.x()) / (kPi / n)), 0, n - 1);
      const double a = sense * (kPi / 2) * j / (n - 1);
      F.ub[t] = double_angle_of(a);
      F.vb[t] = double_angle_of(a + kPi / 2);
    }
    EXPECT_EQ(boundary_vertex_index_quarters_2d(m, T, F, v), sense);
    bool found = false;
    for (const auto& s : singularities_2d(m, T, F, {})) {
      if (s.vertex == v) { found = true; EXPECT_TRUE(s.boundary); EXPECT_EQ(s.index, 0.25 * sense); }
    }
    EXPECT_TRUE(found);
  }
}
