// The 2D pipeline (Desobry et al. Sec. 2): constraints (Sec. 2.4), smooth cross-field
// start, MBO (Eq. 6), then singularities and frame statistics (MATH.md sec. 6); on a
// curved surface the same steps with transport (MATH.md sec. 9).
#include "skewframe/field/pipeline_2d.h"

#include <chrono>
#include <cmath>

#include "skewframe/core/errors.h"
#include "skewframe/core/threads.h"
#include "skewframe/mesh/components.h"
#include "skewframe/mesh/curvature.h"
#include "skewframe/mesh/facet_order.h"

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
// The MBO of each connected component on its own (components.h): the same energy,
// since it is a sum over adjacent pairs, but the stop rule and the explore phase's best
// iterate hold per component. The field starts from R.initial and R.constraints.
MboResult2D optimize_by_component_2d(FieldResult2D& R, const FieldOptions2D& opt) {
  double g0 = 0, g1 = 0;
  MboResult2D M;
  M.field = R.initial;
  std::vector<std::vector<MboIteration>> histories;
  std::vector<double> finals;
  for (const Component2D& c : split_components_2d(R.mesh, R.topo)) {
    const TriTopology topo = build_tri_topology(c.mesh);
    Constraints2D C;
    FrameField2D start;
    for (int f : c.facets) {
      C.facets.push_back(R.constraints.facets[f]);
      start.ub.push_back(R.initial.ub[f]);
      start.vb.push_back(R.initial.vb[f]);
    }
    const auto pairs = facet_pairs_2d(c.mesh, topo, opt.weights);
    const SmoothnessEnergy2D energy(pairs, c.mesh.num_facets(), opt.lambda, opt.fourier);
    MboResult2D r = optimize_mbo_2d(start, energy, boundary_free_slots_2d(topo, C), C, opt.mbo);
    for (std::size_t i = 0; i < c.facets.size(); ++i) {
      M.field.ub[c.facets[i]] = r.field.ub[i];
      M.field.vb[c.facets[i]] = r.field.vb[i];
    }
    M.initial_energy += r.initial_energy;
    M.final_energy += r.final_energy;
    M.rejected_steps += r.rejected_steps;
    M.evaluations += r.evaluations;
    M.factorizations += r.factorizations;
    M.cg_iterations += r.cg_iterations;
    M.held_facets += r.held_facets;
    M.repaired_facets += r.repaired_facets;
    g0 += r.initial_gradient_norm * r.initial_gradient_norm;
    g1 += r.gradient_norm * r.gradient_norm;
    R.component_solves.push_back({c.mesh.num_facets(), r.initial_energy, r.final_energy,
                                  static_cast<int>(r.iterations.size()),
                                  static_cast<int>(r.iterations.size()) + r.rejected_steps, r.stop_reason});
    histories.push_back(std::move(r.iterations));
    finals.push_back(r.final_energy);
  }
  M.iterations = merge_iterations(histories, finals);
  M.initial_gradient_norm = std::sqrt(g0);
  M.gradient_norm = std::sqrt(g1);
  M.stop_reason = merge_stop_reasons(R.component_solves);
  return M;
}

}  // namespace

