// The `skewframe quad` command (see quad_command.h).
#include "cli/quad_command.h"
#include "cli/cli_support.h"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <omp.h>
#include <unistd.h>

#include "skewframe/analysis/singularities_2d.h"
#include "skewframe/analysis/run_warnings.h"
#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/quad_outputs_2d.h"
#include "skewframe/io/read_field_txt_2d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/io/report_json.h"
#include "skewframe/io/report_quad_json.h"
#include "skewframe/io/write_mesh_msh.h"
#include "skewframe/meshing/quad_pipeline_2d.h"

namespace fs = std::filesystem;

namespace skewframe::cli {

namespace {

// The field options of `skewframe field`, with the range checks of the 2D weights.
FieldOptions2D field_options(FieldArgs& a) {
  apply_common_field_options(a);
  FieldOptions2D o = field_options_2d(a);
  if (!(o.lambda >= 0)) throw UsageError("--lambda must be >= 0");
  if (!(o.mbo.tau > 0)) throw UsageError("--tau must be > 0");
  if (!(o.mbo.b >= 0)) throw UsageError("--boundary-weight must be >= 0");
  return o;
}

}  // namespace

void add_quad_options(CLI::App* cmd, QuadArgs& a) {
  add_field_options(cmd, a.field, OptionSet::Quad);
  cmd->add_option("--edge-length", a.edge_length, "Target quad edge length (default: 3 x the mean edge length of the triangle mesh)");
  cmd->add_option("--field", a.field_file, "field.txt of a previous `skewframe field` run; INPUT must then be that run's mesh.msh");
}

int run_quad(QuadArgs q) {
  const auto t_start = std::chrono::steady_clock::now();
  FieldArgs& a = q.field;
  if (!std::isfinite(q.edge_length) || q.edge_length < 0) throw UsageError("--edge-length must be a positive length");
  if (a.png_px < 200 || a.png_px > 20000) throw UsageError("--png-size must be in [200, 20000]");
  FieldOptions2D o = field_options(a);
  check_weights(a);
  ReadOptions ro;
  parse_size(a.size, ro);
  ro.dim = 2;
  ro.min_elements = q.field_file.empty() ? kMeshingMinElements : 0;  // --field: the mesh its field.txt belongs to
  StagedOutput out(a.output, ".skewframe-quad-partial-", a.force, {a.input, a.constraints, q.field_file});
  // A signal while optimizing: the quad mesh of the best field so far, marked interrupted.
  set_save_on_interrupt(a.save_on_interrupt);
  announce_read(a.input, a.quiet);
  RawMesh raw = read_mesh(a.input, ro);
  const char* volume = "quad meshes triangle surfaces, and this is a volume: --surface quad-meshes its boundary surface; "
                       "for a volume use `skewframe field` (its 3D frame field)";
  if (has_volume(raw) && !a.surface)
    throw InputError(a.input + ": the mesh has " + volume_kind(raw) + ": " + volume);
  raw.tets.clear();
  TriMesh2D mesh = build_tri_mesh(raw);
  if (mesh.is_surface() && !a.surface) {
    // A model with volumes meshes to its closed boundary surface: without --surface it
    // is taken for what it is, a volume.
    std::string ext = fs::path(a.input).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool model = ext == ".geo" || ext == ".step" || ext == ".stp" || ext == ".brep" || ext == ".iges" || ext == ".igs";
    if (model && build_tri_topology(mesh).boundary_edges.empty())
      throw InputError(a.input + ": its triangles form a closed surface (the boundary of a solid?): " + volume);
  }
  const double mesh_size = raw.mesh_size;
  const std::string mesh_size_rule = raw.mesh_size_rule;
  const std::vector<std::string> read_warnings = input_warnings(a.input, raw, 2);
  raw = RawMesh();
  const double t_read = seconds_since(t_start);
  Warnings w(a.quiet);
  for (const std::string& m : read_warnings) w.add(m);
  auto progress = install_progress(o.mbo, a, 2, mesh.num_facets(), false);
  if (q.field_file.empty()) {
    announce_size(a, 2, mesh.num_facets(), mesh.num_vertices(), progress->estimate_s(), w);
  } else if (!a.quiet) {
    std::fprintf(stderr, "skewframe: %s: %d triangles, %d vertices\n", a.input.c_str(), mesh.num_facets(), mesh.num_vertices());
  }

  FieldResult2D R;
  nlohmann::json report;
  if (!q.field_file.empty()) {
    R.mesh = std::move(mesh);
    R.topo = build_tri_topology(R.mesh);
    R.constraints = boundary_constraints_2d(R.mesh, R.topo, o.constraints);
    R.field = read_field_txt_2d(q.field_file, R.mesh);
    R.singularities = singularities_2d(R.mesh, R.topo, R.field);
    report = {{"dim", 2}, {"facets", R.mesh.num_facets()}, {"vertices", R.mesh.num_vertices()},
              {"field_file", q.field_file}, {"parameters", {{"input", a.input}, {"feature_angle_deg", o.constraints.feature_angle_deg}}},
              {"singularity_summary", {{"count", R.singularities.size()}}}};
  } else {
    R = compute_field_2d(std::move(mesh), o);
    progress->finish();
    field_warnings_2d(R, a, w);
  }
  R.timings_s["read"] = t_read;
  progress->step("quad extraction");

  QuadOptions2D qo;
  qo.edge_length = q.edge_length;
  qo.feature_edges = R.constraints.feature_edges;
  const QuadResult2D Q = quad_mesh_or_fail(a.input, R.mesh, R.topo, R.field, R.constraints.corner_vertices, qo,
                                          kMeshingMinElements, "--edge-length", "--size");
  const auto& qq = Q.quality;
  for (const std::string& m : quad_mesh_warnings(Q, R.mesh.total_area(), static_cast<int>(R.singularities.size())))
    w.add(m);
  if (!a.quiet) std::fprintf(stderr, "skewframe: writing the results ...\n");
  const auto t_write = std::chrono::steady_clock::now();
  const QuadMesh2D& M = Q.extraction.mesh;
  write_quad_obj(out.path("quad.obj"), M);
  write_quad_msh(out.path("quad.msh"), M);
  write_quad_vtu(out.path("quad.vtu"), M, a.vtu_ascii ? VtkEncoding::Ascii : VtkEncoding::Binary);
  char title[200];
  std::snprintf(title, sizeof title, "%d quads, H %.3g, scaled Jacobian min %.2f mean %.2f, %d irregular interior vertices",
                qq.quads, Q.edge_length, qq.sj_min, qq.sj_mean, qq.irregular_interior);
  render_quads_png_2d(out.path("quad.png"), R.mesh, R.topo, R.constraints.corner_vertices, {{&M, title}}, a.png_px);
  if (q.field_file.empty()) {
    FieldView2D view{R.mesh, R.topo, R.field, R.constraints, R.singularities, R.energy_density};
    write_field_txt_2d(out.path("field.txt"), view);
    write_mesh_msh_2d(out.path("mesh.msh"), R.mesh);
  }
  R.timings_s["write"] = seconds_since(t_write);
  R.timings_s["total"] = seconds_since(t_start);
  if (q.field_file.empty()) {
    // The field command's parameters (every setting in effect), as hex writes them.
    nlohmann::json p = field_parameters_json(a, 2, o.lambda, o.mbo, o.constraints.feature_angle_deg);
    add_mesh_size(p, mesh_size, mesh_size_rule);
    report = report_2d(R, p);
  } else {
    report["timings_s"] = R.timings_s;
  }
  report["parameters"]["edge_length"] = q.edge_length > 0 ? nlohmann::json(q.edge_length) : nlohmann::json(nullptr);
  report["quad"] = quad_report_json(Q, R.mesh.total_area());
  report["quad"]["surface"] = R.mesh.is_surface();
  add_trace(report, a, w);
  {
    std::ofstream js = open_output_file(out.path("report.json"));
    js << report.dump(2) << "\n";
    close_output_file(js, out.path("report.json"));
  }
  out.commit();
  if (!a.quiet) {
    std::fprintf(stderr, "skewframe: %d quads, %d vertices, H %.4g (mean edge %.4g), scaled Jacobian min %.3f mean %.3f, irregular vertices: %d interior, %d boundary, %.2f s\n",
                 qq.quads, qq.vertices, Q.edge_length, Q.mean_edge_length, qq.sj_min, qq.sj_mean, qq.irregular_interior,
                 qq.irregular_boundary, seconds_since(t_start));
    std::fprintf(stderr, "skewframe: results in %s/ (report.json, quad.png, quad.obj, quad.msh, quad.vtu%s)%s\n", a.output.c_str(),
                 q.field_file.empty() ? ", field.txt, mesh.msh" : "", stop_requested() ? ", marked interrupted" : "");
  }
  return stop_requested() ? interrupt_exit_code() : kExitOk;
}

}  // namespace skewframe::cli
