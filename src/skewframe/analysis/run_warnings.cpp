// Warnings of a field run (see run_warnings.h).
#include "skewframe/analysis/run_warnings.h"

#include "skewframe/io/read_mesh.h"

#include <cstdarg>
#include <cstdio>

namespace skewframe {

namespace {

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[600];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

// The stop reasons that deserve a warning (for the solver that stopped).
void stop_warnings(const std::string& reason, MboSolver solver, int max_iterations, std::vector<std::string>& w) {
  if (reason.find("iteration cap") != std::string::npos)
    w.push_back(fmt("the optimizer stopped at the iteration cap (--max-iterations %d) before its stop test held: the field may not be a minimum; raise --max-iterations", max_iterations));
  // "stalled" is the stop rule of the two-phase and paper solvers; for the manifold
  // solver it means a plateau before the stationarity test held.
  if (solver == MboSolver::Manifold && reason.find("stalled") != std::string::npos)
    w.push_back("the optimizer stopped on a plateau (stalled: the energy stopped decreasing before the projected gradient test held): the field may not be a minimum");
  for (const char* r : {"no descent", "line search failed"})
    if (reason.find(r) != std::string::npos) w.push_back(std::string("the optimizer stopped early (") + r + "): the field may not be a minimum");
  if (reason.find("interrupted") != std::string::npos)
    w.push_back("interrupted: the field is the best one found before the interrupt, not a converged result");
}

// One warning per reason when boundary constraints could not all be held.
void dropped_warnings(const DroppedConstraints& d, const std::string& input, const char* facet, std::vector<std::string>& w) {
  for (const auto& [reason, n] : d.by_reason) {
    w.push_back(input + ": " + std::to_string(n) + " boundary direction" + (n == 1 ? "" : "s") + " not held (" + reason +
                "; first at " + facet + " " + std::to_string(d.first_facet) + ")");
  }
}

}  // namespace

std::vector<std::string> size_warnings(int dim, long facets) {
  const char* kind = dim == 3 ? "tetrahedra" : "triangles";
  std::vector<std::string> w;
  if (facets < kMeshingMinElements)
    w.push_back(fmt("only %ld %s: too coarse to resolve a smooth field and its singularities; mesh it finer (--size for .geo and CAD input)", facets, kind));
  if (facets > 200000)
    w.push_back(fmt("%ld %s, over 200,000: each iteration takes long and the run needs much memory; a coarser mesh (--size) is much faster", facets, kind));
  return w;
}

std::vector<std::string> input_warnings(const std::string& input, const RawMesh& raw, int dim) {
  std::vector<std::string> w;
  if (dim == 2 && raw.split_polygons > 0)
    w.push_back(fmt("%s: %zu faces with more than 3 corners (quads, polygons) were split into triangles: the field "
                    "and its per-facet outputs are on the triangles", input.c_str(), raw.split_polygons));
  if (raw.ignored_elements > 0)
    w.push_back(fmt("%s: %zu elements were not read (faces of fewer than 3 corners, triangles whose corners "
                    "coincide, or element kinds skewframe does not use)", input.c_str(), raw.ignored_elements));
  for (std::string& m : remesh_warnings(input, raw.mesh_size, raw.mesh_size_rule)) w.push_back(std::move(m));
  return w;
}

std::vector<std::string> remesh_warnings(const std::string& input, double mesh_size, const std::string& rule) {
  if (rule.rfind(kOwnSizesTooCoarse, 0) != 0) return {};
  return {fmt("%s: %s (size %.4g); --size sets it", input.c_str(), rule.c_str(), mesh_size)};
}

std::vector<std::string> result_warnings_2d(const FieldResult2D& R, const std::string& input, MboSolver solver,
                                            int max_iterations) {
  std::vector<std::string> w;
  if (R.stats.degenerate > 0)
    w.push_back(fmt("%d degenerate frames (two directions less than 10 deg apart): see angle_deg in field.vtu; a quad mesh cannot follow them there", R.stats.degenerate));
  stop_warnings(R.mbo.stop_reason, solver, max_iterations, w);
  int replaced = 0;
  for (int e : R.topo.boundary_edges) replaced += R.constraints.facets[R.topo.edge_tris[e][0]].source == ConstraintSource::User;
  if (replaced > 0)
    w.push_back(fmt("%d boundary edges lie on triangles with a user constraint (--constraints), which replaces the boundary tangent: the boundary alignment is dropped there", replaced));
  dropped_warnings(R.constraints.dropped, input, "triangle", w);
  return w;
}

std::vector<std::string> result_warnings_3d(const FieldResult3D& R, const std::string& input, MboSolver solver,
                                            int max_iterations) {
  std::vector<std::string> w;
  if (R.stats.degenerate > 0)
    w.push_back(fmt("%d degenerate frames (two directions less than 10 deg apart, or nearly flat): see min_angle_deg in field.vtu; they cannot guide a hex mesh there", R.stats.degenerate));
  if (R.singular.other > 0) {
    // By type, as report.json singular_edges.other_by_type (singular_edges_3d.h).
    std::string types;
    for (int t = static_cast<int>(OtherEdgeType::WholeTurn); t <= static_cast<int>(OtherEdgeType::Jump); ++t) {
      const int n = R.singular.other_by_type[t];
      if (n == 0) continue;
      types += (types.empty() ? "" : ", ") + std::to_string(n) + " " + other_edge_type_name(static_cast<OtherEdgeType>(t));
    }
    w.push_back(fmt("%d interior singular edges are neither valence 3 nor 5 (%s): see singular_edges.vtu; a hex mesh cannot follow the field there",
                    R.singular.other, types.c_str()));
  }
  stop_warnings(R.mbo.stop_reason, solver, max_iterations, w);
  int replaced = 0;
  for (int f : R.topo.boundary_faces) replaced += R.constraints.facets[R.topo.face_tets[f][0]].source == ConstraintSource::User;
  if (replaced > 0)
    w.push_back(fmt("%d boundary faces lie on tets with a user constraint (--constraints), which replaces the boundary normal: the boundary alignment is dropped there", replaced));
  dropped_warnings(R.constraints.dropped, input, "tet", w);
  return w;
}

}  // namespace skewframe
