// The `skewframe hex` command (see hex_command.h).
#include "cli/hex_command.h"
#include "cli/cli_support.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "skewframe/analysis/run_warnings.h"
#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/hex_outputs_3d.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/read_field_txt_3d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/io/report_hex_json.h"
#include "skewframe/io/report_json.h"
#include "skewframe/io/write_mesh_msh.h"
#include "skewframe/meshing/hex_pipeline_3d.h"

namespace skewframe::cli {

void add_hex_options(CLI::App* cmd, HexArgs& a) {
  add_field_options(cmd, a.field, OptionSet::Hex);
  cmd->add_option("--edge-length", a.edge_length, "Target hex edge length H, the distance between hex layers (default: 3 x the mean edge length of the tet mesh)");
  cmd->add_option("--field", a.field_file, "field.txt of a previous `skewframe field` (3D) or `skewframe hex` run; INPUT must then be that run's mesh.msh");
}

int run_hex(HexArgs h) {
  const auto t_start = std::chrono::steady_clock::now();
  FieldArgs& a = h.field;
  if (!std::isfinite(h.edge_length) || h.edge_length < 0) throw UsageError("--edge-length must be a positive length");
  if (a.png_px < 200 || a.png_px > 20000) throw UsageError("--png-size must be in [200, 20000]");
  if (!(a.continuation >= 0 && a.continuation < 1)) throw UsageError("--continuation must be in [0, 1)");
  apply_common_field_options(a);
  check_weights(a);
  FieldOptions3D o = field_options_3d(a);
  // A hex mesh needs valid frames: the repair descent's field is kept whenever it has
  // fewer degenerate frames, whatever its energy (`skewframe field` keeps it only within
  // 5% of the MBO result's, MboOptions::repair_energy_slack).
  o.mbo.repair_energy_slack = std::numeric_limits<double>::infinity();
  ReadOptions ro;
  parse_size(a.size, ro);
  ro.dim = 3;
  ro.min_elements = h.field_file.empty() ? kMeshingMinElements : 0;  // --field: the mesh its field.txt belongs to
  StagedOutput out(a.output, ".skewframe-hex-partial-", a.force, {a.input, a.constraints, h.field_file});
  set_save_on_interrupt(a.save_on_interrupt);
  announce_read(a.input, a.quiet);
  RawMesh raw = read_mesh(a.input, ro);
  if (!has_volume(raw)) throw InputError(a.input + ": the mesh has no tetrahedra: hex meshes solids (a tet mesh or a model with volumes)");
  TetMesh mesh = build_tet_mesh(raw);
  const double mesh_size = raw.mesh_size;
  const std::string mesh_size_rule = raw.mesh_size_rule;
  const std::vector<std::string> read_warnings = input_warnings(a.input, raw, 3);
  raw = RawMesh();
  const double t_read = seconds_since(t_start);
  Warnings w(a.quiet);
  for (const std::string& m : read_warnings) w.add(m);
  if (mesh.reoriented > 0) w.add(std::to_string(mesh.reoriented) + " inverted tetrahedra were reoriented");

  FieldResult3D R;
  nlohmann::json report;
  const auto t_field = std::chrono::steady_clock::now();
  if (!h.field_file.empty()) {
    if (!a.quiet) std::fprintf(stderr, "skewframe: %s: %d tetrahedra, %d vertices\n", a.input.c_str(), mesh.num_facets(), mesh.num_vertices());
    R.mesh = std::move(mesh);
    R.topo = build_tet_topology(R.mesh);
    R.field = read_field_txt_3d(h.field_file, R.mesh);
    report = {{"dim", 3}, {"facets", R.mesh.num_facets()}, {"vertices", R.mesh.num_vertices()},
              {"field_file", h.field_file}, {"parameters", {{"input", a.input}}}};
  } else {
    const bool continuation = o.continuation > 0 && o.lambda > 0 && o.mbo.solver != MboSolver::Paper;
    auto progress = install_progress(o.mbo, a, 3, mesh.num_facets(), continuation);
    announce_size(a, 3, mesh.num_facets(), mesh.num_vertices(), progress->estimate_s(), w);
    R = compute_field_3d(std::move(mesh), o);
    progress->finish();
    for (const std::string& m : result_warnings_3d(R, a.input, o.mbo.solver, o.mbo.max_iterations)) w.add(m);
  }
  const double field_s = seconds_since(t_field);
  R.timings_s["read"] = t_read;
  if (!a.quiet) std::fprintf(stderr, "skewframe: hex parametrization and extraction ...\n");

  HexOptions3D ho;
  ho.edge_length = h.edge_length;
  // One line per size tried: a large part takes minutes per size.
  if (!a.quiet) {
    ho.on_attempt = [](int k, int n, const HexResult3D& r, double s) {
      if (r.valid)
        std::fprintf(stderr, "skewframe: hex: size %d of at most %d: valid at H %.4g, %d hexes, %.1f s\n", k, n,
                     r.edge_length, r.quality.hexes, s);
      else if (r.failure.find(" at H ") != std::string::npos)  // the reason names the size
        std::fprintf(stderr, "skewframe: hex: size %d of at most %d: %s, %.1f s\n", k, n, r.failure.c_str(), s);
      else
        std::fprintf(stderr, "skewframe: hex: size %d of at most %d: H %.4g: %s, %.1f s\n", k, n, r.edge_length,
                     r.failure.c_str(), s);
    };
  }
  HexResult3D X;
  try {
    X = hex_mesh_3d(R.mesh, R.topo, R.field, ho);
  } catch (const NumericalError& e) {
    throw NumericalError(a.input + ": no valid hex mesh: " + e.what());
  }
  X.timings_s["read"] = t_read;
  X.timings_s["field"] = field_s;
  if (!X.valid) {
    const std::string tried =
        X.folds_from_field ? " (" + std::to_string(X.attempts) + " sizes tried, the last two folding more than 20 tets each: "
                                 "folds that come from the field, which no other size undoes)"
        : X.attempts > 1   ? " (" + std::to_string(X.attempts) + " sizes from 0.85 H to 1.15 H tried)"
                           : "";
    throw NumericalError(a.input + ": no valid hex mesh: " + X.failure + tried);
  }
  if (X.attempts > 1) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "the hex mesh at edge length %.4g was not valid; edge length %.4g was used (%d sizes tried)",
                  X.requested_edge_length, X.edge_length, X.attempts);
    w.add(msg);
  }

  if (!a.quiet) std::fprintf(stderr, "skewframe: writing the results ...\n");
  const auto t_write = std::chrono::steady_clock::now();
  const HexMesh& M = X.extraction.mesh;
  const HexQuality3D& q = X.quality;
  write_hex_medit(out.path("hex.mesh"), M);
  write_hex_msh(out.path("hex.msh"), M);
  write_hex_vtu(out.path("hex.vtu"), M, a.vtu_ascii ? VtkEncoding::Ascii : VtkEncoding::Binary);
  char title[200];
  std::snprintf(title, sizeof title, "%d hexes, H %.3g, scaled Jacobian min %.2f mean %.2f, %d irregular interior edges",
                q.hexes, X.edge_length, q.sj_min, q.sj_mean, q.irregular_interior_edges());
  render_hexes_png(out.path("hex.png"), {{&M, title}}, a.png_px);
  if (h.field_file.empty()) {
    const FieldView3D view{R.mesh, R.topo, R.field, R.constraints, R.singular, R.energy_density};
    write_field_txt_3d(out.path("field.txt"), view);
    write_mesh_msh_3d(out.path("mesh.msh"), R.mesh);
  }
  X.timings_s["write"] = seconds_since(t_write);
  X.timings_s["total"] = seconds_since(t_start);
  R.timings_s["write"] = X.timings_s["write"];
  R.timings_s["total"] = X.timings_s["total"];
  if (h.field_file.empty()) {
    nlohmann::json p = field_parameters_json(a, 3, o.lambda, o.mbo, o.constraints.feature_angle_deg);
    add_mesh_size(p, mesh_size, mesh_size_rule);
    report = report_3d(R, p);
  } else {
    report["timings_s"] = R.timings_s;
  }
  report["parameters"]["edge_length"] = h.edge_length > 0 ? nlohmann::json(h.edge_length) : nlohmann::json(nullptr);
  report["hex"] = hex_report_json(X);
  add_trace(report, a, w);
  {
    std::ofstream js = open_output_file(out.path("report.json"));
    js << report.dump(2) << "\n";
    close_output_file(js, out.path("report.json"));
  }
  out.commit();
  if (!a.quiet) {
    std::fprintf(stderr, "skewframe: %d hexes, %d vertices, H %.4g (mean edge %.4g), scaled Jacobian min %.3f mean %.3f, %d irregular interior edges, volume error %.3g%%, %.2f s\n",
                 q.hexes, q.vertices, X.edge_length, X.mean_edge_length, q.sj_min, q.sj_mean, q.irregular_interior_edges(),
                 100 * q.volume_error, seconds_since(t_start));
    std::fprintf(stderr, "skewframe: results in %s/ (report.json, hex.png, hex.mesh, hex.msh, hex.vtu%s)%s\n", a.output.c_str(),
                 h.field_file.empty() ? ", field.txt, mesh.msh" : "", stop_requested() ? ", marked interrupted" : "");
  }
  return stop_requested() ? interrupt_exit_code() : kExitOk;
}

}  // namespace skewframe::cli
