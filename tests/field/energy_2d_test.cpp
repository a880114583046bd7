// Energies of 2D fields: gradients against finite differences, constants have zero
// energy, the equivariant energy is rotation invariant (Desobry et al. Eqs. 2, 6).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "skewframe/field/energy_2d.h"
#include "support/grid_mesh.h"

using namespace skewframe;

namespace {

Eigen::VectorXd random_state(int nf, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  Eigen::VectorXd X(4 * nf);
  for (int i = 0; i < X.size(); ++i) X[i] = U(rng);
  return X;
}

struct Fixture {
  TriMesh2D mesh = test::grid_mesh(5, 4, Vec2(1, 0), Vec2(0.4, 0.9));
  TriTopology topo = build_tri_topology(mesh);
};

}  // namespace

TEST(Energy2D, SmoothnessGradientMatchesFiniteDifferences) {
  Fixture s;
  for (auto weighting : {PairWeighting::Uniform, PairWeighting::Geometric}) {
    for (auto form : {FourierOptions{C4Form::Equivariant, Coefficients2D::Ours},
                      FourierOptions{C4Form::Paper, Coefficients2D::Ours},
                      FourierOptions{C4Form::Equivariant, Coefficients2D::PolyVector}}) {
      SmoothnessEnergy2D E(facet_pairs_2d(s.mesh, s.topo, weighting), s.mesh.num_facets(), 1.7, form);
      const Eigen::VectorXd X = random_state(s.mesh.num_facets(), 3);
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
  }
}

TEST(Energy2D, UnitNormGradientMatchesFiniteDifferences) {
  Fixture s;
  const Eigen::VectorXd X = random_state(s.mesh.num_facets(), 5);
  std::vector<int> slots{0, 3, 7, 8, 11};
  Eigen::VectorXd g = Eigen::VectorXd::Zero(X.size());
  unit_norm_energy(X, slots, &g);
  const double h = 1e-6;
  for (int i = 0; i < X.size(); ++i) {
    Eigen::VectorXd xp = X, xm = X;
    xp[i] += h;
    xm[i] -= h;
    const double fd = (unit_norm_energy(xp, slots, nullptr) - unit_norm_energy(xm, slots, nullptr)) / (2 * h);
    EXPECT_NEAR(fd, g[i], 1e-6 * std::max(1.0, std::abs(fd)));
  }
  // Zero at unit vectors.
  Eigen::VectorXd U = X;
  for (int t = 0; t < U.size() / 2; ++t) U.segment<2>(2 * t).normalize();
  EXPECT_LT(unit_norm_energy(U, slots, nullptr), 1e-28);
}

TEST(Energy2D, ConstantFieldHasZeroEnergyAndBandsAddUp) {
  Fixture s;
  const int nf = s.mesh.num_facets();
  FrameField2D F;
  F.ub.assign(nf, double_angle_of(0.3));
  F.vb.assign(nf, double_angle_of(1.1));
  SmoothnessEnergy2D E(facet_pairs_2d(s.mesh, s.topo, PairWeighting::Uniform), nf, 1.5, {});
  EXPECT_EQ(E.evaluate(pack_field_2d(F), nullptr), 0.0);
  const Eigen::VectorXd X = random_state(nf, 9);
  const EnergyBands b = E.bands(X);
  EXPECT_NEAR(b.total, E.evaluate(X, nullptr), 1e-10 * b.total);
  EXPECT_NEAR(b.total, 1.5 * b.band2 + b.band4, 1e-10 * b.total);
  double sum = 0;
  for (double r : E.facet_density(X)) sum += r;
  EXPECT_NEAR(sum, b.total, 1e-10 * b.total);
}

TEST(Energy2D, EquivariantEnergyIsRotationInvariantPaperFormIsNot) {
  // Rotating every frame by phi rotates ub, vb by 2 phi. With non-unit vectors (as
  // inside the MBO diffusion step) only the equivariant c4 form keeps the energy.
  Fixture s;
  const int nf = s.mesh.num_facets();
  const Eigen::VectorXd X = random_state(nf, 13);
  const double phi = 0.61;
  const Eigen::Rotation2Dd R(2 * phi);
  Eigen::VectorXd Xr = X;
  for (int k = 0; k < 2 * nf; ++k) Xr.segment<2>(2 * k) = R * X.segment<2>(2 * k);
  const auto pairs = facet_pairs_2d(s.mesh, s.topo, PairWeighting::Uniform);
  SmoothnessEnergy2D eq(pairs, nf, 1.5, {C4Form::Equivariant, Coefficients2D::Ours});
  SmoothnessEnergy2D pa(pairs, nf, 1.5, {C4Form::Paper, Coefficients2D::Ours});
  EXPECT_NEAR(eq.evaluate(X, nullptr), eq.evaluate(Xr, nullptr), 1e-10 * eq.evaluate(X, nullptr));
  EXPECT_GT(std::abs(pa.evaluate(X, nullptr) - pa.evaluate(Xr, nullptr)), 1e-3 * pa.evaluate(X, nullptr));
}

TEST(Energy2D, GeometricWeightsAreEdgeLengthOverCentroidDistance) {
  Fixture s;
  const auto pairs = facet_pairs_2d(s.mesh, s.topo, PairWeighting::Geometric);
  ASSERT_EQ(pairs.size(), s.topo.pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const int e = s.topo.pairs[k];
    const double len = (s.mesh.vertices[s.topo.edges[e][0]] - s.mesh.vertices[s.topo.edges[e][1]]).norm();
    const double d = (s.mesh.centroid(pairs[k].i) - s.mesh.centroid(pairs[k].j)).norm();
    EXPECT_NEAR(pairs[k].w, len / d, 1e-14);
  }
  // Scale invariance: the geometric weights do not change when the mesh is scaled.
  TriMesh2D big = test::grid_mesh(5, 4, Vec2(1000, 0), Vec2(400, 900));
  const auto pb = facet_pairs_2d(big, build_tri_topology(big), PairWeighting::Geometric);
  for (std::size_t k = 0; k < pairs.size(); ++k) EXPECT_NEAR(pb[k].w, pairs[k].w, 1e-10);
}
