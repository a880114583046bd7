// 2D entry point of the MBO scheme (field/mbo.h): slots from the constraints.
#include "skewframe/field/mbo_2d.h"

namespace skewframe {

MboResult2D optimize_mbo_2d(const FrameField2D& start, const SmoothnessEnergy2D& energy,
                            const std::vector<int>& bslots, const Constraints2D& C,
                            const MboOptions2D& opt, std::vector<int> factor_order) {
  MboProblem P;
  P.dim = 2;
  for (int t = 0; t < static_cast<int>(C.facets.size()); ++t) {
    for (int s = C.facets[t].count; s < 2; ++s) P.free_slots.push_back(2 * t + s);
  }
  P.boundary_slots = bslots;
  P.factor_order = std::move(factor_order);
  P.energy = [&energy](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return energy.evaluate(X, g); };
  P.model = energy.model();
  // A frame (ub, vb) whose lines are under 10 deg apart: ub.vb = cos(2 angle) > cos 20 deg.
  P.degenerate = [](const double* x) {
    const Vec2 ub(x[0], x[1]), vb(x[2], x[3]);
    return ub.normalized().dot(vb.normalized()) > std::cos(deg2rad(20.0));
  };
  P.repair = [](double* x, int) { x[2] = -x[0]; x[3] = -x[1]; };
  MboResult r = optimize_mbo(pack_field_2d(start), P, opt);
  MboResult2D R;
  R.field = unpack_field_2d(r.X);
  R.initial_energy = r.initial_energy;
  R.final_energy = r.final_energy;
  R.iterations = std::move(r.iterations);
  R.rejected_steps = r.rejected_steps;
  R.evaluations = r.evaluations;
  R.factorizations = r.factorizations;
  R.cg_iterations = r.cg_iterations;
  R.held_facets = r.held_facets;
  R.repair = r.repair;
  R.repaired_facets = r.repaired_facets;
  R.initial_gradient_norm = r.initial_gradient_norm;
  R.gradient_norm = r.gradient_norm;
  R.stop_reason = std::move(r.stop_reason);
  return R;
}

}  // namespace skewframe
