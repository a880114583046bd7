// Facts of the 3D spherical-harmonic representation (Desobry et al. Eq. 9; MATH.md sec. 3).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "skewframe/representation/sh_3d.h"

using namespace skewframe;

namespace {

// Gauss-Legendre nodes in cos(theta) times uniform phi: exact for polynomials of degree
// < 2n on the sphere.
struct SphereQuadrature {
  std::vector<Vec3> p;
  std::vector<double> w;
  explicit SphereQuadrature(int n) {
    // Gauss-Legendre by Newton on P_n.
    for (int i = 0; i < n; ++i) {
      double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
      double dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = x;
        for (int k = 2; k <= n; ++k) { const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k; p0 = p1; p1 = p2; }
        dp = n * (x * p1 - p0) / (x * x - 1);
        x -= p1 / dp;
      }
      const double wi = 2 / ((1 - x * x) * dp * dp);
      const int m = 2 * n;
      for (int j = 0; j < m; ++j) {
        const double phi = 2 * kPi * j / m, r = std::sqrt(1 - x * x);
        p.emplace_back(r * std::cos(phi), r * std::sin(phi), x);
        w.push_back(wi * 2 * kPi / m);
      }
    }
  }
};

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> N;
  return Eigen::Quaterniond(N(rng), N(rng), N(rng), N(rng)).normalized().toRotationMatrix();
}

}  // namespace

