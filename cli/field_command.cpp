// The `skewframe field` command (see field_command.h).
// The skewframe command: parse options, read the mesh, call the library, write the
// results, exit with a documented code (README "Exit codes"): 0 ok, 2 bad usage or
// parameter, 3 bad input (or unwritable output), 4 numerical failure, 1 internal error.
#include <CLI/CLI.hpp>
#include <omp.h>
#include <sys/resource.h>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <unistd.h>

#include "cli/field_command.h"
#include "cli/cli_support.h"
#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/representation/sh_3d.h"
#include "skewframe/io/field_files.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/analysis/run_warnings.h"
#include "skewframe/io/report_json.h"
#include "skewframe/io/write_mesh_msh.h"

namespace fs = std::filesystem;

namespace skewframe::cli {

namespace {


nlohmann::json parameters_json(const FieldArgs& a, int dim, double lambda, const MboOptions& mbo,
                               double feature_angle) {
  nlohmann::json p = mbo_parameters_json(mbo);
  p.update({{"input", a.input}, {"dim", dim}, {"size", a.size.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.size)},
            {"lambda", lambda}, {"weights", a.weights},
            {"init", a.init.empty() ? (dim == 3 && mbo.solver == MboSolver::Paper ? "smooth" : "polyvector") : a.init},
            {"seed", a.seed}, {"feature_angle_deg", feature_angle}, {"constraints", a.constraints}});
  if (dim == 2) {
    p["surface"] = a.surface;
    p["c4"] = a.c4;
    p["energy"] = a.energy;
  } else {
    p["printed_lambda"] = kGeometricBand2Weight * lambda;  // the paper's Eq. 9 convention
    p["continuation_check"] = a.continuation_check;
    p["continuation_tolerance"] = a.continuation_tolerance;
    // The final descent's repair rule in effect (MboOptions::repair_energy_slack):
    // `skewframe hex` keeps the repaired field whatever its energy (null).
    p["repair"] = repair_parameters_json(mbo);
  }
  return p;
}

// The parameters with the mesh size in effect when the input was meshed from a model.
nlohmann::json with_mesh_size(nlohmann::json p, double mesh_size, const std::string& rule) {
  add_mesh_size(p, mesh_size, rule);
  return p;
}

// Peak resident memory of this process so far, in MB.
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KB on Linux
}

void write_report(const StagedOutput& out, nlohmann::json report, const FieldArgs& a, const Warnings& w) {
  report["solver"] = report["parameters"]["solver"];
  report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  add_trace(report, a, w);
  std::ofstream js = open_output_file(out.path("report.json"));
  js << report.dump(2) << "\n";
  close_output_file(js, out.path("report.json"));
}

int finish_code() { return stop_requested() ? interrupt_exit_code() : kExitOk; }

int run_field_2d(FieldArgs& a, RawMesh raw, StagedOutput& out, std::chrono::steady_clock::time_point t_start) {
  FieldOptions2D o = field_options_2d(a);
  TriMesh2D mesh = build_tri_mesh(raw);  // a planar domain or a curved surface
  const double mesh_size = raw.mesh_size;
  const std::string mesh_size_rule = raw.mesh_size_rule;
  const std::vector<std::string> read_warnings = input_warnings(a.input, raw, 2);
  raw = RawMesh();
  const double t_read = seconds_since(t_start);
  Warnings w(a.quiet);
  for (const std::string& m : read_warnings) w.add(m);
  auto progress = install_progress(o.mbo, a, 2, mesh.num_facets(), false);
  announce_size(a, 2, mesh.num_facets(), mesh.num_vertices(), progress->estimate_s(), w);

  FieldResult2D R = compute_field_2d(std::move(mesh), o);
  progress->finish();
  R.timings_s["read"] = t_read;
  field_warnings_2d(R, a, w);

  if (!a.quiet) std::fprintf(stderr, "skewframe: writing the results ...\n");
  const auto t_write = std::chrono::steady_clock::now();
  write_field_files_2d(out.path(""), R, {a.png_px, a.vtu_ascii ? VtkEncoding::Ascii : VtkEncoding::Binary});
  R.timings_s["write"] = seconds_since(t_write);
  R.timings_s["total"] = seconds_since(t_start);
  write_report(out, report_2d(R, with_mesh_size(parameters_json(a, 2, o.lambda, o.mbo, o.constraints.feature_angle_deg), mesh_size, mesh_size_rule)), a, w);
  out.commit();
  if (!a.quiet) {
    std::fprintf(stderr, "skewframe: E_s %.6e -> %.6e in %zu MBO iterations (%s), %zu singularities, %.2f s%s\n",
                 R.mbo.initial_energy, R.mbo.final_energy, R.mbo.iterations.size(), R.mbo.stop_reason.c_str(),
                 R.singularities.size(), R.timings_s["total"], w.list().empty() ? "" : (", " + std::to_string(w.list().size()) + " warning(s)").c_str());
    std::fprintf(stderr, "skewframe: results in %s/ (report.json, field.png, result.pvd: field.vtu, frames.vtp, singularities.vtu, features.vtu; field.msh, mesh.msh, field.txt)%s\n",
                 a.output.c_str(), stop_requested() ? ", marked interrupted" : "");
  }
  return finish_code();
}

}  // namespace

