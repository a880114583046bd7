// The 3D pipeline (Desobry et al. Sec. 3): constraints (boundary normals, sharp
// features), Ray et al. 2016 octahedral start, MBO (Eq. 6) on the coefficients of
// Eq. 9, then singular edges and frame statistics (MATH.md sec. 6).
#include "skewframe/field/pipeline_3d.h"

#include <chrono>
#include <cmath>

#include "skewframe/core/errors.h"
#include "skewframe/field/frame_repair_3d.h"
#include "skewframe/field/polyvector_init_3d.h"
#include "skewframe/core/threads.h"
#include "skewframe/mesh/facet_order.h"
#include "skewframe/mesh/components.h"

namespace skewframe {

namespace {
double lap(std::chrono::steady_clock::time_point& t) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - t).count();
  t = now;
  return s;
}
struct MboStages3D {
  MboResult continuation, final;  // X cleared in both
  FrameField3D field;
  bool continuation_accepted = false;
  bool continued_run = false;    // a final stage ran from the continuation's field
  bool direct_run = false;       // a final stage ran from the initial field
  std::string valid_stage = "none";  // the final stage on valid frames: none, kept, rejected
  int discarded_iterations = 0;  // iterations of a final stage run and not kept
};

// A final stage run after `earlier`: its iteration times count from earlier's end.
void start_clock_after(MboResult& later, const MboResult& earlier) {
  const double t = earlier.iterations.empty() ? 0.0 : earlier.iterations.back().seconds;
  for (auto& it : later.iterations) it.seconds += t;
}

int degenerate_frames(const Eigen::VectorXd& X) {
  const FrameField3D F = unpack_field_3d(X);
  int n = 0;
  for (const auto& f : F.dirs) n += degenerate_frame_3d(f, deg2rad(kDegenerateFrameDeg));
  return n;
}