TEST(SphericalHarmonics, BandsTwoAndFourAreOrthonormal) {
  SphereQuadrature q(12);
  Eigen::Matrix<double, 14, 14> G = Eigen::Matrix<double, 14, 14>::Zero();
  for (std::size_t k = 0; k < q.p.size(); ++k) {
    Eigen::Matrix<double, 14, 1> y;
    y << sh2(q.p[k]), sh4(q.p[k]);
    G += q.w[k] * y * y.transpose();
  }
  EXPECT_LT((G - Eigen::Matrix<double, 14, 14>::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SphericalHarmonics, AreHarmonicHomogeneousPolynomials) {
  // Homogeneous of degree l: Y(s p) = s^l Y(p); harmonic: each band is orthogonal to
  // r^2 (lower bands), checked by the exact zonal expansion below.
  const Vec3 p(0.3, -1.2, 0.7);
  EXPECT_LT((sh2(2.5 * p) - 6.25 * sh2(p)).norm(), 1e-12);
  EXPECT_LT((sh4(2.5 * p) - std::pow(2.5, 4) * sh4(p)).norm(), 1e-10);
}

TEST(SphericalHarmonics, ZonalExpansionHasRatios63to36to8) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N;
  for (int rep = 0; rep < 20; ++rep) {
    const Vec3 u = Vec3(N(rng), N(rng), N(rng)).normalized(), s = Vec3(N(rng), N(rng), N(rng)).normalized();
    const double unit = 4 * kPi / 315;
    const double y00 = 1 / (2 * std::sqrt(kPi));
    const double rhs = unit * (63 * y00 * y00 + 36 * sh2(u).dot(sh2(s)) + 8 * sh4(u).dot(sh4(s)));
    EXPECT_NEAR(std::pow(u.dot(s), 4), rhs, 1e-13);
  }
  EXPECT_DOUBLE_EQ(kGeometricBand2Weight, (36.0 / 8.0) * (36.0 / 8.0));
}

TEST(SphericalHarmonics, BandTwoVanishesIffTheFrameIsOrthonormal) {
  std::mt19937 rng(5);
  for (int rep = 0; rep < 20; ++rep) {
    const Eigen::Matrix3d Q = random_rotation(rng);
    const auto c = frame_coefficients_3d({Q.col(0), Q.col(1), Q.col(2)});
    EXPECT_LT(c.c2.norm(), 1e-13);
    // Band 4 of an orthonormal frame is the rotated reference vector.
    EXPECT_LT((c.c4 - band4_rotation(Q) * reference_octahedral_band4()).norm(), 1e-12);
    // Skew one direction: band 2 no longer vanishes.
    const Vec3 w = (Q.col(2) + 0.3 * Q.col(0)).normalized();
    EXPECT_GT(frame_coefficients_3d({Q.col(0), Q.col(1), w}).c2.norm(), 1e-2);
  }
}

TEST(SphericalHarmonics, Band4RotationsAreOrthogonalAndCompose) {
  std::mt19937 rng(7);
  for (int rep = 0; rep < 10; ++rep) {
    const Eigen::Matrix3d A = random_rotation(rng), B = random_rotation(rng);
    const Mat9 DA = band4_rotation(A), DB = band4_rotation(B);
    EXPECT_LT((DA.transpose() * DA - Mat9::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((band4_rotation(A * B) - DA * DB).cwiseAbs().maxCoeff(), 1e-12);
    const Vec3 p(0.2, -0.5, 0.9);
    EXPECT_LT((sh4(A * p) - DA * sh4(p)).norm(), 1e-12);
  }
}

namespace {

// Points at which the Jacobians are checked: random directions at radii 0.3 to 3 (the
// harmonics are evaluated off the unit sphere too), plus the scaled coordinate axes and
// a few points on coordinate planes, where several partial derivatives vanish.
std::vector<Vec3> jacobian_test_points() {
  std::mt19937 rng(11);
  std::normal_distribution<double> N;
  std::uniform_real_distribution<double> radius(0.3, 3.0);
  std::vector<Vec3> pts;
  for (int rep = 0; rep < 1000; ++rep) pts.push_back(radius(rng) * Vec3(N(rng), N(rng), N(rng)).normalized());
  for (const double r : {0.3, 1.0, 3.0})
    for (int k = 0; k < 3; ++k) {
      pts.push_back(r * Vec3::Unit(k));
      pts.push_back(-r * Vec3::Unit(k));
    }
  pts.emplace_back(0.7, -1.3, 0.0);
  pts.emplace_back(0.0, 2.1, -0.4);
  pts.emplace_back(-1.6, 0.0, 0.9);
  return pts;
}

// Central differences with a step relative to |p|. For these polynomials of degree <= 4
// the truncation error is h^2/6 f''' (about 1e-11 relative at h = 1e-5 |p|) and the
// rounding error about 1e-16 / 1e-5: both far below the 1e-7 tolerance.
template <class Mat, class F>
void expect_jacobian_matches_central_differences(const Vec3& p, const Mat& J, F f) {
  const double h = 1e-5 * p.norm();
  Mat fd;
  for (int k = 0; k < 3; ++k) {
    Vec3 a = p, b = p;
    a[k] += h;
    b[k] -= h;
    fd.col(k) = (f(a) - f(b)) / (2 * h);
  }
  EXPECT_LE((J - fd).norm(), 1e-7 * J.norm()) << "p = " << p.transpose();
}

}  // namespace

TEST(SphericalHarmonics, JacobiansMatchCentralDifferencesOnAndOffTheUnitSphere) {
  for (const Vec3& p : jacobian_test_points()) {
    Vec5 v2;
    Mat53 J2;
    Vec9 v4;
    Mat93 J4;
    sh2_with_gradient(p, v2, J2);
    sh4_with_gradient(p, v4, J4);
    expect_jacobian_matches_central_differences(p, J2, [](const Vec3& q) { return sh2(q); });
    expect_jacobian_matches_central_differences(p, J4, [](const Vec3& q) { return sh4(q); });
  }
}

TEST(SphericalHarmonics, JacobiansSatisfyEulersIdentityForHomogeneousPolynomials) {
  // Y_l is homogeneous of degree l, so J(p) p = l Y_l(p). By the addition theorem
  // |Y_l(p)| = sqrt((2l+1)/(4pi)) |p|^l, never small away from 0: the relative test is
  // well posed at every point.
  for (const Vec3& p : jacobian_test_points()) {
    Vec5 v2;
    Mat53 J2;
    Vec9 v4;
    Mat93 J4;
    sh2_with_gradient(p, v2, J2);
    sh4_with_gradient(p, v4, J4);
    const double r2 = p.squaredNorm();
    EXPECT_NEAR(v2.norm(), std::sqrt(5 / (4 * kPi)) * r2, 1e-13 * r2);
    EXPECT_NEAR(v4.norm(), std::sqrt(9 / (4 * kPi)) * r2 * r2, 1e-13 * r2 * r2);
    EXPECT_LE((J2 * p - 2 * v2).norm(), 1e-12 * 2 * v2.norm()) << "p = " << p.transpose();
    EXPECT_LE((J4 * p - 4 * v4).norm(), 1e-12 * 4 * v4.norm()) << "p = " << p.transpose();
  }
}

TEST(SphericalHarmonics, ValuesReturnedWithTheJacobiansAreExactlyTheHarmonics) {
  for (const Vec3& p : jacobian_test_points()) {
    Vec5 v2;
    Mat53 J2;
    Vec9 v4;
    Mat93 J4;
    sh2_with_gradient(p, v2, J2);
    sh4_with_gradient(p, v4, J4);
    EXPECT_TRUE(v2 == sh2(p)) << "p = " << p.transpose();
    EXPECT_TRUE(v4 == sh4(p)) << "p = " << p.transpose();
  }
}
