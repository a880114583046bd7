// The 2D quad meshing pipeline (see quad_pipeline_2d.h).
#include "skewframe/meshing/quad_pipeline_2d.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "skewframe/core/errors.h"
#include "skewframe/meshing/smooth_quads.h"

namespace skewframe {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

double mean_edge_length_2d(const TriMesh2D& mesh, const TriTopology& topo) {
  double s = 0;
  for (const auto& e : topo.edges)
    s += mesh.is_surface() ? (mesh.points[e[0]] - mesh.points[e[1]]).norm() : (mesh.vertices[e[0]] - mesh.vertices[e[1]]).norm();
  return topo.edges.empty() ? 0 : s / topo.edges.size();
}

int map_cones(const QuadResult2D& r) {
  return static_cast<int>(r.map.singular_vertices.size() + r.map.boundary_singular_vertices.size());
}

int spurious_irregular_vertices(const QuadResult2D& r) {
  return std::abs(r.quality.irregular_interior + r.quality.irregular_boundary - map_cones(r));
}

bool quad_map_is_clean(const QuadResult2D& r) {
  return r.map.flipped_triangles == 0 && r.map.unrounded_variables == 0 && spurious_irregular_vertices(r) == 0;
}

namespace {

// Valid first (at a scaled Jacobian of 0); then a clean map (quad_map_is_clean); among
// valid meshes the fewest irregular vertices that are no cone; then the fewest folds, the
// fewest unrounded variables and the larger smallest scaled Jacobian.
auto quad_rank(const QuadResult2D& q) {
  const bool valid = quad_mesh_is_valid(q, 0);
  return std::make_tuple(valid, quad_map_is_clean(q), valid ? -spurious_irregular_vertices(q) : 0,
                         -q.map.flipped_triangles, -q.map.unrounded_variables, q.quality.sj_min);
}

QuadResult2D attempt(const TriMesh2D& mesh, const TriTopology& topo, const FrameField2D& field,
                     const std::vector<int>& corners, const QuadOptions2D& opt, double H) {
  QuadResult2D R;
  R.edge_length = H;
  auto t0 = std::chrono::steady_clock::now();
  GridMapOptions2D go;
  go.edge_length = H;
  go.corner_vertices = corners;
  go.feature_edges = opt.feature_edges;
  R.map = integer_grid_map_2d(mesh, topo, field, go);
  R.timings_s["parametrization"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  R.extraction = extract_quads_2d(mesh, topo, R.map, H);
  // Smoothing moves vertices in the plane, or on the surface (put back on its triangles).
  if (opt.smooth && !mesh.is_surface()) R.smoothing_moves = smooth_quads_2d(R.extraction.mesh);
  if (opt.smooth && mesh.is_surface())
    R.smoothing_moves = smooth_quads_surface(R.extraction.mesh, mesh, topo, opt.feature_edges);
  R.timings_s["extraction"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  R.quality = measure_quads_2d(R.extraction.mesh, mesh, topo, corners, &field);
  double s = 0;
  const QuadMesh2D& M = R.extraction.mesh;
  for (const auto& e : R.extraction.edges)
    s += M.is_surface() ? (M.points[e[0]] - M.points[e[1]]).norm() : (M.vertices[e[0]] - M.vertices[e[1]]).norm();
  R.mean_edge_length = R.extraction.edges.empty() ? 0 : s / R.extraction.edges.size();
  R.timings_s["quality"] = seconds_since(t0);
  return R;
}

}  // namespace

bool quad_mesh_is_valid(const QuadResult2D& r, double min_scaled_jacobian) {
  return r.quality.quads > 0 && r.extraction.non_quad_faces == 0 && r.quality.sj_min >= min_scaled_jacobian &&
         r.quality.boundary_distance <= 1e-6 * r.edge_length;
}

std::string quad_mesh_failure(const QuadResult2D& r, const TriTopology& topo) {
  // The fit to the boundary; on a closed surface any quad boundary is a hole.
  char fit[120];
  if (topo.boundary_edges.empty())
    std::snprintf(fit, sizeof fit, "%d quad vertices on open edges of the closed surface", r.quality.boundary_vertices);
  else
    std::snprintf(fit, sizeof fit, "boundary vertex %.3g off the boundary", r.quality.boundary_distance);
  char msg[480];
  std::snprintf(msg, sizeof msg,
                "no valid quad mesh at edge length %.4g (best of %d sizes: %d faces not quads, smallest scaled Jacobian %.3g, "
                "%s; its map folds %d triangles, %d integer variables unrounded): the parametrization collapses",
                r.requested_edge_length, r.attempts, r.extraction.non_quad_faces, r.quality.sj_min, fit,
                r.map.flipped_triangles, r.map.unrounded_variables);
  std::string out = msg;
  if (r.map.flattened_triangles > 0) {
    const Vec3& p = r.map.flattened_at;
    std::snprintf(msg, sizeof msg,
                  "; its constraints alone flatten %d triangles, the first near (%.4g, %.4g, %.4g): a cusp or an acute "
                  "corner between feature curves, or a strip narrower than a quad",
                  r.map.flattened_triangles, p.x(), p.y(), p.z());
    out += msg;
  }
  return out;
}

std::vector<std::string> quad_mesh_warnings(const QuadResult2D& r, double domain_area, int singularities) {
  std::vector<std::string> w;
  char msg[320];
  if (r.attempts > 1) {
    std::snprintf(msg, sizeof msg,
                  "the quad mesh at edge length %.4g was not valid, or its map not clean (folds, unrounded translations or "
                  "irregular vertices that are no cone); "
                  "edge length %.4g was used (%d sizes tried)",
                  r.requested_edge_length, r.edge_length, r.attempts);
    w.push_back(msg);
  }
  if (!quad_map_is_clean(r)) {
    std::snprintf(msg, sizeof msg,
                  "no size tried gave a clean map: at edge length %.4g it folds %d triangles, leaves %d integer "
                  "variables unrounded and has %d cones, and the mesh has %d irregular vertices inside and %d on the "
                  "boundary, some of them no singularity (the field has %d singularities and %d sharp corners)",
                  r.edge_length, r.map.flipped_triangles, r.map.unrounded_variables, map_cones(r),
                  r.quality.irregular_interior, r.quality.irregular_boundary, singularities, r.quality.corners);
    w.push_back(msg);
  }
  if (domain_area > 0 && std::abs(r.quality.area - domain_area) > 0.01 * domain_area) {
    std::snprintf(msg, sizeof msg,
                  "the quad mesh's area differs from the surface's by %.2f%% (flat quads on a curved surface); "
                  "a smaller edge length follows it closer",
                  100 * std::abs(r.quality.area - domain_area) / domain_area);
    w.push_back(msg);
  }
  return w;
}

QuadResult2D quad_mesh_2d(const TriMesh2D& mesh, const TriTopology& topo,
                          const FrameField2D& field, const std::vector<int>& corners,
                          const QuadOptions2D& opt) {
  const double H = opt.edge_length > 0 ? opt.edge_length : 3 * mean_edge_length_2d(mesh, topo);
  // Rounding is discrete: where the requested size leaves a degenerate element (typically
  // a strip collapsed at an acute reflex tip) a slightly different size usually does not.
  static constexpr double kFactors[] = {1.0, 0.95, 1.05, 0.9, 1.1, 0.85, 1.15};
  // A size whose constrained solve breaks down (a singular penalty system: the rounded
  // constraints of that size conflict) is a failed attempt like a folded one; only when
  // every size fails so is the first such error raised.
  // The best by quad_rank; the sizes are tried until a valid mesh with a clean map is found.
  QuadResult2D best;
  bool have = false;
  std::string first_error;
  std::map<std::string, double> total;
  int tries = 0;
  for (double f : kFactors) {
    if (tries >= std::max(1, opt.attempts)) break;
    ++tries;
    QuadResult2D r;
    try {
      r = attempt(mesh, topo, field, corners, opt, f * H);
    } catch (const NumericalError& e) {
      if (first_error.empty()) first_error = e.what();
      continue;
    }
    for (const auto& [k, v] : r.timings_s) total[k] += v;
    if (!have || quad_rank(r) > quad_rank(best)) best = std::move(r);
    have = true;
    if (quad_mesh_is_valid(best, opt.min_scaled_jacobian) && quad_map_is_clean(best)) break;
  }
  if (!have) throw NumericalError(first_error);
  best.requested_edge_length = H;
  best.attempts = tries;
  best.timings_s = total;
  return best;
}

QuadResult2D quad_mesh_or_fail(const std::string& source, const TriMesh2D& mesh, const TriTopology& topo,
                               const FrameField2D& field, const std::vector<int>& corners, const QuadOptions2D& opt,
                               int coarse_below, const std::string& edge_option, const std::string& size_option) {
  // A mesh too coarse for its field (a singularity needs interior vertices around it)
  // is the likelier cause than the size: say so.
  const int nf = mesh.num_facets();
  const std::string hint = nf < coarse_below ? "the mesh has only " + std::to_string(nf) + " triangles: mesh it finer (" +
                                                   size_option + " for .geo and CAD input)"
                                             : "try another " + edge_option;
  QuadResult2D Q;
  try {
    Q = quad_mesh_2d(mesh, topo, field, corners, opt);
  } catch (const NumericalError& e) {
    // Every size's constrained solve broke down (quad_mesh_2d keeps the first error).
    throw NumericalError(source + ": no valid quad mesh: at every size tried, " + e.what() + "; " + hint);
  }
  if (!quad_mesh_is_valid(Q, opt.min_scaled_jacobian)) throw NumericalError(source + ": " + quad_mesh_failure(Q, topo) + "; " + hint);
  return Q;
}

}  // namespace skewframe
