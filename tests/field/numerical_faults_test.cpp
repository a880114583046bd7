// Numerical faults inside a solve are detected and reported, never returned as a
// result: optimize_mbo throws NumericalError when the energy it is given becomes NaN or
// infinite (at the start, or after some iterations), and the CLI maps that to exit 4
// with one line on stderr and no output folder (README "Bad input and exit codes").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

#include "skewframe/core/errors.h"
#include "skewframe/field/mbo.h"
#include "support/cli_run.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using namespace skewframe;

namespace {

// Four 2D direction slots, all free; E = sum of squared differences of consecutive
// slots (a chain), finite and smooth, unless `poison` says otherwise.
MboProblem chain_problem(std::function<double(const Eigen::VectorXd&, double)> poison) {
  MboProblem P;
  P.dim = 2;
  P.free_slots = {0, 1, 2, 3};
  P.energy = [poison](const Eigen::VectorXd& X, Eigen::VectorXd* g) {
    double e = 0;
    if (g) g->setZero(X.size());
    for (int s = 0; s + 1 < 4; ++s) {
      const Eigen::Vector2d d = X.segment<2>(2 * s + 2) - X.segment<2>(2 * s);
      e += d.squaredNorm();
      if (g) {
        g->segment<2>(2 * s + 2) += 2 * d;
        g->segment<2>(2 * s) -= 2 * d;
      }
    }
    return poison(X, e);
  };
  return P;
}

Eigen::VectorXd start() {
  Eigen::VectorXd X(8);
  X << 1, 0, 0, 1, -1, 0, 0.6, 0.8;
  return X;
}

MboOptions quick() {
  MboOptions o;
  o.max_iterations = 50;
  o.window = 3;
  o.explore_iterations = 10;
  return o;
}

}  // namespace

TEST(NumericalFaults, SanityTheChainProblemSolves) {
  const MboResult R = optimize_mbo(start(), chain_problem([](const Eigen::VectorXd&, double e) { return e; }), quick());
  EXPECT_TRUE(R.X.allFinite());
  EXPECT_LE(R.final_energy, R.initial_energy);
}

TEST(NumericalFaults, NanEnergyAtTheStart) {
  const auto P = chain_problem([](const Eigen::VectorXd&, double) { return std::numeric_limits<double>::quiet_NaN(); });
  EXPECT_THROW(optimize_mbo(start(), P, quick()), NumericalError);
}

TEST(NumericalFaults, InfiniteEnergyAtTheStart) {
  const auto P = chain_problem([](const Eigen::VectorXd&, double) { return std::numeric_limits<double>::infinity(); });
  EXPECT_THROW(optimize_mbo(start(), P, quick()), NumericalError);
}

TEST(NumericalFaults, NanOnceTheFieldMovesIsReported) {
  // Finite at the start only: every other state is poisoned. The diffusion solve finds
  // no finite point but its start: that is a numerical fault, reported, not a result.
  const Eigen::VectorXd X0 = start();
  const auto P = chain_problem([X0](const Eigen::VectorXd& X, double e) {
    return (X - X0).norm() < 1e-12 ? e : std::numeric_limits<double>::quiet_NaN();
  });
  for (MboSolver s : {MboSolver::Lbfgs, MboSolver::Paper, MboSolver::GaussNewton}) {
    MboOptions o = quick();
    o.solver = s;  // Gauss-Newton falls back to L-BFGS: this problem has no least-squares model
    EXPECT_THROW(optimize_mbo(X0, P, o), NumericalError) << solver_name(s);
  }
}

TEST(NumericalFaults, DivergenceAfterSomeIterations) {
  // Finite for the first evaluations, then NaN for good.
  auto calls = std::make_shared<int>(0);
  const auto P = chain_problem([calls](const Eigen::VectorXd&, double e) {
    return ++*calls > 40 ? std::numeric_limits<double>::quiet_NaN() : e;
  });
  MboOptions o = quick();
  o.tolerance = 0;  // keep iterating until the fault
  o.absolute_tolerance = 0;
  EXPECT_THROW(optimize_mbo(start(), P, o), NumericalError);
}

// Through the CLI: a band-2 weight so large that the energy overflows to infinity.
TEST(NumericalFaults, CliExitsWith4AndNoOutput) {
  test::TempDir dir;
  const std::string mesh = test::write_temp_file(dir, "plate.geo", test::cad_plate_geo(0.8));
  const std::string out = dir.file("out");
  for (const char* opt : {"--lambda 1e308", "--lambda 1e308 --energy polyvector"}) {
    test::expect_clean_failure(SKEWFRAME_CLI,
                               {std::string("field ") + mesh + " " + opt + " -q -o " + out, 4,
                                {"numerical failure", "non-finite", mesh}, {mesh}, out},
                               dir, opt);
  }
  // 3D: a sheared block, whose fixed boundary normals are not orthogonal (band 2 != 0).
  const std::string tets = test::write_temp_file(dir, "block.geo",
                                                 "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n"
                                                 "Affine{1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0} { Volume{1}; }\n");
  test::expect_clean_failure(SKEWFRAME_CLI,
                             {"field " + tets + " --size 0.5 --lambda 1e308 --continuation 0 -q -o " + out, 4,
                              {"numerical failure", "non-finite"}, {tets}, out},
                             dir, "3D lambda 1e308");
}
