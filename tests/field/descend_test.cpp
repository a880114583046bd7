// The Riemannian L-BFGS of the default optimizer (field/descend.h): the parallel kernel
// it drives is E_s with its gradient (against the energies and finite differences), it
// lowers E_s at unit vectors to a point where the projected gradient meets its test,
// fixed directions never move, frames never become degenerate, and the result does not
// depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "skewframe/core/threads.h"
#include "skewframe/field/descend.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "support/test_domains.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

struct Case {
  MboProblem P;
  Eigen::VectorXd X;                   // a start off the minimum, unit directions
  std::vector<int> fixed_entries;
  std::shared_ptr<void> keep;          // owns what P's callbacks refer to
};

// The 2D plate from a random orthogonal start (far from any minimum).
Case plate_case(double h = 0.4, InitKind start = InitKind::RandomOrthogonal) {
  FieldOptions2D o;
  o.mbo.max_iterations = 0;
  o.init.kind = start;
  auto R = std::make_shared<FieldResult2D>(compute_field_2d(planar_tri_mesh(test::cad_plate(h)), o));
  auto E = std::make_shared<SmoothnessEnergy2D>(facet_pairs_2d(R->mesh, R->topo, o.weights), R->mesh.num_facets(), 1.5, o.fourier);
  Case c;
  c.P.dim = 2;
  for (int t = 0; t < R->mesh.num_facets(); ++t)
    for (int s = 0; s < 2; ++s) {
      if (s >= R->constraints.facets[t].count) c.P.free_slots.push_back(2 * t + s);
      else { c.fixed_entries.push_back(4 * t + 2 * s); c.fixed_entries.push_back(4 * t + 2 * s + 1); }
    }
  c.P.energy = [E](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return E->evaluate(X, g); };
  c.P.model = E->model();
  c.P.degenerate = [](const double* x) {
    return Vec2(x[0], x[1]).normalized().dot(Vec2(x[2], x[3]).normalized()) > std::cos(deg2rad(20.0));
  };
  c.P.repair = [](double* x, int) { x[2] = -x[0]; x[3] = -x[1]; };
  c.X = pack_field_2d(R->initial);
  c.keep = std::make_shared<std::pair<decltype(R), decltype(E)>>(R, E);
  return c;
}

// The 3D twisted bar from a random orthogonal start.
Case bar_case() {
  FieldOptions3D o;
  o.mbo.max_iterations = 0;
  o.continuation = 0;
  o.init.kind = InitKind::RandomOrthogonal;
  auto R = std::make_shared<FieldResult3D>(compute_field_3d(build_tet_mesh(test::twisted_bar(0.4)), o));
  auto E = std::make_shared<SmoothnessEnergy3D>(facet_pairs_3d(R->mesh, R->topo, o.weights), R->mesh.num_facets(), 1.0);
  Case c;
  c.P.dim = 3;
  for (int k = 0; k < R->mesh.num_facets(); ++k)
    for (int i = 0; i < 3; ++i) {
      if (i >= R->constraints.facets[k].count) c.P.free_slots.push_back(3 * k + i);
      else for (int d = 0; d < 3; ++d) c.fixed_entries.push_back(9 * k + 3 * i + d);
    }
  c.P.energy = [E](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return E->evaluate(X, g); };
  c.P.model = E->model();
  c.P.degenerate = [](const double* x) {
    return degenerate_frame_3d({Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5]), Vec3(x[6], x[7], x[8])}, deg2rad(10.0));
  };
  c.X = pack_field_3d(R->initial);
  c.keep = std::make_shared<std::pair<decltype(R), decltype(E)>>(R, E);
  return c;
}

