// The warnings of a field run (analysis/run_warnings.h), shared by the command and the
// Python module: each condition gives its warning, and a clean run gives none.
#include <gtest/gtest.h>

#include <algorithm>

#include "skewframe/analysis/run_warnings.h"

using namespace skewframe;

namespace {

bool has(const std::vector<std::string>& w, const std::string& part) {
  return std::any_of(w.begin(), w.end(), [&](const std::string& s) { return s.find(part) != std::string::npos; });
}

}  // namespace

TEST(RunWarnings, MeshSizes) {
  EXPECT_TRUE(has(size_warnings(2, 999), "only 999 triangles"));
  EXPECT_TRUE(has(size_warnings(3, 200001), "200001 tetrahedra, over 200,000"));
  EXPECT_TRUE(size_warnings(3, 1000).empty());
  EXPECT_TRUE(size_warnings(2, 200000).empty());
}

TEST(RunWarnings, StopReasonsBySolver) {
  FieldResult2D R;
  R.mbo.stop_reason = "converged";
  EXPECT_TRUE(result_warnings_2d(R, "in.msh", MboSolver::Manifold, 1000).empty());
  // A plateau: a warning for the manifold solver, whose own stop is the gradient test;
  // the normal stop rule of the two-phase and paper solvers.
  R.mbo.stop_reason = "stalled";
  EXPECT_TRUE(has(result_warnings_2d(R, "in.msh", MboSolver::Manifold, 1000), "stopped on a plateau"));
  EXPECT_TRUE(result_warnings_2d(R, "in.msh", MboSolver::GaussNewton, 1000).empty());
  EXPECT_TRUE(result_warnings_2d(R, "in.msh", MboSolver::Paper, 1000).empty());
  R.mbo.stop_reason = "iteration cap";
  EXPECT_TRUE(has(result_warnings_2d(R, "in.msh", MboSolver::GaussNewton, 77), "iteration cap (--max-iterations 77)"));
  R.mbo.stop_reason = "line search failed";
  EXPECT_TRUE(has(result_warnings_2d(R, "in.msh", MboSolver::Manifold, 1000), "stopped early (line search failed)"));
  // Components stopping for different reasons: each reason is looked for.
  R.mbo.stop_reason = "converged; stalled";
  EXPECT_TRUE(has(result_warnings_2d(R, "in.msh", MboSolver::Manifold, 1000), "plateau"));
  FieldResult3D R3;
  R3.mbo.stop_reason = "interrupted";
  EXPECT_TRUE(has(result_warnings_3d(R3, "in.msh", MboSolver::GaussNewton, 1000), "interrupted"));
}

TEST(RunWarnings, DegenerateFramesAndDroppedConstraints) {
  FieldResult2D R;
  R.mbo.stop_reason = "converged";
  R.stats.degenerate = 3;
  R.constraints.dropped.add(7, "a triangle at two corners");
  R.constraints.dropped.add(9, "a triangle at two corners");
  const auto w = result_warnings_2d(R, "plate.msh", MboSolver::Manifold, 1000);
  EXPECT_TRUE(has(w, "3 degenerate frames"));
  EXPECT_TRUE(has(w, "plate.msh: 2 boundary directions not held (a triangle at two corners; first at triangle 7)"));
  FieldResult3D R3;
  R3.mbo.stop_reason = "stalled";
  R3.stats.degenerate = 1;
  R3.constraints.dropped.add(4, "more than three distinct normals");
  const auto w3 = result_warnings_3d(R3, "part.step", MboSolver::GaussNewton, 1000);
  EXPECT_TRUE(has(w3, "1 degenerate frames"));
  EXPECT_TRUE(has(w3, "part.step: 1 boundary direction not held (more than three distinct normals; first at tet 4)"));
  EXPECT_FALSE(has(w3, "plateau"));
}

TEST(RunWarnings, OtherSingularEdgesByType) {
  FieldResult3D R;
  R.mbo.stop_reason = "converged";
  EXPECT_FALSE(has(result_warnings_3d(R, "ball.step", MboSolver::GaussNewton, 1000), "neither valence 3 nor 5"));
  R.singular.other = 5;
  R.singular.other_by_type[static_cast<int>(OtherEdgeType::ThreeCycle)] = 3;
  R.singular.other_by_type[static_cast<int>(OtherEdgeType::Jump)] = 2;
  const auto w = result_warnings_3d(R, "ball.step", MboSolver::GaussNewton, 1000);
  EXPECT_TRUE(has(w, "5 interior singular edges are neither valence 3 nor 5 (3 three_cycle, 2 jump)")) << w.at(0);
}
