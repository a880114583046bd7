// The Gauss-Newton diffusion solver (field/gauss_newton.h) against the objective of the
// MBO diffusion step (Desobry et al. Eq. 6): its objective is E_s + b E_b + tau |x - x_n|^2,
// solved to convergence it reaches a stationary point (finite differences), fixed
// directions never move, results do not depend on the thread count, and the default
// solver's MBO ends at or below the paper's scheme (the quality bar).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "skewframe/core/errors.h"
#include "skewframe/field/gauss_newton.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "support/test_domains.h"
#include "support/tet_domains.h"

using namespace skewframe;

namespace {

// One diffusion problem: the start field of a domain, its energy and slots.
struct Problem {
  Eigen::VectorXd X;
  std::vector<int> free_slots, boundary_slots;
  SmoothnessModel model;
  std::function<double(const Eigen::VectorXd&)> energy;
  int dim = 2, facets = 0;
  std::vector<int> fixed_entries;
};

Problem plate_problem() {
  FieldOptions2D o;
  o.mbo.max_iterations = 0;
  auto R = std::make_shared<FieldResult2D>(compute_field_2d(planar_tri_mesh(test::cad_plate(0.4)), o));
  auto E = std::make_shared<SmoothnessEnergy2D>(facet_pairs_2d(R->mesh, R->topo, o.weights), R->mesh.num_facets(), 1.5, o.fourier);
  Problem p;
  p.dim = 2;
  p.facets = R->mesh.num_facets();
  p.X = pack_field_2d(R->initial);
  for (int t = 0; t < p.facets; ++t) {
    for (int s = 0; s < 2; ++s) {
      if (s >= R->constraints.facets[t].count) p.free_slots.push_back(2 * t + s);
      else { p.fixed_entries.push_back(4 * t + 2 * s); p.fixed_entries.push_back(4 * t + 2 * s + 1); }
    }
  }
  p.boundary_slots = boundary_free_slots_2d(R->topo, R->constraints);
  p.model = E->model();
  p.energy = [E, R](const Eigen::VectorXd& X) { return E->evaluate(X, nullptr); };
  return p;
}

Problem bar_problem() {
  FieldOptions3D o;
  o.mbo.max_iterations = 0;
  o.continuation = 0;
  auto R = std::make_shared<FieldResult3D>(compute_field_3d(build_tet_mesh(test::twisted_bar(0.4)), o));
  auto E = std::make_shared<SmoothnessEnergy3D>(facet_pairs_3d(R->mesh, R->topo, o.weights), R->mesh.num_facets(), 1.0);
  Problem p;
  p.dim = 3;
  p.facets = R->mesh.num_facets();
  p.X = pack_field_3d(R->initial);
  for (int k = 0; k < p.facets; ++k) {
    for (int i = 0; i < 3; ++i) {
      if (i >= R->constraints.facets[k].count) p.free_slots.push_back(3 * k + i);
      else for (int c = 0; c < 3; ++c) p.fixed_entries.push_back(9 * k + 3 * i + c);
    }
  }
  p.boundary_slots = boundary_free_slots_3d(R->topo, R->constraints);
  p.model = E->model();
  p.energy = [E, R](const Eigen::VectorXd& X) { return E->evaluate(X, nullptr); };
  return p;
}

// A perturbed copy of X (free entries only), so that the diffusion step has work to do.
Eigen::VectorXd perturbed(const Problem& p, double amount) {
  Eigen::VectorXd X = p.X;
  std::vector<char> fixed(X.size(), 0);
  for (int e : p.fixed_entries) fixed[e] = 1;
  for (Eigen::Index i = 0; i < X.size(); ++i) {
    if (!fixed[i]) X[i] += amount * std::sin(12.9898 * static_cast<double>(i) + 0.3);
  }
  return X;
}

void check_problem(const Problem& p, double b, double tau) {
  GaussNewtonDiffusion gn(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, b);
  const Eigen::VectorXd Xn = perturbed(p, 0.2);
  // The objective is E_s + b E_b + tau |x - x_n|^2, evaluated independently.
  const Eigen::VectorXd Y = perturbed(p, 0.35);
  double diff2 = 0;
  std::vector<char> fixed(Y.size(), 0);
  for (int e : p.fixed_entries) fixed[e] = 1;
  for (Eigen::Index i = 0; i < Y.size(); ++i) if (!fixed[i]) diff2 += (Y[i] - Xn[i]) * (Y[i] - Xn[i]);
  const double expected = p.energy(Y) + unit_norm_energy(Y, p.boundary_slots, nullptr, b, p.dim) + tau * diff2;
  EXPECT_NEAR(gn.objective(Y, Xn, tau), expected, 1e-10 * expected);

  // Solved to convergence: a stationary point of the objective, lower than the start,
  // fixed entries untouched.
  GaussNewtonOptions tight;
  tight.max_steps = 60;
  tight.cg_max_iterations = 2000;
  tight.cg_tolerance = 1e-10;
  Eigen::VectorXd X = Xn;
  gn.solve(X, tau, tight);
  for (int e : p.fixed_entries) EXPECT_EQ(X[e], Xn[e]);
  const double f = gn.objective(X, Xn, tau);
  EXPECT_LT(f, gn.objective(Xn, Xn, tau));
  double g2 = 0, g02 = 0;
  const double h = 1e-6;
  int checked = 0;
  for (int s : p.free_slots) {
    if (++checked > 200) break;
    for (int c = 0; c < p.dim; ++c) {
      const int i = p.dim * s + c;
      Eigen::VectorXd a = X, bq = X, a0 = Xn, b0 = Xn;
      a[i] += h; bq[i] -= h; a0[i] += h; b0[i] -= h;
      const double gi = (gn.objective(a, Xn, tau) - gn.objective(bq, Xn, tau)) / (2 * h);
      const double g0 = (gn.objective(a0, Xn, tau) - gn.objective(b0, Xn, tau)) / (2 * h);
      g2 += gi * gi;
      g02 += g0 * g0;
    }
  }
  EXPECT_LT(std::sqrt(g2), 1e-4 * std::sqrt(g02)) << "gradient at the solution vs at the start";

  // The default truncated solve lowers the objective too.
  Eigen::VectorXd Z = Xn;
  gn.solve(Z, tau, GaussNewtonOptions{});
  EXPECT_LT(gn.objective(Z, Xn, tau), gn.objective(Xn, Xn, tau));
  EXPECT_GE(gn.objective(Z, Xn, tau), f * (1 - 1e-9));
}

}  // namespace

