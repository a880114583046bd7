// The 3D pipeline (Desobry et al. Sec. 3): constraints (boundary normals, sharp
// features), Ray et al. 2016 octahedral start, MBO (Eq. 6) on the coefficients of
// Eq. 9, then singular edges and frame statistics (MATH.md sec. 6).
#include "skewframe/field/pipeline_3d.h"

#include <chrono>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {
double lap(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}
}  // namespace

FieldResult3D compute_field_3d(TetMesh mesh, const FieldOptions3D& opt) {
  if (!(opt.lambda >= 0) || !std::isfinite(opt.lambda)) throw UsageError("lambda must be a finite number >= 0");
  if (!(opt.mbo.tau > 0) || !std::isfinite(opt.mbo.tau)) throw UsageError("tau must be a finite number > 0");
  if (!(opt.mbo.b >= 0) || !std::isfinite(opt.mbo.b)) throw UsageError("the boundary weight b must be a finite number >= 0");
  if (!(opt.constraints.feature_angle_deg > 0 && opt.constraints.feature_angle_deg < 180)) {
    throw UsageError("the feature angle must be in (0, 180) degrees");
  }
  FieldResult3D R;
  auto t = std::chrono::steady_clock::now();
  R.mesh = std::move(mesh);
  R.topo = build_tet_topology(R.mesh);
  if (R.topo.boundary_faces.empty()) throw InputError(R.mesh.source + ": the domain has no boundary");
  R.constraints = boundary_constraints_3d(R.mesh, R.topo, opt.constraints);
  if (!opt.constraints_file.empty()) apply_user_constraints_3d(opt.constraints_file, R.mesh, R.constraints);
  R.timings_s["constraints"] = lap(t);

  const auto pairs = facet_pairs_3d(R.mesh, R.topo, opt.weights);
  SmoothnessEnergy3D energy(pairs, R.mesh.num_facets(), opt.lambda);
  R.initial = init_field_3d(R.mesh, R.topo, pairs, R.constraints, opt.init);
  R.initial_bands = energy.bands(pack_field_3d(R.initial));
  R.timings_s["init"] = lap(t);

  MboProblem P;
  P.dim = 3;
  for (int k = 0; k < R.mesh.num_facets(); ++k) {
    for (int i = R.constraints.facets[k].count; i < 3; ++i) P.free_slots.push_back(3 * k + i);
  }
  P.boundary_slots = boundary_free_slots_3d(R.topo, R.constraints);
  Eigen::VectorXd X0 = pack_field_3d(R.initial);
  double t_continuation = 0;
  if (opt.continuation > 0 && opt.continuation < 1 && opt.lambda > 0) {
    R.continuation_lambda = opt.continuation * opt.lambda;
    SmoothnessEnergy3D relaxed(pairs, R.mesh.num_facets(), R.continuation_lambda);
    P.energy = [&relaxed](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return relaxed.evaluate(X, g); };
    P.model = relaxed.model();
    R.continuation_mbo = optimize_mbo(X0, P, opt.mbo);
    t_continuation = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    X0 = std::move(R.continuation_mbo.X);
    R.continuation_mbo.X = Eigen::VectorXd();
  }
  P.energy = [&energy](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return energy.evaluate(X, g); };
  P.model = energy.model();
  R.mbo = optimize_mbo(X0, P, opt.mbo);
  // Iteration times count from the start of the optimization, continuation included.
  for (auto& it : R.mbo.iterations) it.seconds += t_continuation;
  // Energies are reported at the target lambda from the initial field on.
  R.mbo.initial_energy = energy.evaluate(pack_field_3d(R.initial), nullptr);
  R.field = unpack_field_3d(R.mbo.X);
  R.mbo.X = Eigen::VectorXd();
  R.timings_s["optimize"] = lap(t);

  const Eigen::VectorXd X = pack_field_3d(R.field);
  R.final_bands = energy.bands(X);
  R.energy_density = energy.facet_density(X);
  R.singular = singular_edges_3d(R.mesh, R.topo, R.field);
  R.stats = frame_stats_3d(R.field, R.constraints);
  R.timings_s["analysis"] = lap(t);
  return R;
}

}  // namespace skewframe