void check_kernel(const Case& c) {
  // The kernel's E_s and gradient are the energy's (free entries; fixed ones zero).
  const int vars = c.P.model.vars;
  GaussNewtonDiffusion k(c.P.model, static_cast<int>(c.X.size() / vars), c.P.dim, c.P.free_slots, {}, 0.0);
  Eigen::VectorXd gk, ge = Eigen::VectorXd::Zero(c.X.size());
  const double Ek = k.smoothness(c.X, &gk);
  const double Ee = c.P.energy(c.X, &ge);
  EXPECT_NEAR(Ek, Ee, 1e-11 * Ee);
  std::vector<char> fixed(c.X.size(), 0);
  for (int e : c.fixed_entries) fixed[e] = 1;
  for (Eigen::Index i = 0; i < c.X.size(); ++i) {
    if (fixed[i]) EXPECT_EQ(gk[i], 0.0);
    else EXPECT_NEAR(gk[i], ge[i], 1e-9 * (1 + std::abs(ge[i])));
  }
  // ... and the energy's gradient is the derivative (central differences, a few entries).
  int checked = 0;
  for (int s : c.P.free_slots) {
    if (++checked > 60) break;
    const int i = c.P.dim * s;
    Eigen::VectorXd a = c.X, b = c.X;
    a[i] += 1e-6;
    b[i] -= 1e-6;
    const double fd = (k.smoothness(a, nullptr) - k.smoothness(b, nullptr)) / 2e-6;
    EXPECT_NEAR(gk[i], fd, 1e-5 * (1 + std::abs(fd)));
  }
}

void check_descent(const Case& c) {
  DescendOptions o;
  const DescendResult D = descend(c.X, c.P, o, 0.0);
  EXPECT_LT(D.final_energy, 0.8 * D.initial_energy);
  EXPECT_EQ(D.stop_reason, "converged");
  EXPECT_LE(D.gradient_norm, o.gradient_tolerance * D.initial_gradient_norm);
  // Energies recorded per iteration never rise (Armijo line search), the last is the result.
  ASSERT_EQ(static_cast<int>(D.energies.size()), D.iterations);
  double prev = D.initial_energy;
  for (double e : D.energies) {
    EXPECT_LE(e, prev);
    prev = e;
  }
  EXPECT_DOUBLE_EQ(D.energies.back(), D.final_energy);
  EXPECT_NEAR(c.P.energy(D.X, nullptr), D.final_energy, 1e-9 * D.final_energy);
  // Fixed entries untouched; free directions unit; no degenerate frame.
  for (int e : c.fixed_entries) EXPECT_EQ(D.X[e], c.X[e]);
  for (int s : c.P.free_slots) EXPECT_NEAR(D.X.segment(c.P.dim * s, c.P.dim).norm(), 1.0, 1e-12);
  const int fv = c.P.dim * c.P.dim;
  for (Eigen::Index t = 0; t < D.X.size() / fv; ++t) EXPECT_FALSE(c.P.degenerate(D.X.data() + t * fv)) << "facet " << t;
  // The reported gradient norm is the projected gradient at the result (no facet held).
  if (D.held_facets == 0) EXPECT_NEAR(projected_gradient_norm(D.X, c.P), D.gradient_norm, 1e-9 * (1 + D.gradient_norm));
}

}  // namespace

TEST(Descend, KernelIsTheSmoothnessEnergyAndItsGradient2D) { check_kernel(plate_case()); }
TEST(Descend, KernelIsTheSmoothnessEnergyAndItsGradient3D) { check_kernel(bar_case()); }
TEST(Descend, ReachesAStationaryPointWithValidFrames2D) { check_descent(plate_case()); }
TEST(Descend, ReachesAStationaryPointWithValidFrames3D) { check_descent(bar_case()); }

TEST(Descend, RepairsDegenerateFramesItStartsFrom) {
  // A start whose free frames are all collapsed (vb = ub): repaired, then kept valid.
  Case c = plate_case();
  for (int t = 0; t < static_cast<int>(c.X.size() / 4); ++t) {
    if (std::find(c.P.free_slots.begin(), c.P.free_slots.end(), 2 * t + 1) == c.P.free_slots.end()) continue;
    c.X.segment<2>(4 * t + 2) = c.X.segment<2>(4 * t);
  }
  const DescendResult D = descend(c.X, c.P, DescendOptions{}, 0.0);
  EXPECT_GT(D.repaired_facets, 0);
  for (Eigen::Index t = 0; t < D.X.size() / 4; ++t) EXPECT_FALSE(c.P.degenerate(D.X.data() + 4 * t)) << "facet " << t;
}

TEST(Descend, ResultDoesNotDependOnTheThreadCount) {
  const Case c = plate_case(0.16, InitKind::Smooth);  // large enough for the parallel sums
  DescendResult a, b;
  {
    const ScopedThreads one(1);
    a = descend(c.X, c.P, DescendOptions{}, 0.0);
  }
  {
    const ScopedThreads two(2);
    b = descend(c.X, c.P, DescendOptions{}, 0.0);
  }
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.final_energy, b.final_energy);
  EXPECT_TRUE(a.X == b.X);
}
