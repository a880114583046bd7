// The 2D quad meshing pipeline (see quad_pipeline_2d.h).
#include "skewframe/meshing/quad_pipeline_2d.h"

#include <chrono>
#include <string>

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
  for (const auto& e : topo.edges) s += (mesh.vertices[e[0]] - mesh.vertices[e[1]]).norm();
  return topo.edges.empty() ? 0 : s / topo.edges.size();
}

QuadResult2D quad_mesh_2d(const TriMesh2D& mesh, const TriTopology& topo,
                          const FrameField2D& field, const std::vector<int>& corners,
                          const QuadOptions2D& opt) {
  QuadResult2D R;
  R.edge_length = opt.edge_length > 0 ? opt.edge_length : 3 * mean_edge_length_2d(mesh, topo);
  auto t0 = std::chrono::steady_clock::now();
  GridMapOptions2D go;
  go.edge_length = R.edge_length;
  go.corner_vertices = corners;
  R.map = integer_grid_map_2d(mesh, topo, field, go);
  R.timings_s["parametrization"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  R.extraction = extract_quads_2d(mesh, topo, R.map, R.edge_length);
  if (opt.smooth) R.smoothing_moves = smooth_quads_2d(R.extraction.mesh);
  R.timings_s["extraction"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  R.quality = measure_quads_2d(R.extraction.mesh, mesh, topo, corners, &field);
  double s = 0;
  for (const auto& e : R.extraction.edges) s += (R.extraction.mesh.vertices[e[0]] - R.extraction.mesh.vertices[e[1]]).norm();
  R.mean_edge_length = R.extraction.edges.empty() ? 0 : s / R.extraction.edges.size();
  R.timings_s["quality"] = seconds_since(t0);
  return R;
}

}  // namespace skewframe