// The MBO of one mesh (the whole domain, or one component): at continuation_lambda
// first when it is > 0, then at opt.lambda; final.initial_energy is the energy of
// `initial` at opt.lambda (see below for when the continuation's result is kept).
MboStages3D run_mbo_3d(const TetMesh& mesh, const TetTopology& topo, const Constraints3D& C,
                       const FrameField3D& initial, const FieldOptions3D& opt, double continuation_lambda) {
  const auto pairs = facet_pairs_3d(mesh, topo, opt.weights);
  const SmoothnessEnergy3D energy(pairs, mesh.num_facets(), opt.lambda);
  MboStages3D S;
  MboProblem P;
  P.dim = 3;
  for (int k = 0; k < mesh.num_facets(); ++k) {
    for (int i = C.facets[k].count; i < 3; ++i) P.free_slots.push_back(3 * k + i);
  }
  P.boundary_slots = boundary_free_slots_3d(topo, C);
  P.degenerate = [](const double* x) {
    return degenerate_frame_3d({Vec3(x[0], x[1], x[2]), Vec3(x[3], x[4], x[5]), Vec3(x[6], x[7], x[8])}, deg2rad(kDegenerateFrameDeg));
  };
  P.repair = repair_frame_3d;
  const Eigen::VectorXd X0 = pack_field_3d(initial);
  auto at_target = [&] {
    P.energy = [&energy](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return energy.evaluate(X, g); };
    P.model = energy.model();
  };
  auto faults = [&](const Eigen::VectorXd& X) {
    return degenerate_frames(X) + singular_edges_3d(mesh, topo, unpack_field_3d(X)).other;
  };
  if (continuation_lambda > 0) {
    const SmoothnessEnergy3D relaxed(pairs, mesh.num_facets(), continuation_lambda);
    P.energy = [&relaxed](const Eigen::VectorXd& X, Eigen::VectorXd* g) { return relaxed.evaluate(X, g); };
    P.model = relaxed.model();
    auto run = [&](const char* name) { if (opt.mbo.on_run) opt.mbo.on_run(name); };
    run("continuation 1/2");
    const int initial_faults = faults(X0);
    MboOptions stage = opt.mbo;
    stage.checkpoint_iterations = continuation_checkpoints(opt.continuation_check);
    stage.final_descent = false;  // its faults decide which final stage runs
    stage.tolerance = opt.continuation_tolerance;
    stage.abandon = [&](const Eigen::VectorXd& X) { return faults(X) > initial_faults; };
    S.continuation = optimize_mbo(X0, P, stage);
    at_target();
    // Which final stage to run, and whether both: the one valid for hex meshing (no
    // degenerate frame, no singular edge of another kind than valence 3 and 5) is kept,
    // then the lower energy. (MATH.md sec. 8: the continuation lets a rhombus prism
    // reach its constant field, while on round parts the low lambda skews and collapses
    // frames, and the final stage keeps that.)
    //  - The continuation made faults the initial field did not have: the final stage
    //    runs from the initial field only (measured: a cylinder of 3,975 tets, 15 faults
    //    after the continuation, 12 after its final stage, 0 from the initial field; a
    //    ball of 2,704 tets, 725 / 259 / 2).
    //  - Otherwise from the continuation's field; only when that ends with faults does
    //    the final stage also run from the initial field, and the better is kept
    //    (measured without faults: a sheared box ties, the twisted bar of 18.8k tets ends
    //    at 240.542 against 240.558 from the initial field).
    // The iterations of a run not kept still count.
    // An abandoned continuation (MboOptions::abandon) has more faults than the initial field.
    S.direct_run = faults(S.continuation.X) > initial_faults;
    if (S.direct_run) {
      run("final stage from the initial field");
      S.final = optimize_mbo(X0, P, opt.mbo);
      S.continuation_accepted = false;
    } else {
      run("continuation 2/2");
      S.continued_run = true;
      S.final = optimize_mbo(S.continuation.X, P, opt.mbo);
      S.continuation_accepted = true;
      const int continued_faults = faults(S.final.X);
      // An interrupted stage is the run's result (the best field so far): no other runs.
      if (continued_faults > 0 && S.final.stop_reason != "interrupted") {
        S.direct_run = true;
        run("final stage from the initial field");
        MboResult direct = optimize_mbo(X0, P, opt.mbo);
        const int direct_faults = faults(direct.X);
        S.continuation_accepted = continued_faults < direct_faults ||
                                  (continued_faults == direct_faults && S.final.final_energy <= direct.final_energy);
        if (!S.continuation_accepted) {
          // The direct run started after the continued one: its clock starts that much later.
          start_clock_after(direct, S.final);
          std::swap(S.final, direct);
        }
        S.discarded_iterations = direct.iterations_run();
      }
    }
    S.continuation.X = Eigen::VectorXd();
  } else {
    at_target();
    S.final = optimize_mbo(X0, P, opt.mbo);
  }
  // Frames that flatten: where the final stage still has degenerate frames (its repair
  // descent rejected for its cost, or not reached at the iteration cap), a final stage
  // on valid frames (MboOptions::valid_frames) runs from the initial field, and the one
  // with fewer faults is kept, then the lower energy. On a solid torus at lambda 1 the
  // default's MBO steps flatten almost every frame (its three directions into one plane:
  // such a frame is symmetric about the plane's normal, so it varies as smoothly as a
  // line field) and stop at the iteration cap with 8,673 of 8,704 frames degenerate;
  // the stage on valid frames ends with none (docs/design-3d.md, "Frames that flatten").
  if (opt.valid_frames_stage && opt.mbo.solver != MboSolver::Paper && S.final.stop_reason != "interrupted" &&
      degenerate_frames(S.final.X) > 0) {
    if (opt.mbo.on_run) opt.mbo.on_run("final stage on valid frames");
    MboOptions v = opt.mbo;
    v.valid_frames = true;
    MboResult valid = optimize_mbo(X0, P, v);
    const int f_default = faults(S.final.X), f_valid = faults(valid.X);
    const bool keep = f_valid < f_default || (f_valid == f_default && valid.final_energy < S.final.final_energy);
    S.valid_stage = keep ? "kept" : "rejected";
    if (keep) {
      S.continuation_accepted = false;
      start_clock_after(valid, S.final);
      std::swap(S.final, valid);
    }
    S.discarded_iterations += valid.iterations_run();
  }
  // Iteration times count from the start of the optimization, continuation included.
  const double t_continuation = S.continuation.iterations.empty() ? 0.0 : S.continuation.iterations.back().seconds;
  for (auto& it : S.final.iterations) it.seconds += t_continuation;
  // Energies are reported at the target lambda from the initial field on.
  S.final.initial_energy = energy.evaluate(pack_field_3d(initial), nullptr);
  S.field = unpack_field_3d(S.final.X);
  S.final.X = Eigen::VectorXd();
  return S;
}

}  // namespace

