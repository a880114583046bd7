// The default 2D optimizer ends at a minimum: an independent L-BFGS on the free
// direction angles, started from the default result, lowers E_s by at most 0.1%.
//
// The energy here is written from scratch, from the Fourier formulas of MATH.md sec. 2
// on the direction angles (a, b) of each facet:
//     c2 = 4 (cos 2a + cos 2b, sin 2a + sin 2b),   c4 = (cos 4a + cos 4b, sin 4a + sin 4b)
//     E_s = sum over pairs of triangles sharing an edge of lambda |dc2|^2 + |dc4|^2
// (uniform weights, Eq. 2), with the pairs found from the triangles' vertex ids, not
// from the library's topology. Its analytic gradient in the angles is checked against
// central differences. The fixed directions come from Constraints2D (the first fixed
// direction is the frame's first line, as the optimizer holds it), and only the other
// angles move. The polish is LBFGSpp (Euclidean L-BFGS on the angles: a different
// method and parametrization from the library's Riemannian descent).
#include <gtest/gtest.h>

#include <LBFGS.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "skewframe/field/pipeline_2d.h"
#include "support/test_domains.h"

using namespace skewframe;

namespace {

// E_s on the direction angles of every facet: angles[2t] = a_t, angles[2t + 1] = b_t.
class AngleEnergy {
 public:
  AngleEnergy(const TriMesh2D& mesh, double lambda) : lambda_(lambda), nf_(mesh.num_facets()) {
    std::map<std::pair<int, int>, std::vector<int>> edge_tris;
    for (int t = 0; t < mesh.num_facets(); ++t) {
      const auto& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const int a = tri[k], b = tri[(k + 1) % 3];
        edge_tris[{std::min(a, b), std::max(a, b)}].push_back(t);
      }
    }
    for (const auto& [edge, tris] : edge_tris) {
      if (tris.size() == 2) pairs_.push_back({tris[0], tris[1]});
    }
  }

  int num_pairs() const { return static_cast<int>(pairs_.size()); }

  // E_s; when grad is non-null it is set to dE_s / d angles (size 2F).
  double value(const Eigen::VectorXd& ang, Eigen::VectorXd* grad) const {
    // Coefficients and their derivatives per facet.
    std::vector<std::array<double, 4>> c(nf_), dca(nf_), dcb(nf_);
    for (int t = 0; t < nf_; ++t) {
      const double a = ang[2 * t], b = ang[2 * t + 1];
      c[t] = {4 * (std::cos(2 * a) + std::cos(2 * b)), 4 * (std::sin(2 * a) + std::sin(2 * b)),
              std::cos(4 * a) + std::cos(4 * b), std::sin(4 * a) + std::sin(4 * b)};
      dca[t] = {-8 * std::sin(2 * a), 8 * std::cos(2 * a), -4 * std::sin(4 * a), 4 * std::cos(4 * a)};
      dcb[t] = {-8 * std::sin(2 * b), 8 * std::cos(2 * b), -4 * std::sin(4 * b), 4 * std::cos(4 * b)};
    }
    if (grad) grad->setZero(2 * nf_);
    const double w[4] = {lambda_, lambda_, 1, 1};
    double E = 0;
    for (const auto& [i, j] : pairs_) {
      std::array<double, 4> d;
      for (int k = 0; k < 4; ++k) {
        d[k] = c[i][k] - c[j][k];
        E += w[k] * d[k] * d[k];
      }
      if (!grad) continue;
      for (int k = 0; k < 4; ++k) {
        const double s = 2 * w[k] * d[k];
        (*grad)[2 * i] += s * dca[i][k];
        (*grad)[2 * i + 1] += s * dcb[i][k];
        (*grad)[2 * j] -= s * dca[j][k];
        (*grad)[2 * j + 1] -= s * dcb[j][k];
      }
    }
    return E;
  }

 private:
  double lambda_;
  int nf_;
  std::vector<std::array<int, 2>> pairs_;
};

// The default options, on one thread: the tests share a two-core machine, and OpenMP
// threads that wait actively for a busy core slow the solver by orders of magnitude.
// The result does not depend on the thread count (cli_optimizer_test checks it).
FieldOptions2D default_options() {
  FieldOptions2D o;
  o.mbo.threads = 1;
  return o;
}

double angle_of(const Vec2& d) { return std::atan2(d.y(), d.x()); }

