// Singularity indices of 2D non-orthogonal frame fields by matched rotation around
// each interior vertex (MATH.md sec. 6; Desobry et al. Sec. 4 count singularities the
// same way on their results).
#include "skewframe/analysis/singularities_2d.h"

#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {
// Representative of a line-angle difference in (-pi/2, pi/2].
double wrap_half_pi(double d) {
  d = std::fmod(d, kPi);
  if (d > kPi / 2) d -= kPi;
  if (d <= -kPi / 2) d += kPi;
  return d;
}
}  // namespace

int vertex_index_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo,
                             const FrameField2D& field, int v) {
  SKEWFRAME_CHECK(!topo.boundary_vertex[v]);
  const auto& ring = topo.vertex_tris[v];
  SKEWFRAME_CHECK(!ring.empty());
  const int t0 = ring[0];
  double th1 = line_angle(field.ub[t0]), th2 = line_angle(field.vb[t0]);
  const double start = th1 + th2;
  int t = t0;
  for (std::size_t step = 0; step < ring.size(); ++step) {
    // Next triangle counter-clockwise around v: across the edge (v, f[k+2]).
    const auto& f = mesh.triangles[t];
    int k = 0;
    while (f[k] != v) ++k;
    const int e = topo.tri_edges[t][(k + 2) % 3];
    const int n = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
    SKEWFRAME_CHECK(n >= 0);
    const double a = line_angle(field.ub[n]), b = line_angle(field.vb[n]);
    const double d1 = wrap_half_pi(a - th1), d2 = wrap_half_pi(b - th2);
    const double s1 = wrap_half_pi(b - th1), s2 = wrap_half_pi(a - th2);
    if (d1 * d1 + d2 * d2 <= s1 * s1 + s2 * s2) { th1 += d1; th2 += d2; }
    else { th1 += s1; th2 += s2; }
    t = n;
    if (t == t0) break;
  }
  SKEWFRAME_CHECK(t == t0);
  const double rot = th1 + th2 - start;  // a multiple of pi
  return static_cast<int>(std::lround(rot / kPi));
}

std::vector<Singularity2D> singularities_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                            const FrameField2D& field) {
  std::vector<Singularity2D> out;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (topo.boundary_vertex[v]) continue;
    const int q = vertex_index_quarters_2d(mesh, topo, field, v);
    if (q != 0) out.push_back({v, q / 4.0, mesh.vertices[v], false});
  }
  return out;
}

}  // namespace skewframe