TEST(GaussNewton, DiffusionStepIn2DConvergesToAStationaryPoint) { check_problem(plate_problem(), 10, 0.5); }

TEST(GaussNewton, DiffusionStepIn3DConvergesToAStationaryPoint) { check_problem(bar_problem(), 100, 1.0); }

TEST(GaussNewton, ResultsDoNotDependOnTheThreadCount) {
  // The loops forced onto the team (these meshes are below the size where they go there
  // by themselves), on 1 and on 2 threads, and forced serial: the same bits.
  for (const Problem& p : {plate_problem(), bar_problem()}) {
    const GaussNewtonDiffusion gn(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, 10, ParallelLoops::Always);
    const GaussNewtonDiffusion serial(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, 10, ParallelLoops::Never);
    ASSERT_TRUE(gn.parallel());
    ASSERT_FALSE(serial.parallel());
    const Eigen::VectorXd Xn = perturbed(p, 0.2);
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    Eigen::VectorXd A = Xn;
    gn.solve(A, 0.5, GaussNewtonOptions{});
    omp_set_num_threads(std::max(2, threads));
    Eigen::VectorXd B = Xn, C = Xn;
    gn.solve(B, 0.5, GaussNewtonOptions{});
    serial.solve(C, 0.5, GaussNewtonOptions{});
    Eigen::VectorXd g1, g2;
    const double e1 = gn.smoothness(B, &g1), e2 = serial.smoothness(B, &g2);
    omp_set_num_threads(threads);
    EXPECT_NE(A, Xn);
    EXPECT_EQ(A, B);  // bit for bit
    EXPECT_EQ(A, C);
    EXPECT_EQ(e1, e2);
    EXPECT_EQ(g1, g2);
  }
}