// Every facet's angles: the fixed directions from the constraints, the others from the
// field's double-angle vectors; `free_idx` lists the angles that may move.
Eigen::VectorXd field_angles(const FieldResult2D& R, std::vector<int>& free_idx) {
  const int nf = R.field.size();
  Eigen::VectorXd ang(2 * nf);
  free_idx.clear();
  for (int t = 0; t < nf; ++t) {
    const auto& c = R.constraints.facets[t];
    ang[2 * t] = c.count >= 1 ? angle_of(c.dir[0]) : line_angle(R.field.ub[t]);
    ang[2 * t + 1] = c.count == 2 ? angle_of(c.dir[1]) : line_angle(R.field.vb[t]);
    if (c.count < 1) free_idx.push_back(2 * t);
    if (c.count < 2) free_idx.push_back(2 * t + 1);
  }
  return ang;
}

// The energy over the free angles, for LBFGSpp; remembers the best point it evaluated
// (the line search may give up near a minimum at round-off).
struct FreeAngleObjective {
  const AngleEnergy& energy;
  const std::vector<int>& free_idx;
  Eigen::VectorXd full;
  double best_f = INFINITY;
  Eigen::VectorXd best_x;
  Eigen::VectorXd g_full;
  int evaluations = 0;

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    ++evaluations;
    for (std::size_t k = 0; k < free_idx.size(); ++k) full[free_idx[k]] = x[k];
    const double f = energy.value(full, &g_full);
    g.resize(x.size());
    for (std::size_t k = 0; k < free_idx.size(); ++k) g[k] = g_full[free_idx[k]];
    if (f < best_f) {
      best_f = f;
      best_x = x;
    }
    return f;
  }
};

struct Polish {
  double energy_default = 0, energy_polished = 0;
  double grad_default = 0, grad_polished = 0;  // |dE/d free angles|
  int iterations = -1;  // -1: the line search ended the run (at round-off)
  int evaluations = 0;
};

Polish polish(const FieldResult2D& R, const AngleEnergy& energy) {
  std::vector<int> free_idx;
  const Eigen::VectorXd ang = field_angles(R, free_idx);
  FreeAngleObjective obj{energy, free_idx, ang};
  Eigen::VectorXd x(free_idx.size());
  for (std::size_t k = 0; k < free_idx.size(); ++k) x[k] = ang[free_idx[k]];
  Eigen::VectorXd g;
  Polish P;
  P.energy_default = obj(x, g);
  P.grad_default = g.norm();
  LBFGSpp::LBFGSParam<double> param;
  param.m = 10;
  param.epsilon = 1e-12;
  param.epsilon_rel = 1e-10;
  param.past = 0;
  param.max_iterations = 20000;
  param.max_linesearch = 60;
  LBFGSpp::LBFGSSolver<double> solver(param);
  Eigen::VectorXd y = x;
  double fy = 0;
  try {
    P.iterations = solver.minimize(obj, y, fy);
  } catch (const std::exception&) {
    // The line search gave up (round-off at the minimum): the best point evaluated stands.
  }
  P.evaluations = obj.evaluations;
  P.energy_polished = obj(obj.best_x, g);
  P.grad_polished = g.norm();
  return P;
}

// Central differences with one Richardson step (error O(h^4)); the round-off of the
// full sum, about eps E / h, is part of the tolerance.
void check_gradient(const AngleEnergy& energy, Eigen::VectorXd ang) {
  Eigen::VectorXd g;
  const double E = energy.value(ang, &g);
  const double h = 1e-3;
  const int n = static_cast<int>(ang.size());
  const int step = std::max(1, n / 60);
  auto central = [&](int k, double d) {
    const double a0 = ang[k];
    ang[k] = a0 + d;
    const double ep = energy.value(ang, nullptr);
    ang[k] = a0 - d;
    const double em = energy.value(ang, nullptr);
    ang[k] = a0;
    return (ep - em) / (2 * d);
  };
  int checked = 0;
  for (int k = 0; k < n; k += step, ++checked) {
    const double fd = (4 * central(k, h / 2) - central(k, h)) / 3;
    EXPECT_NEAR(g[k], fd, 1e-7 * std::abs(fd) + 1e-13 * E / h) << "angle " << k;
  }
  EXPECT_GE(checked, 40);
}

