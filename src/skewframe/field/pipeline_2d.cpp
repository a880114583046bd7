// The 2D pipeline (Desobry et al. Sec. 2): constraints (Sec. 2.4), smooth cross-field
// start, MBO (Eq. 6), then singularities and frame statistics (MATH.md sec. 6).
#include "skewframe/field/pipeline_2d.h"

#include <chrono>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {
struct Stopwatch {
  std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  }
};
}  // namespace

FieldResult2D compute_field_2d(TriMesh2D mesh, const FieldOptions2D& opt) {
  if (!(opt.lambda >= 0) || !std::isfinite(opt.lambda)) throw UsageError("lambda must be a finite number >= 0");
  if (!(opt.mbo.tau > 0) || !std::isfinite(opt.mbo.tau)) throw UsageError("tau must be a finite number > 0");
  if (!(opt.mbo.b >= 0) || !std::isfinite(opt.mbo.b)) throw UsageError("the boundary weight b must be a finite number >= 0");
  if (!(opt.constraints.feature_angle_deg > 0 && opt.constraints.feature_angle_deg < 180)) {
    throw UsageError("the feature angle must be in (0, 180) degrees");
  }
  FieldResult2D R;
  Stopwatch sw;
  R.mesh = std::move(mesh);
  R.topo = build_tri_topology(R.mesh);
  if (R.topo.boundary_edges.empty()) throw InputError(R.mesh.source + ": the domain has no boundary");
  R.constraints = boundary_constraints_2d(R.mesh, R.topo, opt.constraints);
  if (!opt.constraints_file.empty()) apply_user_constraints_2d(opt.constraints_file, R.mesh, R.constraints);
  R.timings_s["constraints"] = sw.lap();

  const auto pairs = facet_pairs_2d(R.mesh, R.topo, opt.weights);
  SmoothnessEnergy2D energy(pairs, R.mesh.num_facets(), opt.lambda, opt.fourier);
  R.initial = init_field_2d(R.mesh.num_facets(), pairs, R.constraints, opt.init);
  R.initial_bands = energy.bands(pack_field_2d(R.initial));
  R.timings_s["init"] = sw.lap();

  const auto bslots = boundary_free_slots_2d(R.topo, R.constraints);
  R.mbo = optimize_mbo_2d(R.initial, energy, bslots, R.constraints, opt.mbo);
  R.field = R.mbo.field;
  R.timings_s["optimize"] = sw.lap();

  const Eigen::VectorXd X = pack_field_2d(R.field);
  R.final_bands = energy.bands(X);
  R.energy_density = energy.facet_density(X);
  R.singularities = singularities_2d(R.mesh, R.topo, R.field, R.constraints.corner_vertices);
  for (int c : R.constraints.corner_vertices) {
    R.corner_terms += boundary_vertex_index_quarters_2d(R.mesh, R.topo, R.field, c) / 4.0;
  }
  R.stats = frame_stats_2d(R.field, R.constraints);
  R.timings_s["analysis"] = sw.lap();
  return R;
}

}  // namespace skewframe
