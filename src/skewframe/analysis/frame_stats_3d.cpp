// Frame statistics of a 3D field (MATH.md sec. 6): per tet the smallest of the three
// pairwise acute angles (the frame's skew), degenerate frames, constraint residuals
// 1 - |<fixed_k, field_k>| (field direction k matches fixed direction k by convention).
#include "skewframe/analysis/frame_stats_3d.h"

#include <algorithm>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

FrameStats3D frame_stats_3d(const FrameField3D& F, const Constraints3D& C, double degenerate_deg) {
  FrameStats3D s;
  if (F.size() == 0) return s;
  SKEWFRAME_CHECK(C.facets.empty() || static_cast<int>(C.facets.size()) == F.size());
  s.min_angle_deg = 90;
  double sum = 0;
  for (int k = 0; k < F.size(); ++k) {
    const auto ang = frame_angles_3d(F.dirs[k]);
    const double a = rad2deg(std::min({ang[0], ang[1], ang[2]}));
    s.min_angle_deg = std::min(s.min_angle_deg, a);
    s.max_min_angle_deg = std::max(s.max_min_angle_deg, a);
    sum += a;
    s.degenerate += degenerate_frame_3d(F.dirs[k], deg2rad(degenerate_deg));
    if (C.facets.empty()) continue;
    const auto& c = C.facets[k];
    for (int i = 0; i < c.count; ++i) {
      const double d = std::abs(c.dir[i].normalized().dot(F.dirs[k][i].normalized()));
      s.max_residual = std::max(s.max_residual, 1.0 - std::min(1.0, d));
      ++s.fixed_directions;
    }
  }
  s.mean_min_angle_deg = sum / F.size();
  return s;
}

FaceAlignment3D face_alignment_3d(const FrameField3D& F, const TetMesh& mesh, const TetTopology& topo,
                                  double feature_angle_deg) {
  FaceAlignment3D a;
  const double fa = deg2rad(feature_angle_deg) - 1e-9;
  std::vector<std::vector<int>> faces_of(mesh.num_facets());
  for (std::size_t j = 0; j < topo.boundary_faces.size(); ++j)
    faces_of[topo.face_tets[topo.boundary_faces[j]][0]].push_back(static_cast<int>(j));
  for (int k = 0; k < mesh.num_facets(); ++k) {
    const auto& fs = faces_of[k];
    if (fs.empty()) continue;
    // Distinct normals: greedy clusters of the face normals closer than the feature angle.
    std::vector<Vec3> reps;
    for (int j : fs) {
      const Vec3& n = topo.boundary_normal[j];
      bool near = false;
      for (const Vec3& r : reps) near = near || std::acos(std::clamp(r.dot(n), -1.0, 1.0)) < fa;
      if (!near) reps.push_back(n);
    }
    if (reps.size() > 3) { a.faces_skipped += static_cast<int>(fs.size()); continue; }
    for (int j : fs) {
      const Vec3& n = topo.boundary_normal[j];
      double cos_best = 0;  // of the line angle to the nearest direction
      for (int i = 0; i < 3; ++i) cos_best = std::max(cos_best, std::abs(n.dot(F.dirs[k][i].normalized())));
      const double best = rad2deg(std::acos(std::min(1.0, cos_best)));
      ++a.faces_checked;
      a.max_residual = std::max(a.max_residual, 1.0 - std::min(1.0, cos_best));
      a.max_deviation_deg = std::max(a.max_deviation_deg, best);
      a.faces_over_1deg += best > 1.0;
    }
  }
  return a;
}

}  // namespace skewframe