void expect_at_a_minimum(const RawMesh& raw, const char* what) {
  const auto t0 = std::chrono::steady_clock::now();
  const FieldResult2D R = compute_field_2d(planar_tri_mesh(raw), default_options());
  const double t_solve = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const AngleEnergy energy(R.mesh, default_options().lambda);
  EXPECT_EQ(energy.num_pairs(), static_cast<int>(R.topo.pairs.size())) << what;

  // The field holds the fixed directions (as lines: angles equal modulo pi).
  for (int t = 0; t < R.field.size(); ++t) {
    const auto& c = R.constraints.facets[t];
    for (int i = 0; i < c.count; ++i) {
      const double d = line_angle(i == 0 ? R.field.ub[t] : R.field.vb[t]) - angle_of(c.dir[i]);
      EXPECT_NEAR(std::remainder(d, kPi), 0.0, 1e-12) << what << ": facet " << t;
    }
  }
  // The library reports the energy this independent formula gives its field.
  std::vector<int> free_idx;
  const Eigen::VectorXd ang = field_angles(R, free_idx);
  const double E_here = energy.value(ang, nullptr);
  EXPECT_NEAR(E_here, R.mbo.final_energy, 1e-9 * R.mbo.final_energy) << what;

  // Stationarity as the library reports it.
  EXPECT_TRUE(R.mbo.stop_reason == "converged" || R.mbo.stop_reason == "zero energy")
      << what << ": stop_reason " << R.mbo.stop_reason;
  EXPECT_GT(R.mbo.initial_gradient_norm, 0.0) << what;
  EXPECT_LE(R.mbo.gradient_norm, 1e-3 * R.mbo.initial_gradient_norm)
      << what << ": |g| " << R.mbo.gradient_norm << " of " << R.mbo.initial_gradient_norm;

  const auto t1 = std::chrono::steady_clock::now();
  const Polish P = polish(R, energy);
  const double t_polish = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  // The library's projected gradient is taken in the double-angle vectors ub = e^{2ia}:
  // d/da = 2 d/d(2a), so the angle gradient is twice as long.
  EXPECT_NEAR(P.grad_default, 2 * R.mbo.gradient_norm, 1e-6 * P.grad_default + 1e-9) << what;
  EXPECT_LE(P.energy_polished, P.energy_default) << what;
  EXPECT_LE(P.energy_default - P.energy_polished, 1e-3 * P.energy_default)
      << what << ": E " << P.energy_default << " -> " << P.energy_polished << " after " << P.iterations
      << " L-BFGS iterations";
  std::printf("[ %s ] %d triangles: E_s %.9g (stop %s, |g| %.3g of %.3g, %zu iterations, %.2f s)"
              " -> polished %.9g (%.3g relative, |dE/dangle| %.3g -> %.3g, %d L-BFGS iterations, %d evaluations, %.2f s)\n",
              what, R.mesh.num_facets(), R.mbo.final_energy, R.mbo.stop_reason.c_str(), R.mbo.gradient_norm,
              R.mbo.initial_gradient_norm, R.mbo.iterations.size(), t_solve, P.energy_polished,
              (P.energy_default - P.energy_polished) / P.energy_default, P.grad_default, P.grad_polished,
              P.iterations, P.evaluations, t_polish);
}

}  // namespace

TEST(OptimizerMinima, AngleEnergyGradientMatchesFiniteDifferences) {
  // On the demo plate's default result and on a random field.
  const FieldResult2D R = compute_field_2d(planar_tri_mesh(test::cad_plate(0.3)), default_options());
  const AngleEnergy energy(R.mesh, 1.5);
  std::vector<int> free_idx;
  check_gradient(energy, field_angles(R, free_idx));
  Eigen::VectorXd random = Eigen::VectorXd::Random(2 * R.mesh.num_facets()) * kPi;
  check_gradient(energy, random);
}

TEST(OptimizerMinima, AngleEnergyIsTheLibrarysEnergyOnAnyField) {
  // Not only at the optimum: on a random field, the formula of MATH.md sec. 2 on angles
  // equals SmoothnessEnergy2D on the double-angle vectors.
  const TriMesh2D mesh = planar_tri_mesh(test::disk(1.0, 0.2));
  const TriTopology topo = build_tri_topology(mesh);
  const AngleEnergy energy(mesh, 1.5);
  const SmoothnessEnergy2D lib(facet_pairs_2d(mesh, topo, PairWeighting::Uniform), mesh.num_facets(), 1.5,
                               FourierOptions{});
  const Eigen::VectorXd ang = Eigen::VectorXd::Random(2 * mesh.num_facets()) * kPi;
  FrameField2D F;
  for (int t = 0; t < mesh.num_facets(); ++t) {
    F.ub.push_back(double_angle_of(ang[2 * t]));
    F.vb.push_back(double_angle_of(ang[2 * t + 1]));
  }
  const double E = energy.value(ang, nullptr);
  EXPECT_GT(E, 0.0);
  EXPECT_NEAR(E, lib.evaluate(pack_field_2d(F), nullptr), 1e-11 * E);
}

TEST(OptimizerMinima, DemoPlateDefaultResultIsAMinimum) {
  expect_at_a_minimum(test::cad_plate(0.15), "demo plate h 0.15");
}

TEST(OptimizerMinima, DiskDefaultResultIsAMinimumAtSeveralMeshSizes) {
  for (double h : {0.1, 0.05, 0.03}) {
    const std::string what = "disk h " + std::to_string(h);
    expect_at_a_minimum(test::disk(1.0, h), what.c_str());
  }
}
