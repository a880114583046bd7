// The files of a field run (see field_files.h).
#include "skewframe/io/field_files.h"

#include <exception>
#include <filesystem>
#include <functional>

#include <omp.h>

#include "skewframe/io/field_outputs_2d.h"
#include "skewframe/io/field_outputs_3d.h"
#include "skewframe/io/gmsh_field_writer.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/write_mesh_msh.h"

namespace skewframe {

namespace {

std::string in(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

// XML attribute text: the characters XML reserves escaped.
std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Runs the writers on up to `threads` threads (0: the OpenMP default), each task on
// one thread, and rethrows the error of the first failed task in task order, so the
// error reported does not depend on the schedule. The files do not depend on it either:
// every task writes files of its own. gmsh is not thread-safe: its writers share one task.
void run_writers(const std::vector<std::function<void()>>& tasks, int threads) {
  std::vector<std::exception_ptr> errors(tasks.size());
  const int n = static_cast<int>(tasks.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (int k = 0; k < n; ++k) {
    try {
      tasks[k]();
    } catch (...) {
      errors[k] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace

void write_pvd(const std::string& path, const std::vector<std::pair<std::string, std::string>>& datasets) {
  std::ofstream out = open_output_file(path);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  int part = 0;
  for (const auto& [name, file] : datasets)
    out << "    <DataSet timestep=\"0\" part=\"" << part++ << "\" name=\"" << xml_escaped(name) << "\" file=\""
        << xml_escaped(file) << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
  close_output_file(out, path);
}

std::vector<std::string> write_field_files_2d(const std::string& dir, const FieldResult2D& R,
                                              const FieldFileOptions& opt) {
  const FieldView2D view{R.mesh, R.topo, R.field, R.constraints, R.singularities, R.energy_density};
  // Largest first (the PNG, the frames), so that two threads finish together.
  run_writers({[&] {
                 RenderOptions2D ropt;
                 ropt.long_side_px = opt.png_px;
                 render_field_png_2d(in(dir, "field.png"), view, ropt);
               },
               [&] { write_frames_vtp_2d(in(dir, "frames.vtp"), view, opt.vtk); },
               [&] {  // gmsh's writers, one after the other
                 write_mesh_msh_2d(in(dir, "mesh.msh"), R.mesh);
                 write_field_msh_2d(in(dir, "field.msh"), view);
               },
               [&] { write_frames_pos_2d(in(dir, "frames.pos"), view); },
               [&] { write_field_txt_2d(in(dir, "field.txt"), view); },
               [&] { write_field_vtu_2d(in(dir, "field.vtu"), view, opt.vtk); },
               [&] {
                 write_singularities_vtu_2d(in(dir, "singularities.vtu"), view, opt.vtk);
                 write_features_vtu_2d(in(dir, "features.vtu"), view, opt.vtk);
                 write_pvd(in(dir, "result.pvd"), {{"field", "field.vtu"}, {"frames", "frames.vtp"},
                                                   {"singularities", "singularities.vtu"}, {"features", "features.vtu"}});
                 detail::write_frames_opt(in(dir, "field.msh.opt"), /*msh_views=*/3, /*vector_views=*/2,
                                          /*directions=*/2, "frames.pos");
               }},
              R.threads);
  return {"field.vtu", "frames.vtp", "singularities.vtu", "features.vtu", "result.pvd", "mesh.msh",
          "field.msh", "field.msh.opt", "frames.pos", "field.txt", "field.png"};
}

std::vector<std::string> write_field_files_3d(const std::string& dir, const FieldResult3D& R,
                                              const FieldFileOptions& opt) {
  const FieldView3D view{R.mesh, R.topo, R.field, R.constraints, R.singular, R.energy_density};
  run_writers({[&] {
                 RenderOptions3D ropt;
                 ropt.long_side_px = opt.png_px;
                 render_field_png_3d(in(dir, "field.png"), view, ropt);
               },
               [&] { write_frames_vtp_3d(in(dir, "frames.vtp"), view, opt.vtk); },
               [&] {  // gmsh's writers, one after the other
                 write_mesh_msh_3d(in(dir, "mesh.msh"), R.mesh);
                 write_field_msh_3d(in(dir, "field.msh"), view);
               },
               [&] { write_frames_pos_3d(in(dir, "frames.pos"), view); },
               [&] { write_field_txt_3d(in(dir, "field.txt"), view); },
               [&] { write_field_vtu_3d(in(dir, "field.vtu"), view, opt.vtk); },
               [&] {
                 write_singular_edges_vtu_3d(in(dir, "singular_edges.vtu"), view, opt.vtk);
                 write_features_vtu_3d(in(dir, "features.vtu"), view, opt.vtk);
                 write_pvd(in(dir, "result.pvd"), {{"field", "field.vtu"}, {"frames", "frames.vtp"},
                                                   {"singular_edges", "singular_edges.vtu"}, {"features", "features.vtu"}});
                 detail::write_frames_opt(in(dir, "field.msh.opt"), /*msh_views=*/4, /*vector_views=*/3,
                                          /*directions=*/3, "frames.pos");
               }},
              R.threads);
  return {"field.vtu", "frames.vtp", "singular_edges.vtu", "features.vtu", "result.pvd", "mesh.msh",
          "field.msh", "field.msh.opt", "frames.pos", "field.txt", "field.png"};
}

}  // namespace skewframe
