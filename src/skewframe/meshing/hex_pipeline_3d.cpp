// The hex meshing pipeline (see hex_pipeline_3d.h).
#include "skewframe/meshing/hex_pipeline_3d.h"

#include <chrono>
#include <cstdio>
#include <algorithm>
#include <set>

namespace skewframe {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

double mean_edge_length_3d(const TetMesh& mesh, const TetTopology& topo) {
  double s = 0;
  for (const Seg& e : topo.edges) s += (mesh.vertices[e[0]] - mesh.vertices[e[1]]).norm();
  return topo.edges.empty() ? 0 : s / topo.edges.size();
}

namespace {

HexResult3D hex_mesh_at(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                        const HexOptions3D& opt, double edge_length) {
  HexResult3D R;
  R.edge_length = edge_length;
  char msg[400];
  auto t0 = std::chrono::steady_clock::now();
  R.map = integer_grid_map_3d(mesh, topo, field, {R.edge_length});
  R.timings_s["parametrization"] = seconds_since(t0);
  if (!R.map.ok) {
    R.failure = R.map.failure;
    return R;
  }
  if (R.map.flipped_tets > 0) {
    Vec3 c = Vec3::Zero();
    for (int t : R.map.flipped) c += mesh.centroid(t);
    c /= static_cast<double>(R.map.flipped.size());
    std::snprintf(msg, sizeof msg, "%d tets flipped in the parametrization near (%.4g, %.4g, %.4g) at H %.4g",
                  R.map.flipped_tets, c.x(), c.y(), c.z(), R.edge_length);
    R.failure = msg;
    return R;
  }
  t0 = std::chrono::steady_clock::now();
  R.extraction = extract_hexes_3d(mesh, topo, R.map);
  R.timings_s["extraction"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const HexMesh& M = R.extraction.mesh;
  R.quality = hex_quality_3d(M, mesh, topo);
  R.timings_s["quality"] = seconds_since(t0);
  std::set<std::pair<int, int>> edges;
  for (const Hex& h : M.hexes)
    for (const auto& e : hex_edges()) edges.insert({std::min(h[e[0]], h[e[1]]), std::max(h[e[0]], h[e[1]])});
  double s = 0;
  for (const auto& [a, b] : edges) s += (M.vertices[a] - M.vertices[b]).norm();
  R.mean_edge_length = edges.empty() ? 0 : s / edges.size();

  const HexQuality3D& q = R.quality;
  const HexExtraction3D& X = R.extraction;
  if (q.hexes == 0) {
    std::snprintf(msg, sizeof msg, "the integer grid at H %.4g holds no hex (H too large for the model?)", R.edge_length);
  } else if (X.incomplete_cells > 0) {
    std::snprintf(msg, sizeof msg, "%d lattice cells inside the parametrization miss a corner (the extraction failed)", X.incomplete_cells);
  } else if (q.non_manifold_faces > 0) {
    std::snprintf(msg, sizeof msg, "%d hex faces are shared by more than two hexes (the extraction failed)", q.non_manifold_faces);
  } else if (q.non_positive_corners > 0) {
    std::snprintf(msg, sizeof msg, "%d hex corners have scaled Jacobian <= 0 (min %.3g)", q.non_positive_corners, q.sj_min);
  } else if (q.volume_error > opt.max_volume_error) {
    std::snprintf(msg, sizeof msg, "the hexes' volume %.6g is %.2f%% off the model's %.6g", q.volume,
                  100 * q.volume_error, q.reference_volume);
  } else if (q.boundary_distance > 1e-6 * R.edge_length) {
    std::snprintf(msg, sizeof msg, "a boundary hex vertex is %.3g off the model's boundary surface", q.boundary_distance);
  } else {
    R.valid = true;
    return R;
  }
  R.failure = msg;
  return R;
}

}  // namespace

HexResult3D hex_mesh_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                        const HexOptions3D& opt) {
  const double H = opt.edge_length > 0 ? opt.edge_length : 3 * mean_edge_length_3d(mesh, topo);
  HexResult3D first;
  std::map<std::string, double> times;
  const auto t0 = std::chrono::steady_clock::now();
  constexpr int kFieldFolds = 20;
  bool previous_many_folds = false;
  for (int a = 0; a < std::max(1, opt.attempts); ++a) {
    const double scale = a == 0 ? 1.0 : 1.0 + ((a + 1) / 2) * 0.05 * (a % 2 ? -1 : 1);
    HexResult3D R = hex_mesh_at(mesh, topo, field, opt, H * scale);
    if (opt.on_attempt) opt.on_attempt(a + 1, std::max(1, opt.attempts), R, seconds_since(t0));
    for (const auto& [k, v] : R.timings_s) times[k] += v;
    R.requested_edge_length = H;
    R.attempts = a + 1;
    // A field the map cannot follow at any size (e.g. singular edges without a cut) is
    // not retried, nor one whose map folds more than kFieldFolds tets at two sizes in a
    // row: a size change undoes the few folds of a rounding conflict, while dozens come
    // from the field's singular graph, at every size (on the CAD set: i11o 91 to 116
    // tets at each of its seven sizes, n13o 554 to 556, i01o 773 after 370 s; none of
    // its failing models meshed at a later size).
    const bool many_folds = R.map.ok && R.map.flipped_tets > kFieldFolds;
    const bool size_independent = !R.map.ok || (many_folds && previous_many_folds);
    previous_many_folds = many_folds;
    if (R.valid || size_independent) {
      R.timings_s = times;
      if (!R.valid && a > 0) {
        first.timings_s = times;
        first.attempts = a + 1;
        first.folds_from_field = many_folds;
        return first;
      }
      return R;
    }
    if (a == 0) first = std::move(R);
  }
  first.timings_s = times;
  first.attempts = std::max(1, opt.attempts);
  return first;
}

}  // namespace skewframe