FieldOptions3D field_options_3d(const FieldArgs& a) {
  FieldOptions3D o;
  o.weights = a.opt.weights;
  o.constraints.feature_angle_deg = a.opt.constraints.feature_angle_deg;
  o.constraints_file = a.constraints;
  o.init = a.opt.init;
  o.mbo = a.opt.mbo;  // iteration controls from the command line
  apply_mbo_defaults_3d(o, !a.solver.empty(), !a.descent.empty(), !a.init.empty(), a.tau, a.b);
  if (a.lambda) o.lambda = *a.lambda;
  o.continuation = a.continuation;
  o.continuation_check = a.continuation_check;
  o.continuation_tolerance = a.continuation_tolerance;
  return o;
}

nlohmann::json field_parameters_json(const FieldArgs& a, int dim, double lambda, const MboOptions& mbo, double feature_angle) {
  return parameters_json(a, dim, lambda, mbo, feature_angle);
}

namespace {

int run_field_3d(FieldArgs& a, RawMesh raw, StagedOutput& out, std::chrono::steady_clock::time_point t_start) {
  FieldOptions3D o = field_options_3d(a);
  TetMesh mesh = build_tet_mesh(raw);
  const double mesh_size = raw.mesh_size;
  const std::string mesh_size_rule = raw.mesh_size_rule;
  const std::vector<std::string> read_warnings = input_warnings(a.input, raw, 3);
  raw = RawMesh();
  const double t_read = seconds_since(t_start);
  Warnings w(a.quiet);
  for (const std::string& m : read_warnings) w.add(m);
  if (mesh.reoriented > 0) w.add(std::to_string(mesh.reoriented) + " inverted tetrahedra were reoriented");
  const bool continuation = o.continuation > 0 && o.lambda > 0 && o.mbo.solver != MboSolver::Paper;
  auto progress = install_progress(o.mbo, a, 3, mesh.num_facets(), continuation);
  announce_size(a, 3, mesh.num_facets(), mesh.num_vertices(), progress->estimate_s(), w);
  FieldResult3D R = compute_field_3d(std::move(mesh), o);
  progress->finish();
  R.timings_s["read"] = t_read;
  for (const std::string& m : result_warnings_3d(R, a.input, o.mbo.solver, o.mbo.max_iterations)) w.add(m);

  if (!a.quiet) std::fprintf(stderr, "skewframe: writing the results ...\n");
  const auto t_write = std::chrono::steady_clock::now();
  write_field_files_3d(out.path(""), R, {a.png_px, a.vtu_ascii ? VtkEncoding::Ascii : VtkEncoding::Binary});
  R.timings_s["write"] = seconds_since(t_write);
  R.timings_s["total"] = seconds_since(t_start);
  write_report(out, report_3d(R, with_mesh_size(parameters_json(a, 3, o.lambda, o.mbo, o.constraints.feature_angle_deg), mesh_size, mesh_size_rule)), a, w);
  out.commit();
  if (!a.quiet) {
    std::fprintf(stderr, "skewframe: E_s %.6e -> %.6e in %zu MBO iterations (%s), singular edges: %d valence 3, %d valence 5, %d other; on the boundary %d +1/4, %d -1/4, %d other; %.2f s%s\n",
                 R.mbo.initial_energy, R.mbo.final_energy, R.mbo.iterations.size(), R.mbo.stop_reason.c_str(),
                 R.singular.valence3, R.singular.valence5, R.singular.other, R.singular.boundary_plus,
                 R.singular.boundary_minus, R.singular.boundary_other, R.timings_s["total"],
                 w.list().empty() ? "" : (", " + std::to_string(w.list().size()) + " warning(s)").c_str());
    std::fprintf(stderr, "skewframe: results in %s/ (report.json, field.png, result.pvd: field.vtu, frames.vtp, singular_edges.vtu, features.vtu; field.msh, mesh.msh, field.txt)%s\n",
                 a.output.c_str(), stop_requested() ? ", marked interrupted" : "");
  }
  return finish_code();
}

int run_field_impl(FieldArgs& a) {
  const auto t_start = std::chrono::steady_clock::now();
  apply_common_field_options(a);
  if (a.dim != 0 && a.dim != 2 && a.dim != 3) throw UsageError("--dim must be 2 or 3");
  if (a.png_px < 200 || a.png_px > 20000) throw UsageError("--png-size must be in [200, 20000]");
  check_weights(a);
  ReadOptions ro;
  parse_size(a.size, ro);
  if (a.surface && a.dim == 3) throw UsageError("--surface computes a 2D field on a surface: it excludes --dim 3");
  ro.dim = a.dim == 2 || a.surface ? 2 : 3;  // a model without volumes meshes to triangles only
  // The output folder is checked (and its staging folder made) before any work.
  StagedOutput out(a.output, ".skewframe-partial-", a.force, {a.input, a.constraints});
  set_save_on_interrupt(a.save_on_interrupt);
  announce_read(a.input, a.quiet);
  RawMesh raw = read_mesh(a.input, ro);
  const bool three_d = a.dim == 3 || (a.dim == 0 && !a.surface && has_volume(raw));
  return three_d ? run_field_3d(a, std::move(raw), out, t_start) : run_field_2d(a, std::move(raw), out, t_start);
}

}  // namespace

