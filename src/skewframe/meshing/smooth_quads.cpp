// Smart Laplacian smoothing of a planar quad mesh (see smooth_quads.h).
#include "skewframe/meshing/smooth_quads.h"

#include <algorithm>
#include <map>
#include <set>
#include <vector>

#include "skewframe/meshing/quad_quality.h"

namespace skewframe {

int smooth_quads_2d(QuadMesh2D& M, const SmoothOptions& opt) {
  const int nv = M.num_vertices();
  std::vector<std::vector<int>> vq(nv);
  std::vector<std::set<int>> nb(nv);
  std::map<std::pair<int, int>, int> edge_count;
  for (int q = 0; q < M.num_quads(); ++q)
    for (int i = 0; i < 4; ++i) {
      const int a = M.quads[q][i], b = M.quads[q][(i + 1) % 4];
      vq[a].push_back(q);
      nb[a].insert(b);
      nb[b].insert(a);
      ++edge_count[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<char> fixed(nv, 0);
  for (const auto& [e, c] : edge_count) if (c == 1) fixed[e.first] = fixed[e.second] = 1;
  auto local_min = [&](int v) {
    double m = 1e300;
    for (int q : vq[v]) {
      const auto& Q = M.quads[q];
      m = std::min(m, scaled_jacobian(M.vertices[Q[0]], M.vertices[Q[1]], M.vertices[Q[2]], M.vertices[Q[3]]));
    }
    return m;
  };
  int moves = 0;
  for (int it = 0; it < opt.iterations; ++it) {
    int moved = 0;
    for (int v = 0; v < nv; ++v) {
      if (fixed[v] || nb[v].empty() || vq[v].empty()) continue;
      const double before = local_min(v);
      if (before >= opt.threshold) continue;
      Vec2 c(0, 0);
      for (int w : nb[v]) c += M.vertices[w];
      c /= static_cast<double>(nb[v].size());
      const Vec2 old = M.vertices[v];
      // Try the full step, then shorter ones.
      bool accepted = false;
      for (double s : {1.0, 0.5, 0.25}) {
        M.vertices[v] = old + s * (c - old);
        if (local_min(v) > before + 1e-6) { accepted = true; break; }
      }
      if (!accepted) M.vertices[v] = old;
      else ++moved;
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace skewframe
