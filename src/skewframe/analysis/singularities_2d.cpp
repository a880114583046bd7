// Singularity indices of 2D non-orthogonal frame fields by matched rotation around
// each interior vertex (MATH.md sec. 6; Desobry et al. Sec. 4 count singularities the
// same way on their results); on curved surfaces relative to the discrete Levi-Civita
// connection, plus the angle defect (MATH.md sec. 9; Ray et al. 2008).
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

// Matches the lines (a, b) of the next frame to the tracked lines (th1, th2) with the
// smallest squared rotation and advances the tracked angles.
void track(double a, double b, double& th1, double& th2) {
  const double d1 = wrap_half_pi(a - th1), d2 = wrap_half_pi(b - th2);
  const double s1 = wrap_half_pi(b - th1), s2 = wrap_half_pi(a - th2);
  if (d1 * d1 + d2 * d2 <= s1 * s1 + s2 * s2) { th1 += d1; th2 += d2; }
  else { th1 += s1; th2 += s2; }
}

int position_in(const Tri& f, int v) {
  int k = 0;
  while (f[k] != v) ++k;
  return k;
}

// The triangle across edge e from triangle t (-1 on the boundary).
int across(const TriTopology& topo, int e, int t) {
  return topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
}

// Signed count of the integers strictly between x and y (negative when y < x); values
// within 1e-9 of an integer are that integer (frame lines along a boundary edge).
int integers_between(double x, double y) {
  auto snap = [](double z) { const double r = std::round(z); return std::abs(z - r) < 1e-9 ? r : z; };
  x = snap(x);
  y = snap(y);
  if (y < x) return -integers_between(y, x);
  const int lo = static_cast<int>(std::floor(x)) + 1, hi = static_cast<int>(std::ceil(y)) - 1;
  return std::max(0, hi - lo + 1);
}

int boundary_vertex_index_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                      const FrameField2D& field, int v) {
  SKEWFRAME_CHECK(topo.boundary_vertex[v]);
  const auto& ring = topo.vertex_tris[v];
  SKEWFRAME_CHECK(!ring.empty());
  // In triangle f = (v, p, q) (counter-clockwise, v = f[k]), tri_edges[k] is (v, p) and
  // tri_edges[k+2] is (q, v); the fan is walked counter-clockwise, across (q, v), from
  // the triangle whose edge (v, p) is on the boundary.
  int t = -1;
  for (int r : ring) {
    if (across(topo, topo.tri_edges[r][position_in(mesh.triangles[r], v)], r) < 0) { t = r; break; }
  }
  if (t < 0) return 0;
  // A ray from v sweeps the domain from the first boundary edge (angle A) to the last
  // (A + phi) while both frame lines are tracked along the fan. The quads at v are the
  // sectors cut out by the frame's rays: n = 1 + the rays the sweep crosses, counted
  // per line as the integers strictly between (A - th_i)/pi at the start and
  // (A + phi - th_i)/pi at the end. The index is (2 - n) quarters.
  // On a surface every angle is in the first triangle's tangent basis, the fan unfolded
  // into its plane: a line at angle a in triangle n's basis is at a - S there, S the sum
  // of the connection angles along the fan (0 on a planar domain).
  const auto& f0 = mesh.triangles[t];
  const int k0 = position_in(f0, v);
  const Vec2 ray = mesh.tangent(t, v, f0[(k0 + 1) % 3]);
  const double A = std::atan2(ray.y(), ray.x());
  double th1 = line_angle(field.ub[t]), th2 = line_angle(field.vb[t]);
  const double th1_0 = th1, th2_0 = th2;
  double phi = 0;  // interior angle at v, summed over the fan
  double S = 0;
  for (std::size_t step = 0; step < ring.size(); ++step) {
    const auto& f = mesh.triangles[t];
    const int k = position_in(f, v);
    phi += mesh.corner_angle(t, k);
    const int n = across(topo, topo.tri_edges[t][(k + 2) % 3], t);
    if (n < 0) {
      const int crossed = integers_between((A - th1_0) / kPi, (A + phi - th1) / kPi) +
                          integers_between((A - th2_0) / kPi, (A + phi - th2) / kPi);
      return 2 - (1 + crossed);
    }
    S += mesh.connection_angle(t, n, v, f[(k + 2) % 3]);
    track(line_angle(field.ub[n]) - S, line_angle(field.vb[n]) - S, th1, th2);
    t = n;
  }
  return 0;  // not a simple fan (a non-manifold vertex)
}

int vertex_index_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo,
                             const FrameField2D& field, int v) {
  SKEWFRAME_CHECK(!topo.boundary_vertex[v]);
  const auto& ring = topo.vertex_tris[v];
  SKEWFRAME_CHECK(!ring.empty());
  const int t0 = ring[0];
  double th1 = line_angle(field.ub[t0]), th2 = line_angle(field.vb[t0]);
  const double start = th1 + th2;
  int t = t0;
  double S = 0;       // connection angles along the ring (see the boundary case)
  double defect = 0;  // angle defect: 2 pi minus the angles at v (0 on a planar domain)
  for (std::size_t step = 0; step < ring.size(); ++step) {
    // Next triangle counter-clockwise around v: across the edge (v, f[k+2]).
    const auto& f = mesh.triangles[t];
    const int k = position_in(f, v);
    if (mesh.is_surface()) defect -= mesh.corner_angle(t, k);
    const int n = across(topo, topo.tri_edges[t][(k + 2) % 3], t);
    SKEWFRAME_CHECK(n >= 0);
    S += mesh.connection_angle(t, n, v, f[(k + 2) % 3]);
    track(line_angle(field.ub[n]) - S, line_angle(field.vb[n]) - S, th1, th2);
    t = n;
    if (t == t0) break;
  }
  SKEWFRAME_CHECK(t == t0);
  if (mesh.is_surface()) defect += 2 * kPi;
  // The turning relative to the connection, both directions (planar: a multiple of pi),
  // plus twice the defect: (rot + 2 defect) / (4 pi) is the index.
  const double rot = th1 + th2 - start;
  return static_cast<int>(std::lround((rot + 2 * defect) / kPi));
}

int corner_term_quarters_2d(const TriMesh2D& mesh, const TriTopology& topo, const FrameField2D& field, int v) {
  return topo.boundary_vertex[v] ? boundary_vertex_index_quarters_2d(mesh, topo, field, v)
                                 : vertex_index_quarters_2d(mesh, topo, field, v);
}

std::vector<Singularity2D> singularities_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                            const FrameField2D& field, const std::vector<int>& corners) {
  std::vector<char> corner(mesh.num_vertices(), 0);
  for (int c : corners) corner[c] = 1;
  std::vector<Singularity2D> out;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (topo.boundary_vertex[v]) {
      if (corner[v] || topo.vertex_tris[v].empty()) continue;
      const int q = boundary_vertex_index_quarters_2d(mesh, topo, field, v);
      if (q != 0) out.push_back({v, q / 4.0, mesh.vertices[v], true, mesh.point3d(v)});
      continue;
    }
    if (corner[v] || topo.vertex_tris[v].empty()) continue;
    const int q = vertex_index_quarters_2d(mesh, topo, field, v);
    if (q != 0) out.push_back({v, q / 4.0, mesh.vertices[v], false, mesh.point3d(v)});
  }
  return out;
}

}  // namespace skewframe