// Sets the progress lines, the stage names and the stop request on the optimizer.
std::shared_ptr<Progress> install_progress(MboOptions& m, const FieldArgs& a, int dim, long facets, bool continuation) {
  auto p = std::make_shared<Progress>(a.quiet, dim, facets, continuation, m.max_iterations);
  m.on_stage = [p](const char* stage) {
    set_optimizing(true);
    p->stage(stage);
  };
  m.on_run = [p](const char* run) { p->run(run); };
  m.on_iteration = [p](int it, double e, double rel, double) { p->iteration(it, e, rel); };
  m.should_stop = [] { return stop_requested(); };
  return p;
}

void check_weights(const FieldArgs& a) {
  if (a.lambda && (!(*a.lambda >= 0) || !std::isfinite(*a.lambda))) throw UsageError("lambda must be a finite number >= 0");
  if (a.tau && (!(*a.tau > 0) || !std::isfinite(*a.tau))) throw UsageError("tau must be a finite number > 0");
  if (a.b && (!(*a.b >= 0) || !std::isfinite(*a.b))) throw UsageError("the boundary weight b must be a finite number >= 0");
  const double fa = a.opt.constraints.feature_angle_deg;
  if (!(fa > 0 && fa < 180)) throw UsageError("the feature angle must be in (0, 180) degrees");
}

void field_warnings_2d(const FieldResult2D& R, const FieldArgs& a, Warnings& w) {
  for (const std::string& m : result_warnings_2d(R, a.input, a.opt.mbo.solver, a.opt.mbo.max_iterations)) w.add(m);
}

void announce_size(const FieldArgs& a, int dim, long facets, long vertices, double estimate_s, Warnings& w) {
  const char* kind = dim == 3 ? "tetrahedra" : "triangles";
  if (!a.quiet) {
    const std::string guess = estimate_s * 3 < 5 ? "a few seconds"
                              : human_seconds(estimate_s) + " (a rough guess: " + human_seconds(estimate_s / 3) + " to " + human_seconds(estimate_s * 3) + ")";
    std::fprintf(stderr, "skewframe: %s: %ld %s, %ld vertices; optimizing, estimated %s\n", a.input.c_str(), facets, kind,
                 vertices, guess.c_str());
  }
  for (const std::string& m : size_warnings(dim, facets)) w.add(m);
}