FieldResult2D compute_field_2d(TriMesh2D mesh, const FieldOptions2D& options) {
  FieldOptions2D opt = options;
  // The paper's scheme as printed uses its own c4 form (Eq. 5).
  if (opt.mbo.solver == MboSolver::Paper) opt.fourier.c4 = C4Form::Paper;
  if (!(opt.lambda >= 0) || !std::isfinite(opt.lambda)) throw UsageError("lambda must be a finite number >= 0");
  if (!(opt.mbo.tau > 0) || !std::isfinite(opt.mbo.tau)) throw UsageError("tau must be a finite number > 0");
  if (!(opt.mbo.b >= 0) || !std::isfinite(opt.mbo.b)) throw UsageError("the boundary weight b must be a finite number >= 0");
  if (!(opt.constraints.feature_angle_deg > 0 && opt.constraints.feature_angle_deg < 180)) {
    throw UsageError("the feature angle must be in (0, 180) degrees");
  }
  FieldResult2D R;
  const ScopedThreads threads(opt.mbo.threads);
  R.threads = threads.used();
  R.c4 = opt.fourier.c4;
  Stopwatch sw;
  R.mesh = std::move(mesh);
  R.topo = build_tri_topology(R.mesh);
  if (R.topo.boundary_edges.empty() && !R.mesh.is_surface()) throw InputError(R.mesh.source + ": the domain has no boundary");
  R.constraints = boundary_constraints_2d(R.mesh, R.topo, opt.constraints);
  if (!opt.constraints_file.empty()) apply_user_constraints_2d(opt.constraints_file, R.mesh, R.constraints);
  R.timings_s["constraints"] = sw.lap();

  const int nf = R.mesh.num_facets();
  const auto input_pairs = facet_pairs_2d(R.mesh, R.topo, opt.weights);
  R.initial = init_field_2d(nf, input_pairs, R.constraints, opt.init,
                            R.mesh.is_surface() ? principal_cross_4(R.mesh) : std::vector<std::complex<double>>{});

  // The optimizer works on the facets in breadth-first order (mesh/facet_order.h): W
  // holds the mesh, topology, constraints and start in that order, and every per-facet
  // result goes back to the input's order. The start is solved in the input's order:
  // from a spatially sorted order (Morton, measured) CHOLMOD's minimum-degree ordering
  // of the PolyVector system fills more, 2.1 against 1.7 s of init on the 100k plate.
  const std::vector<int> order = breadth_first_order(nf, input_pairs);
  FieldResult2D W;
  W.mesh = R.mesh;
  W.mesh.triangles = gather(R.mesh.triangles, order);
  if (!R.mesh.triangle_tags.empty()) W.mesh.triangle_tags = gather(R.mesh.triangle_tags, order);
  if (R.mesh.is_surface()) W.mesh.basis = gather(R.mesh.basis, order);
  W.topo = build_tri_topology(W.mesh);
  W.constraints.facets = gather(R.constraints.facets, order);
  W.initial = {gather(R.initial.ub, order), gather(R.initial.vb, order)};
  const auto pairs = facet_pairs_2d(W.mesh, W.topo, opt.weights);
  SmoothnessEnergy2D energy(pairs, nf, opt.lambda, opt.fourier);
  R.initial_bands = energy.bands(pack_field_2d(W.initial));
  R.timings_s["init"] = sw.lap();

  if (W.topo.num_components > 1) {
    R.mbo = optimize_by_component_2d(W, opt);
    R.component_solves = std::move(W.component_solves);
  } else {
    const auto bslots = boundary_free_slots_2d(W.topo, W.constraints);
    W.topo = TriTopology();  // not needed past here: their memory goes to the optimizer
    W.mesh = TriMesh2D();
    // The descent's factorization numbers its unknowns in the input's order (MboProblem::
    // factor_order): by_input[f] = the working index of input facet f.
    std::vector<int> by_input(nf);
    for (int k = 0; k < nf; ++k) by_input[order[k]] = k;
    R.mbo = optimize_mbo_2d(W.initial, energy, bslots, W.constraints, opt.mbo, std::move(by_input));
    R.component_solves = {{nf, R.mbo.initial_energy, R.mbo.final_energy,
                           static_cast<int>(R.mbo.iterations.size()),
                           static_cast<int>(R.mbo.iterations.size()) + R.mbo.rejected_steps, R.mbo.stop_reason}};
  }
  const Eigen::VectorXd X = pack_field_2d(R.mbo.field);
  R.mbo.field = {scatter(R.mbo.field.ub, order), scatter(R.mbo.field.vb, order)};
  R.field = R.mbo.field;
  R.timings_s["optimize"] = sw.lap();

  R.final_bands = energy.bands(X);
  R.energy_density = scatter(energy.facet_density(X), order);
  R.singularities = singularities_2d(R.mesh, R.topo, R.field, R.constraints.corner_vertices);
  for (int c : R.constraints.corner_vertices) {
    R.corner_terms += corner_term_quarters_2d(R.mesh, R.topo, R.field, c) / 4.0;
  }
  R.stats = frame_stats_2d(R.field, R.constraints);
  R.timings_s["analysis"] = sw.lap();
  return R;
}

}  // namespace skewframe