TEST(GaussNewton, DefaultSolverEndsAtOrBelowThePaperScheme) {
  // The quality bar of the fast solver: final E_s within 0.5% of, or below, the paper's
  // scheme (plain MBO, L-BFGS to convergence in every step), with no more degenerate
  // frames; the paper's scheme has no descend phase.
  const RawMesh plate = test::cad_plate(0.4);
  FieldOptions2D paper;
  paper.mbo.solver = MboSolver::Paper;
  const auto P = compute_field_2d(planar_tri_mesh(plate), paper);
  const auto D = compute_field_2d(planar_tri_mesh(plate), FieldOptions2D{});
  for (const auto& it : P.mbo.iterations) EXPECT_FALSE(it.descend);
  EXPECT_LE(D.mbo.final_energy, 1.005 * P.mbo.final_energy);
  EXPECT_LE(D.stats.degenerate, P.stats.degenerate);

  FieldOptions3D paper3;
  paper3.mbo.solver = MboSolver::Paper;
  const RawMesh bar = test::twisted_bar(0.4);
  const auto P3 = compute_field_3d(build_tet_mesh(bar), paper3);
  const auto D3 = compute_field_3d(build_tet_mesh(bar), FieldOptions3D{});
  EXPECT_LE(D3.mbo.final_energy, 1.005 * P3.mbo.final_energy);
  EXPECT_LE(D3.stats.degenerate, P3.stats.degenerate);
}

TEST(GaussNewton, NonFiniteEnergyAwayFromTheStartIsReported) {
  // Coefficients that turn NaN as soon as a direction leaves the unit circle: the
  // Gauss-Newton step finds no finite point and reports it (exit 4 in the CLI).
  Problem p = plate_problem();
  auto inner = p.model.coefficients;
  p.model.coefficients = [inner](const double* x, double* c, double* J) {
    inner(x, c, J);
    const double n1 = x[0] * x[0] + x[1] * x[1], n2 = x[2] * x[2] + x[3] * x[3];
    if (std::abs(n1 - 1) > 1e-12 || std::abs(n2 - 1) > 1e-12) c[0] = std::nan("");
  };
  GaussNewtonDiffusion gn(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, 10);
  Eigen::VectorXd X = p.X;
  EXPECT_THROW(gn.solve(X, 0.5, GaussNewtonOptions{}), NumericalError);
}

// GaussNewtonOptions::warm_start: the CG starts from the solver's last accepted step,
// scaled to the minimizer of the quadratic model along it. Solving the same diffusion
// problem again from the same field, the last step is the answer: the warm solve needs
// no CG iteration and takes the same step (to the first solve's CG tolerance). A solve
// without warm_start ignores the stored step (the same bits as a fresh solver).
TEST(GaussNewton, WarmStartFromTheLastStepIsThatStep) {
  for (const Problem& p : {plate_problem(), bar_problem()}) {
    const GaussNewtonDiffusion gn(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, 10);
    const GaussNewtonDiffusion fresh(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, 10);
    const Eigen::VectorXd Xn = perturbed(p, 0.2);
    GaussNewtonOptions tight;
    tight.cg_max_iterations = 2000;
    tight.cg_tolerance = 1e-9;
    tight.warm_start = true;
    Eigen::VectorXd A = Xn;
    const int first = gn.solve(A, 0.5, tight);
    ASSERT_GT(first, 5) << "the cold solve did no work: the test checks nothing";
    GaussNewtonOptions warm;
    warm.warm_start = true;
    Eigen::VectorXd B = Xn;
    EXPECT_EQ(gn.solve(B, 0.5, warm), 0);
    EXPECT_LT((B - A).norm(), 1e-6 * (A - Xn).norm());
    for (int e : p.fixed_entries) EXPECT_EQ(B[e], Xn[e]);
    Eigen::VectorXd C = Xn, D = Xn;
    const int cold = gn.solve(C, 0.5, GaussNewtonOptions{});
    EXPECT_EQ(cold, fresh.solve(D, 0.5, GaussNewtonOptions{}));
    EXPECT_GT(cold, 0);
    EXPECT_EQ(C, D);
  }
}