void add_trace(nlohmann::json& report, const FieldArgs& a, const Warnings& w) {
  report["version"] = version();
  report["command"] = invocation();
  report["started_at"] = started_at_utc();
  report["warnings"] = w.list();
  report["interrupted"] = stop_requested();
  if (!a.history) {
    report.erase("iterations");
    if (report.contains("continuation")) report["continuation"].erase("iterations");
  }
}

void add_field_options(CLI::App* cmd, FieldArgs& a, OptionSet set) {
  const bool quad = set == OptionSet::Quad;
  const bool hex = set == OptionSet::Hex;
  if (set != OptionSet::Batch) {
    cmd->add_option("input", a.input, quad ? "Triangle mesh, planar or a curved surface (.msh .mesh .obj .off .vtk .stl), or a model gmsh meshes (.geo; .step .stp .brep .iges; with volumes: --surface)"
                                      : hex ? "Tet mesh (.msh .mesh .vtk) or a solid model gmsh meshes (.geo; .step .stp .brep .iges)"
                                           : "Triangle or tet mesh (.msh .mesh .obj .off .vtk) or a model gmsh meshes (.geo; .step .stp .brep .iges)")->required();
    cmd->add_option("-o,--output", a.output, "Output folder, replaced whole by the results (a non-empty folder without report.json needs --force)")->capture_default_str();
    cmd->add_flag("--force", a.force, "Replace the output folder even when it does not look like a skewframe result (no report.json)");
  }
  if (!quad && !hex) cmd->add_option("--dim", a.dim, "Dimension 2 or 3 (default: 3 when the mesh or model has volumes, else 2)");
  if (!quad && !hex) {
    cmd->add_flag("--surface", a.surface,
                  "The 2D field on the boundary surface of a model (.geo, STEP, ...: gmsh meshes its surfaces, the CAD curves are feature curves), or on the triangles of a mesh with tets");
  } else if (quad) {
    cmd->add_flag("--surface", a.surface,
                  "Quad-mesh the boundary surface of a model (.geo, STEP, ...: gmsh meshes its surfaces, the CAD curves are feature curves), or the triangles of a volume mesh");
  }
  cmd->add_option("--size", a.size, "Target edge length when meshing a model: a length, or P% of the bounding box diagonal (default: the .geo file's own sizes; for STEP/BREP/IGES 2.5% of the diagonal, refined to two edges on the shortest curve, within 5000 to 60000 elements)");
  cmd->add_option("--lambda", a.lambda, quad ? "Band-2 weight: 1 is the geometric L2 distance, lower allows more skew (default 1.5)"
                                             : "Band-2 weight: 1 is the geometric L2 distance, lower allows more skew (default 1.5 in 2D, 1 in 3D; the paper's 3D convention is 20.25 x this)");
  if (!quad) cmd->add_option("--continuation", a.continuation, "3D: first run the MBO at this fraction of lambda, then at lambda (0: off)")->capture_default_str();
  if (!quad) cmd->add_option("--continuation-check", a.continuation_check, "3D: after 0.3 x this many and after this many continuation iterations, stop the continuation when its field has more faults (degenerate frames, 'other' singular edges) than the initial field, which then would not be kept (0: never)")->capture_default_str();
  if (!quad) cmd->add_option("--continuation-tolerance", a.continuation_tolerance, "3D: window tolerance of the continuation stage (its field is only the final stage's start)")->capture_default_str();
  cmd->add_option("--tau", a.tau, quad ? "MBO proximal weight, diffusion step 1/tau (default 0.5)" : "MBO proximal weight, diffusion step 1/tau (default 0.5 in 2D, 1 in 3D)");
  cmd->add_option("--boundary-weight", a.b, quad ? "Weight b of the unit-norm term on boundary facets (default 10)" : "Weight b of the unit-norm term on boundary facets (default 10 in 2D, 100 in 3D)");
  if (!hex) cmd->add_option("--c4", a.c4, quad ? "c4 coefficient form: equivariant | paper (Eq. 5)" : "2D: c4 coefficient form: equivariant | paper (Eq. 5)")->capture_default_str();
  if (!hex) cmd->add_option("--energy", a.energy, quad ? "Coefficients: ours | polyvector (Eqs. 7-8)" : "2D: coefficients: ours | polyvector (Eqs. 7-8)")->capture_default_str();
  cmd->add_option("--weights", a.weights, "Pair weights: uniform (Eq. 2) | geometric (edge length / centroid distance)")->capture_default_str();
  cmd->add_option("--init", a.init, quad ? "Initial field: polyvector (default: the smoothest PolyVector field holding the boundary tangents) | smooth (the smoothest orthogonal cross field) | random-orthogonal | random"
                                         : "Initial field: polyvector (default: the smoothest PolyVector field holding the boundary directions; in 3D kept only where its energy is clearly below the smooth start's, see report.json start) | smooth (the smoothest orthogonal cross field, Ray et al. 2016 in 3D; the start of --solver paper in 3D) | random-orthogonal | random");
  cmd->add_option("--seed", a.seed, "Seed of the random initial fields")->capture_default_str();
  cmd->add_option("--feature-angle", a.opt.constraints.feature_angle_deg, "Boundary turning angle (deg) from which a vertex is a sharp corner")->capture_default_str();
  cmd->add_option("--constraints", a.constraints, quad ? "User constraints file: lines 'facet_id angle_deg [angle_deg]'"
                                                       : "User constraints file: lines 'facet_id angle_deg [angle_deg]' (3D: 'facet_id x y z [x y z [x y z]]')");
  cmd->add_option("--max-iterations", a.opt.mbo.max_iterations, "MBO iteration cap")->capture_default_str();
  cmd->add_option("--tolerance", a.opt.mbo.tolerance, "Stop when the mean relative energy decrease over the window falls below this")->capture_default_str();
  cmd->add_option("--window", a.opt.mbo.window, "Iterations the stop rule averages over")->capture_default_str();
  cmd->add_option("--explore-iterations", a.opt.mbo.explore_iterations, "Cap of the explore phase (plain MBO steps, may raise the energy); 0: descend only")->capture_default_str();
  cmd->add_option("--settle-tolerance", a.opt.mbo.settle_tolerance, "Window tolerance of the monotone MBO steps between the explore phase and the Riemannian L-BFGS of the manifold solver (1: none)")->capture_default_str();
  cmd->add_option("--momentum", a.opt.mbo.momentum, "Manifold solver: each settle step starts from the last one extrapolated by this factor, X + m (X - X_prev); a step that raises the energy is retried from X (0: off)")->capture_default_str();
  cmd->add_option("--solver", a.solver, quad ? "Optimizer (default: manifold): manifold (MBO explore steps, then a Riemannian L-BFGS to a stationary point) | gauss-newton, lbfgs (the former two-phase MBO with Gauss-Newton or truncated L-BFGS diffusion steps) | paper (the paper's scheme as printed: Eq. 5 c4, plain MBO, L-BFGS to convergence in every step; the reference)"
                                             : "Optimizer (default: manifold in 2D, gauss-newton in 3D): manifold (MBO explore steps, then a Riemannian L-BFGS to a stationary point) | gauss-newton, lbfgs (the former two-phase MBO with Gauss-Newton or truncated L-BFGS diffusion steps) | paper (the paper's scheme as printed: Eq. 5 c4, plain MBO, L-BFGS to convergence in every step, no continuation; the reference)")->capture_default_str();
  cmd->add_option("--descent", a.descent, std::string("Descent of the manifold solver after its MBO steps (default: ") + (quad ? "gauss-newton" : "gauss-newton in 2D, lbfgs in 3D") + "): gauss-newton (Levenberg-Marquardt steps on the direction angles, one sparse factorization reused as the preconditioner) | lbfgs (Riemannian L-BFGS)");
  cmd->add_option("--threads", a.threads, "Threads for the solver (0: all cores); results do not depend on it")->capture_default_str();
  cmd->add_option("--inner-iterations", a.opt.mbo.inner_max_iterations, "L-BFGS iterations per diffusion step (--solver lbfgs)")->capture_default_str();
  cmd->add_option("--png-size", a.png_px, quad ? "Long side of quad.png in pixels" : hex ? "Long side of hex.png and field.png in pixels" : "Long side of field.png in pixels")->capture_default_str();
  cmd->add_flag("--vtu-ascii", a.vtu_ascii, "Write the VTK files (.vtu, .vtp) as text instead of zlib-compressed binary");
  cmd->add_flag("--history", a.history, "Keep the per-iteration history (iterations arrays) in report.json");
  if (set != OptionSet::Batch)
    cmd->add_flag("--save-on-interrupt", a.save_on_interrupt, "On Ctrl-C (SIGINT) or SIGTERM while optimizing, stop and write the best field so far, marked \"interrupted\": true in report.json (exit code still 130 / 143); a second interrupt aborts");
  cmd->add_flag("-q,--quiet", a.quiet, "Nothing on stderr but errors: no progress lines, no warnings (they stay in report.json)");
}

