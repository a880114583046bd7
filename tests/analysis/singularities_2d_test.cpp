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

}  // namespace

TEST(Singularities2D, ConstantFieldIsRegular) {
  const TriMesh2D m = test::polygon_fan(24);
  const TriTopology T = build_tri_topology(m);
  const auto F = field_on(m, [](double) { return 0.2; }, [](double) { return 1.0; });
  EXPECT_EQ(vertex_index_quarters_2d(m, T, F, 0), 0);
  EXPECT_TRUE(singularities_2d(m, T, F).empty());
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
  const auto sing = singularities_2d(m, T, G);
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