std::vector<int> continuation_checkpoints(int n) {
  if (n <= 0) return {};
  return {std::max(1, n * 3 / 10), n};
}

FieldResult3D compute_field_3d(TetMesh mesh, const FieldOptions3D& opt) {
  if (!(opt.lambda >= 0) || !std::isfinite(opt.lambda)) throw UsageError("lambda must be a finite number >= 0");
  if (!(opt.mbo.tau > 0) || !std::isfinite(opt.mbo.tau)) throw UsageError("tau must be a finite number > 0");
  if (!(opt.mbo.b >= 0) || !std::isfinite(opt.mbo.b)) throw UsageError("the boundary weight b must be a finite number >= 0");
  if (!(opt.constraints.feature_angle_deg > 0 && opt.constraints.feature_angle_deg < 180)) {
    throw UsageError("the feature angle must be in (0, 180) degrees");
  }
  FieldResult3D R;
  const ScopedThreads threads(opt.mbo.threads);
  R.threads = threads.used();
  auto t = std::chrono::steady_clock::now();
  R.mesh = std::move(mesh);
  R.topo = build_tet_topology(R.mesh);
  if (R.topo.boundary_faces.empty()) throw InputError(R.mesh.source + ": the domain has no boundary");
  R.constraints = boundary_constraints_3d(R.mesh, R.topo, opt.constraints);
  if (!opt.constraints_file.empty()) apply_user_constraints_3d(opt.constraints_file, R.mesh, R.constraints);
  R.timings_s["constraints"] = lap(t);

  // The start and the stages run on the tets in breadth-first order (mesh/facet_order.h):
  // W holds the mesh, topology and constraints in that order (the tet graph's neighbours
  // sit close in memory; gmsh's order scatters them), and the initial and final fields go
  // back to the input's order.
  FieldResult3D W;
  const auto input_pairs = facet_pairs_3d(R.mesh, R.topo, opt.weights);
  const std::vector<int> order = breadth_first_order(R.mesh.num_facets(), input_pairs);
  W.mesh = R.mesh;
  W.mesh.tets = gather(R.mesh.tets, order);
  W.topo = build_tet_topology(W.mesh);
  W.constraints.facets = gather(R.constraints.facets, order);
  const auto pairs = facet_pairs_3d(W.mesh, W.topo, opt.weights);
  SmoothnessEnergy3D energy(pairs, W.mesh.num_facets(), opt.lambda);
  R.start.requested = opt.init.kind;
  // The PolyVector start can only win where the fixed directions ask for skew: some tet
  // holds two of them further than 5 deg from perpendicular (sharp edges of a wedge or a
  // rhombus prism, skewed user constraints). Elsewhere it is not computed.
  bool skewed = false;
  for (const FacetConstraint3D& c : W.constraints.facets)
    for (int i = 0; i < c.count && !skewed; ++i)
      for (int j = i + 1; j < c.count && !skewed; ++j)
        skewed = std::abs(c.dir[i].normalized().dot(c.dir[j].normalized())) > std::sin(deg2rad(5.0));
  if (opt.init.kind == InitKind::PolyVector && !skewed) {
    R.start.polyvector_skipped = true;
    InitOptions2D smooth = opt.init;
    smooth.kind = InitKind::Smooth;
    W.initial = init_field_3d(W.mesh, W.topo, pairs, W.constraints, smooth);
    R.start.used = InitKind::Smooth;
    R.start.orthogonal_energy = energy.evaluate(pack_field_3d(W.initial), nullptr);
  } else if (opt.init.kind == InitKind::PolyVector) {
    InitOptions2D smooth = opt.init;
    smooth.kind = InitKind::Smooth;
    FrameField3D orthogonal = init_field_3d(W.mesh, W.topo, pairs, W.constraints, smooth);
    PolyVectorStart3D pv = polyvector_start_3d(W.mesh.num_facets(), pairs, W.constraints, orthogonal);
    R.start.fallback_tets = pv.fallback_facets;
    R.start.cg_iterations = pv.cg_iterations;
    R.start.orthogonal_energy = energy.evaluate(pack_field_3d(orthogonal), nullptr);
    R.start.polyvector_energy = energy.evaluate(pack_field_3d(pv.field), nullptr);
    // Clearly lower only: by 0.1%, and not where the orthogonal start is already a zero
    // of E_s (a box: both are exact, to round-off).
    const double zero = 1e-12 * static_cast<double>(pairs.size());
    const bool keep = R.start.orthogonal_energy > zero &&
                      R.start.polyvector_energy < (1 - 1e-3) * R.start.orthogonal_energy;
    R.start.used = keep ? InitKind::PolyVector : InitKind::Smooth;
    W.initial = keep ? std::move(pv.field) : std::move(orthogonal);
  } else if (opt.init.kind == InitKind::Random || opt.init.kind == InitKind::RandomOrthogonal) {
    // Drawn tet by tet in the input's order, so a seed gives each tet the same start
    // whatever the working order.
    W.initial.dirs = gather(init_field_3d(R.mesh, R.topo, input_pairs, R.constraints, opt.init).dirs, order);
    R.start.used = opt.init.kind;
  } else {
    W.initial = init_field_3d(W.mesh, W.topo, pairs, W.constraints, opt.init);
    R.start.used = opt.init.kind;
    if (opt.init.kind == InitKind::Smooth) R.start.orthogonal_energy = energy.evaluate(pack_field_3d(W.initial), nullptr);
  }
  R.start.energy = energy.evaluate(pack_field_3d(W.initial), nullptr);
  R.initial_bands = energy.bands(pack_field_3d(W.initial));
  R.timings_s["init"] = lap(t);

  // The paper's scheme as printed has no continuation.
  if (opt.continuation > 0 && opt.continuation < 1 && opt.lambda > 0 && opt.mbo.solver != MboSolver::Paper) {
    R.continuation_lambda = opt.continuation * opt.lambda;
    R.continuation_checkpoints = continuation_checkpoints(opt.continuation_check);
  }
  if (W.topo.num_components > 1) {
    // Each connected component on its own (components.h), merged back.
    std::vector<std::vector<MboIteration>> histories, cont_histories;
    std::vector<double> finals, cont_finals;
    double g0 = 0, g1 = 0;
    R.continuation_accepted = R.continuation_lambda > 0;
    W.field = W.initial;
    for (const Component3D& c : split_components_3d(W.mesh, W.topo)) {
      const TetTopology topo = build_tet_topology(c.mesh);
      Constraints3D C;
      FrameField3D start;
      for (int k : c.facets) {
        C.facets.push_back(W.constraints.facets[k]);
        start.dirs.push_back(W.initial.dirs[k]);
      }
      MboStages3D s = run_mbo_3d(c.mesh, topo, C, start, opt, R.continuation_lambda);
      for (std::size_t i = 0; i < c.facets.size(); ++i) W.field.dirs[c.facets[i]] = s.field.dirs[i];
      R.mbo.initial_energy += s.final.initial_energy;
      R.mbo.final_energy += s.final.final_energy;
      R.mbo.rejected_steps += s.final.rejected_steps;
      R.mbo.evaluations += s.final.evaluations;
      R.mbo.factorizations += s.final.factorizations;
      R.mbo.cg_iterations += s.final.cg_iterations;
      R.mbo.held_facets += s.final.held_facets;
      R.mbo.repaired_facets += s.final.repaired_facets;
      if (s.final.repair != "none" && R.mbo.repair != "kept") R.mbo.repair = s.final.repair;  // "kept" if any component kept it
      g0 += s.final.initial_gradient_norm * s.final.initial_gradient_norm;
      g1 += s.final.gradient_norm * s.final.gradient_norm;
      R.continuation_accepted = R.continuation_accepted && s.continuation_accepted;
      R.direct_stage_run = R.direct_stage_run || s.direct_run;
      R.continued_stage_run = R.continued_stage_run || s.continued_run;
      if (s.valid_stage != "none" && R.valid_frames_stage != "kept") R.valid_frames_stage = s.valid_stage;  // "kept" if any component kept it
      R.discarded_iterations += s.discarded_iterations;
      R.continuation_mbo.initial_energy += s.continuation.initial_energy;
      R.continuation_mbo.final_energy += s.continuation.final_energy;
      R.continuation_mbo.rejected_steps += s.continuation.rejected_steps;
      R.component_solves.push_back({c.mesh.num_facets(), s.final.initial_energy, s.final.final_energy,
                                    static_cast<int>(s.final.iterations.size()),
                                    s.continuation.iterations_run() + s.final.iterations_run() + s.discarded_iterations,
                                    s.final.stop_reason});
      histories.push_back(std::move(s.final.iterations));
      finals.push_back(s.final.final_energy);
      cont_histories.push_back(std::move(s.continuation.iterations));
      cont_finals.push_back(s.continuation.final_energy);
    }
    R.mbo.iterations = merge_iterations(histories, finals);
    R.mbo.initial_gradient_norm = std::sqrt(g0);
    R.mbo.gradient_norm = std::sqrt(g1);
    R.mbo.stop_reason = merge_stop_reasons(R.component_solves);
    R.continuation_mbo.iterations = merge_iterations(cont_histories, cont_finals);
  } else {
    MboStages3D s = run_mbo_3d(W.mesh, W.topo, W.constraints, W.initial, opt, R.continuation_lambda);
    R.mbo = std::move(s.final);
    R.continuation_mbo = std::move(s.continuation);
    R.continuation_accepted = s.continuation_accepted;
    R.direct_stage_run = s.direct_run;
    R.continued_stage_run = s.continued_run;
    R.discarded_iterations = s.discarded_iterations;
    R.valid_frames_stage = s.valid_stage;
    W.field = std::move(s.field);
    R.component_solves = {{W.mesh.num_facets(), R.mbo.initial_energy, R.mbo.final_energy,
                           static_cast<int>(R.mbo.iterations.size()),
                           R.continuation_mbo.iterations_run() + R.mbo.iterations_run() + s.discarded_iterations,
                           R.mbo.stop_reason}};
  }
  R.initial.dirs = scatter(W.initial.dirs, order);
  R.field.dirs = scatter(W.field.dirs, order);
  R.timings_s["optimize"] = lap(t);

  const Eigen::VectorXd X = pack_field_3d(W.field);
  R.final_bands = energy.bands(X);
  R.energy_density = scatter(energy.facet_density(X), order);
  R.singular = singular_edges_3d(R.mesh, R.topo, R.field, opt.constraints.feature_angle_deg);
  R.stats = frame_stats_3d(R.field, R.constraints);
  R.alignment = face_alignment_3d(R.field, R.mesh, R.topo, opt.constraints.feature_angle_deg);
  R.timings_s["analysis"] = lap(t);
  return R;
}

}  // namespace skewframe
