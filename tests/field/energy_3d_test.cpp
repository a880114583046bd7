// 3D energies: gradient against finite differences, zero for constant fields, invariance
// when all frames are rotated together (Desobry et al. Eq. 9 with the geometric band
// weight; MATH.md secs. 3-4).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "skewframe/field/energy_3d.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

struct Fixture {
  TetMesh mesh = build_tet_mesh(test::grid_box(2, 2, 2));
  TetTopology topo = build_tet_topology(mesh);
};

Eigen::VectorXd random_state(int nk, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.1, 1.1);
  Eigen::VectorXd X(9 * nk);
  for (int i = 0; i < X.size(); ++i) X[i] = U(rng);
  return X;
}

}  // namespace

TEST(Energy3D, GradientMatchesFiniteDifferences) {
  Fixture s;
  for (auto weighting : {PairWeighting::Uniform, PairWeighting::Geometric}) {
    SmoothnessEnergy3D E(facet_pairs_3d(s.mesh, s.topo, weighting), s.mesh.num_facets(), 0.8);
    const Eigen::VectorXd X = random_state(s.mesh.num_facets(), 2);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
    E.evaluate(X, &g);
    const double h = 1e-6;
    double worst = 0;
    for (int i = 0; i < X.size(); ++i) {
      Eigen::VectorXd xp = X, xm = X;
      xp[i] += h;
      xm[i] -= h;
      const double fd = (E.evaluate(xp, nullptr) - E.evaluate(xm, nullptr)) / (2 * h);
      worst = std::max(worst, std::abs(fd - g[i]) / std::max(1.0, std::abs(fd)));
    }
    EXPECT_LT(worst, 1e-6);
  }
  // E_b in 3D slots.
  const Eigen::VectorXd X = random_state(s.mesh.num_facets(), 4);
  const std::vector<int> slots{0, 4, 8, 13};
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
  unit_norm_energy(X, slots, &g, 100.0, 3);
  for (int i = 0; i < X.size(); ++i) {
    Eigen::VectorXd xp = X, xm = X;
    xp[i] += 1e-6;
    xm[i] -= 1e-6;
    const double fd = (unit_norm_energy(xp, slots, nullptr, 100.0, 3) - unit_norm_energy(xm, slots, nullptr, 100.0, 3)) / 2e-6;
    EXPECT_NEAR(fd, g[i], 1e-5 * std::max(1.0, std::abs(fd)));
  }
}

TEST(Energy3D, ConstantFieldsHaveZeroEnergyAndBandsAddUp) {
  Fixture s;
  const int nk = s.mesh.num_facets();
  FrameField3D F;
  F.dirs.assign(nk, {Vec3(1, 0.2, 0).normalized(), Vec3(0.1, 1, 0.3).normalized(), Vec3(0, 0, 1)});
  SmoothnessEnergy3D E(facet_pairs_3d(s.mesh, s.topo, PairWeighting::Uniform), nk, 1.0);
  EXPECT_EQ(E.evaluate(pack_field_3d(F), nullptr), 0.0);
  const Eigen::VectorXd X = random_state(nk, 6);
  const EnergyBands b = E.bands(X);
  EXPECT_NEAR(b.total, E.evaluate(X, nullptr), 1e-10 * b.total);
  double sum = 0;
  for (double r : E.facet_density(X)) sum += r;
  EXPECT_NEAR(sum, b.total, 1e-10 * b.total);
}

TEST(Energy3D, InvariantWhenEveryFrameIsRotated) {
  Fixture s;
  const int nk = s.mesh.num_facets();
  const Eigen::VectorXd X = random_state(nk, 8);  // non-unit vectors, as inside the MBO step
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.9, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  Eigen::VectorXd Xr = X;
  for (int k = 0; k < 3 * nk; ++k) Xr.segment<3>(3 * k) = Q * X.segment<3>(3 * k);
  SmoothnessEnergy3D E(facet_pairs_3d(s.mesh, s.topo, PairWeighting::Uniform), nk, 1.3);
  EXPECT_NEAR(E.evaluate(Xr, nullptr), E.evaluate(X, nullptr), 1e-10 * E.evaluate(X, nullptr));
}

TEST(Energy3D, LambdaOneIsTheGeometricDistance) {
  // Two tets with frames A and B: at lambda = 1, E_s times (32 pi / 315)^2 is the squared
  // L2 distance on the sphere of the polynomials sum_i <d_i, s>^4 (checked by quadrature).
  const std::array<Vec3, 3> A{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const std::array<Vec3, 3> B{Vec3(1, 0.3, 0).normalized(), Vec3(-0.2, 1, 0.4).normalized(), Vec3(0.1, 0, 1).normalized()};
  RawMesh raw;
  raw.source = "two tets";
  raw.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)};
  raw.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  const TetMesh m = build_tet_mesh(raw);
  const TetTopology T = build_tet_topology(m);
  SmoothnessEnergy3D E(facet_pairs_3d(m, T, PairWeighting::Uniform), 2, 1.0);
  FrameField3D F;
  F.dirs = {A, B};
  const double e = E.evaluate(pack_field_3d(F), nullptr);
  // Midpoint product quadrature in (theta, phi): accurate to about 1e-3 here.
  double l2 = 0;
  const int n = 24;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 2 * n; ++j) {
      const double th = kPi * (i + 0.5) / n, ph = kPi * j / n;
      const Vec3 s(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      double d = 0;
      for (int k = 0; k < 3; ++k) d += std::pow(A[k].dot(s), 4) - std::pow(B[k].dot(s), 4);
      l2 += d * d * std::sin(th) * (kPi / n) * (kPi / n);
    }
  }
  // <u,s>^4 = ... + (32 pi / 315) Y4(u).Y4(s): the band-4 part of the distance is
  // (32pi/315)^2 |dc4|^2 and the band-2 part (16pi/35)^2 |dc2|^2 = (32pi/315)^2 20.25 |dc2|^2.
  const double unit = 32 * kPi / 315;
  EXPECT_NEAR(e * unit * unit, l2, 2e-3 * l2);
}