void apply_common_field_options(FieldArgs& a) {
  auto& o = a.opt;
  o.weights = parse_choice<PairWeighting>(a.weights, {{"uniform", PairWeighting::Uniform}, {"geometric", PairWeighting::Geometric}}, "--weights");
  if (!a.init.empty()) o.init.kind = parse_choice<InitKind>(a.init, {{"polyvector", InitKind::PolyVector}, {"smooth", InitKind::Smooth}, {"random-orthogonal", InitKind::RandomOrthogonal}, {"random", InitKind::Random}}, "--init");
  o.init.seed = a.seed;
  o.constraints_file = a.constraints;
  if (!a.solver.empty()) o.mbo.solver = parse_choice<MboSolver>(a.solver, {{"manifold", MboSolver::Manifold}, {"gauss-newton", MboSolver::GaussNewton}, {"lbfgs", MboSolver::Lbfgs}, {"paper", MboSolver::Paper}}, "--solver");
  if (!a.descent.empty()) o.mbo.descend.method = parse_choice<DescendMethod>(a.descent, {{"gauss-newton", DescendMethod::GaussNewton}, {"lbfgs", DescendMethod::Lbfgs}}, "--descent");
  if (a.threads < 0) throw UsageError("--threads must be >= 0");
  o.mbo.threads = a.threads;
  if (o.mbo.max_iterations < 0) throw UsageError("--max-iterations must be >= 0");
  if (!(o.mbo.tolerance >= 0)) throw UsageError("--tolerance must be >= 0");
  if (o.mbo.window < 1) throw UsageError("--window must be >= 1");
  if (o.mbo.explore_iterations < 0) throw UsageError("--explore-iterations must be >= 0");
  if (!(o.mbo.settle_tolerance >= 0)) throw UsageError("--settle-tolerance must be >= 0");
  if (!(o.mbo.momentum >= 0 && o.mbo.momentum <= 10)) throw UsageError("--momentum must be in [0, 10]");
  if (o.mbo.inner_max_iterations < 1) throw UsageError("--inner-iterations must be >= 1");
}