// A warm-started sequence of solves, as in the MBO's monotone steps: the same bits on
// one thread and two, and serial.
TEST(GaussNewton, WarmStartResultsDoNotDependOnTheThreadCount) {
  for (const Problem& p : {plate_problem(), bar_problem()}) {
    GaussNewtonOptions warm;
    warm.warm_start = true;
    auto run = [&](ParallelLoops loops, int threads) {
      const GaussNewtonDiffusion gn(p.model, p.facets, p.dim, p.free_slots, p.boundary_slots, 10, loops);
      const int before = omp_get_max_threads();
      omp_set_num_threads(threads);
      Eigen::VectorXd X = perturbed(p, 0.2);
      int cg = 0;
      for (int k = 0; k < 4; ++k) {
        cg += gn.solve(X, 0.5, warm);
        for (int s : p.free_slots) X.segment(p.dim * s, p.dim).normalize();
      }
      omp_set_num_threads(before);
      return std::pair{X, cg};
    };
    const auto [A, na] = run(ParallelLoops::Always, 1);
    const auto [B, nb] = run(ParallelLoops::Always, 2);
    const auto [C, nc] = run(ParallelLoops::Never, 1);
    EXPECT_EQ(A, B);
    EXPECT_EQ(A, C);
    EXPECT_EQ(na, nb);
    EXPECT_EQ(na, nc);
  }
}

// MboOptions::warm_start in a whole run (on by default in 3D, off in 2D): the monotone
// steps' CG iterations fall (the point of it), the explore steps' are the same (they
// never start warm), and the field is as good: the same minimum within 0.1% on the
// demo plate and on the twisted bar.
TEST(GaussNewton, WarmMonotoneStepsNeedFewerCgIterations) {
  auto inner = [](const auto& R, bool descend) {
    long n = 0;
    for (const auto& it : R.iterations) if (it.descend == descend) n += it.inner_iterations;
    return n;
  };
  const RawMesh plate = test::cad_plate(0.2);
  FieldOptions2D cold2, warm2;
  ASSERT_FALSE(cold2.mbo.warm_start) << "2D default";
  warm2.mbo.warm_start = true;
  const auto C2 = compute_field_2d(planar_tri_mesh(plate), cold2);
  const auto W2 = compute_field_2d(planar_tri_mesh(plate), warm2);
  ASSERT_GT(inner(C2.mbo, true), 0) << "no monotone step ran";
  EXPECT_LT(inner(W2.mbo, true), inner(C2.mbo, true));
  EXPECT_EQ(inner(W2.mbo, false), inner(C2.mbo, false));
  EXPECT_LE(W2.mbo.final_energy, 1.001 * C2.mbo.final_energy);

  FieldOptions3D cold3;
  ASSERT_TRUE(cold3.mbo.warm_start) << "3D default";
  cold3.mbo.warm_start = false;
  const RawMesh bar = test::twisted_bar(0.3);
  const auto C3 = compute_field_3d(build_tet_mesh(bar), cold3);
  const auto W3 = compute_field_3d(build_tet_mesh(bar), FieldOptions3D{});
  ASSERT_GT(inner(C3.mbo, true), 0) << "no monotone step ran";
  EXPECT_LT(inner(W3.mbo, true), inner(C3.mbo, true));
  EXPECT_LE(W3.mbo.final_energy, 1.001 * C3.mbo.final_energy);
  EXPECT_EQ(W3.stats.degenerate, 0);
}
