// The per-facet principal crosses of mesh/curvature.h (Rusinkiewicz 2004) against the
// torus's exact principal curvatures: along the parallels k = cos(phi) / (R + r cos(phi)),
// along the meridians 1 / r (phi the angle around the tube). Also: zero on a planar
// domain and unchanged in angle by a rigid motion, scaled as 1 / scale^2 by a scaling.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>

#include "skewframe/mesh/curvature.h"
#include "support/surface_meshes.h"
#include "support/test_domains.h"

using namespace skewframe;
using namespace skewframe::test;

namespace {

// The angle between two 4-fold directions q (arg q = 4 theta), in degrees, in [0, 45].
double cross_angle_deg(std::complex<double> a, std::complex<double> b) {
  return std::abs(std::arg(a / b)) / 4 * 180 / M_PI;
}

}  // namespace

TEST(PrincipalCross, FollowsTheTorusPrincipalDirections) {
  const double R = 2.0, r = 0.7;
  const TriMesh2D m = build_tri_mesh(torus(R, r, 96, 32));
  ASSERT_TRUE(m.is_surface());
  const auto q = principal_cross_4(m);
  double worst = 0, worst_mag = 0;
  for (int t = 0; t < m.num_facets(); ++t) {
    const auto& f = m.triangles[t];
    const Vec3 c = (m.points[f[0]] + m.points[f[1]] + m.points[f[2]]) / 3;
    // The parallel's direction at c, in the facet's tangent basis.
    const Vec2 par = m.local(t, Vec3(-c.y(), c.x(), 0)).normalized();
    const std::complex<double> expected = std::pow(std::complex<double>(par.x(), par.y()), 4);
    worst = std::max(worst, cross_angle_deg(q[t], expected));
    const double rho = std::hypot(c.x(), c.y());
    const double cosphi = (rho - R) / r;
    const double dk = 1 / r - cosphi / (R + r * cosphi);
    worst_mag = std::max(worst_mag, std::abs(std::sqrt(std::abs(q[t])) / dk - 1));
  }
  EXPECT_LT(worst, 1.0) << "deg off the principal directions";
  EXPECT_LT(worst_mag, 0.03) << "relative error of |k1 - k2|";
}

TEST(PrincipalCross, ZeroOnAPlaneAndCovariantUnderMotionAndScaling) {
  const TriMesh2D plane = build_tri_mesh(rhombus(30.0, 0.2));
  for (const auto& z : principal_cross_4(plane)) EXPECT_EQ(z, std::complex<double>(0.0));
  const RawMesh base = torus(2.0, 0.7, 40, 14);
  const auto q0 = principal_cross_4(build_tri_mesh(base));
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.9, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const auto q1 = principal_cross_4(build_tri_mesh(transformed(base, Q, 25.0, Vec3(4, 5, 6))));
  ASSERT_EQ(q0.size(), q1.size());
  for (size_t t = 0; t < q0.size(); ++t) {
    EXPECT_NEAR(std::abs(q1[t] * 625.0 - q0[t]), 0.0, 1e-9 * (1 + std::abs(q0[t]))) << "facet " << t;
  }
}