FieldOptions2D field_options_2d(FieldArgs& a) {
  FieldOptions2D o = a.opt;
  o.fourier.c4 = parse_choice<C4Form>(a.c4, {{"paper", C4Form::Paper}, {"equivariant", C4Form::Equivariant}}, "--c4 form");
  o.fourier.kind = parse_choice<Coefficients2D>(a.energy, {{"ours", Coefficients2D::Ours}, {"polyvector", Coefficients2D::PolyVector}}, "--energy");
  if (a.lambda) o.lambda = *a.lambda;
  if (a.tau) o.mbo.tau = *a.tau;
  if (a.b) o.mbo.b = *a.b;
  return o;
}

int run_field(FieldArgs a) {
  if (!(a.continuation >= 0 && a.continuation < 1)) throw UsageError("--continuation must be in [0, 1)");
  if (a.continuation_check < 0) throw UsageError("--continuation-check must be >= 0");
  if (!(a.continuation_tolerance >= 0)) throw UsageError("--continuation-tolerance must be >= 0");
  try {
    return run_field_impl(a);
  } catch (const NumericalError& e) {
    throw NumericalError(a.input + ": " + e.what());  // name the input like every other error
  }
}

int report_exception(std::exception_ptr e) {
  park_if_aborting();  // an interrupt is ending the run: its exit code, not this error's
  try {
    std::rethrow_exception(e);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "skewframe: %s\n", e.what());
    return kExitUsage;
  } catch (const InputError& e) {
    std::fprintf(stderr, "skewframe: %s\n", e.what());
    return kExitInput;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "skewframe: %s\n", e.what());
    return kExitInput;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "skewframe: numerical failure: %s\n", e.what());
    return kExitNumerical;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skewframe: internal error: %s\n", e.what());
    return 1;
  }
}

}  // namespace skewframe::cli
