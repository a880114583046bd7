// Smart Laplacian smoothing of a planar quad mesh (see smooth_quads.h).
#include "skewframe/meshing/smooth_quads.h"

#include <algorithm>
#include <cmath>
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
      // Laplacian step (full, then shorter); failing that, a pattern search: steps in
      // eight directions, halving the step length, while the smallest scaled Jacobian of
      // the vertex's quads rises (the optimization half of Freitag's combination).
      bool accepted = false;
      for (double t : {1.0, 0.5, 0.25}) {
        M.vertices[v] = old + t * (c - old);
        if (local_min(v) > before + 1e-6) { accepted = true; break; }
      }
      if (!accepted) {
        M.vertices[v] = old;
        double reach = 0;
        for (int w : nb[v]) reach += (M.vertices[w] - old).norm();
        double step = 0.25 * reach / static_cast<double>(nb[v].size());
        double best = before;
        Vec2 best_pos = old;
        for (int k = 0; k < 6; ++k, step *= 0.5) {
          bool improved = true;
          while (improved) {
            improved = false;
            const Vec2 base = best_pos;
            for (int d = 0; d < 8; ++d) {
              const double ang = d * 0.25 * 3.14159265358979323846;
              M.vertices[v] = base + step * Vec2(std::cos(ang), std::sin(ang));
              const double q = local_min(v);
              if (q > best + 1e-6) { best = q; best_pos = M.vertices[v]; improved = true; }
            }
          }
        }
        M.vertices[v] = best_pos;
        accepted = best > before + 1e-6;
      }
      if (accepted) ++moved;
    }
    moves += moved;
    if (moved == 0) break;
  }
  return moves;
}

}  // namespace skewframe
