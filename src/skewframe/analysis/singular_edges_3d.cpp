// Singular edges of 3D non-orthogonal frame fields by matching around each interior
// edge's ring of tets (MATH.md sec. 6; the 3D counterpart of singularities_2d).
//
// Walk: start with the frame of edge_tets[e][0] as the tracked frame T; step to each
// next tet of the ring and back to the start, each time replacing T by the next tet's
// directions, re-ordered and sign-flipped by the matching: the signed permutation
// (pi, s) maximizing sum_i s_i <T_i, B_pi(i)> among those that keep the frames'
// orientation (det = sign det T x sign det B; every one when a frame is too flat to
// have an orientation); ties go to the first permutation in lexicographic order. At the
// end T_i = s_i A_pi(i) for the start frame A: the composed signed permutation P
// (column i = s_i e_pi(i)). Matching whole frames by orientation, rather than each
// direction by its largest |dot| alone, is what resolves narrow frames: two directions
// 10 deg apart that turn by half that between two tets were exchanged by the dots,
// a mirror image ("jump") that no continuous field of valid frames makes.
//
// Classification:
//  - P = I: regular, unless the two directions most transverse to the edge turned by
//    a whole turn about it (index +-1, the walk returning every direction to itself):
//    other;
//  - P a proper quarter turn (det P = +1, one fixed direction kept with sign +1, the two
//    others exchanged with opposite signs, so P^2 != I = P^4): the angles by which the
//    two exchanged directions turn about the edge (their projections onto the plane
//    normal to edges[e][0] -> edges[e][1]) are summed along the walk and averaged, a
//    multiple of pi/2 (as in 2D, the average of the two is quantized whatever the skew).
//    Measured in the sense of the walk (right-hand rule about a -> b; the walk's own
//    sense is read from the winding of the tets' centroids about the edge), +pi/2 is
//    index +1/4: valence 3; -pi/2 is index -1/4: valence 5; any other multiple
//    (e.g. 3/4 turns) is "other";
//  - anything else (half turns, three-cycles, improper P, which only a ring with a
//    frame too flat to have an orientation can compose to): other.
// An "other" edge also gets its type (OtherEdgeType, singular_edges_3d.h) from det P and
// the permutation: what report.json counts under singular_edges.other_by_type.
// Boundary edges: classify_boundary_edge_3d (the hexes around the edge from the turn of
// the direction that holds the boundary normal, see the header); classify_edge_3d
// returns Regular for them.
#include "skewframe/analysis/singular_edges_3d.h"

#include <algorithm>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

namespace {

constexpr int kPerms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

struct Match {
  std::array<int, 3> pi;
  std::array<int, 3> sign;
};

// The orientation of a frame (the sign of det [f0 f1 f2]); 0 when it is too flat to
// tell (|det| under 1e-6, far below a valid frame's: sin^2 10 deg at least).
int orientation(const std::array<Vec3, 3>& f) {
  const double d = f[0].dot(f[1].cross(f[2]));
  return d > 1e-6 ? 1 : d < -1e-6 ? -1 : 0;
}

// det of the signed permutation (column i = sign_i e_pi(i)): the permutation's sign (-1
// for a transposition, one fixed point) times the signs.
int match_det(const std::array<int, 3>& pi, const std::array<int, 3>& sign) {
  int fixed = 0;
  for (int i = 0; i < 3; ++i) fixed += pi[i] == i;
  return (fixed == 1 ? -1 : 1) * sign[0] * sign[1] * sign[2];
}

Match best_match(const std::array<Vec3, 3>& A, const std::array<Vec3, 3>& B) {
  // Frame matching: between two valid frames only the signed permutations that keep
  // the orientation are candidates (det = orientation(A) orientation(B)). The matched
  // frame then turns continuously into A's, while the best per-direction dots alone can
  // exchange two directions of a narrow frame (10 deg wide) that turned by half its
  // width, a mirror image no continuous field of such frames makes. Too flat a frame
  // has no orientation: then every signed permutation is a candidate.
  const int want = orientation(A) * orientation(B);
  Match m{{0, 1, 2}, {1, 1, 1}};
  double best = -1;
  for (const auto& p : kPerms) {
    double s = 0;
    std::array<double, 3> dots{};
    std::array<int, 3> sign{};
    for (int i = 0; i < 3; ++i) {
      dots[i] = A[i].dot(B[p[i]]);
      s += std::abs(dots[i]);
      sign[i] = dots[i] >= 0 ? 1 : -1;
    }
    std::array<int, 3> pi{p[0], p[1], p[2]};
    if (want != 0 && match_det(pi, sign) != want) {
      // The sign of the least aligned pair flipped: the best candidate of this
      // permutation with the wanted orientation.
      int worst = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(dots[i]) < std::abs(dots[worst])) worst = i;
      s -= 2 * std::abs(dots[worst]);
      sign[worst] = -sign[worst];
    }
    if (s > best + 1e-12) {
      best = s;
      m.pi = pi;
      m.sign = sign;
    }
  }
  return m;
}

// Signed angle from p to q about the unit axis t (both projected onto the plane normal
// to t); 0 when a projection vanishes.
double angle_about(const Vec3& t, const Vec3& p, const Vec3& q) {
  const Vec3 pp = p - t * t.dot(p), qq = q - t * t.dot(q);
  if (pp.squaredNorm() < 1e-24 || qq.squaredNorm() < 1e-24) return 0;
  return std::atan2(t.dot(pp.cross(qq)), pp.dot(qq));
}

std::array<Vec3, 3> unit_frame(const FrameField3D& F, int k) {
  return {F.dirs[k][0].normalized(), F.dirs[k][1].normalized(), F.dirs[k][2].normalized()};
}

}  // namespace

const char* other_edge_type_name(OtherEdgeType t) {
  switch (t) {
    case OtherEdgeType::WholeTurn: return "whole_turn";
    case OtherEdgeType::HalfTurn: return "half_turn";
    case OtherEdgeType::ThreeQuarterTurn: return "three_quarter_turn";
    case OtherEdgeType::QuarterTurnOffEdge: return "quarter_turn_off_edge";
    case OtherEdgeType::ThreeCycle: return "three_cycle";
    case OtherEdgeType::Jump: return "jump";
    case OtherEdgeType::None: break;
  }
  return "none";
}

EdgeKind classify_edge_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field, int edge,
                          OtherEdgeType* other_type) {
  OtherEdgeType dummy;
  OtherEdgeType& why = other_type ? *other_type : dummy;
  why = OtherEdgeType::None;
  if (topo.edge_boundary[edge]) return EdgeKind::Regular;
  const auto& ring = topo.edge_tets[edge];
  const int n = static_cast<int>(ring.size());
  SKEWFRAME_CHECK(n >= 1);
  const Vec3& xa = mesh.vertices[topo.edges[edge][0]];
  const Vec3 t = (mesh.vertices[topo.edges[edge][1]] - xa).normalized();

  // Sense of the walk about a -> b: +1 counter-clockwise (right-hand rule).
  double winding = 0;
  for (int s = 0; s < n; ++s) {
    winding += angle_about(t, mesh.centroid(ring[s]) - xa, mesh.centroid(ring[(s + 1) % n]) - xa);
  }
  const int sense = winding >= 0 ? 1 : -1;

  const std::array<Vec3, 3> start = unit_frame(field, ring[0]);
  std::array<Vec3, 3> T = start;
  std::array<double, 3> rot{0, 0, 0};
  Match m{};
  for (int s = 1; s <= n; ++s) {
    const std::array<Vec3, 3> B = unit_frame(field, ring[s % n]);
    m = best_match(T, B);
    for (int i = 0; i < 3; ++i) {
      const Vec3 next = double(m.sign[i]) * B[m.pi[i]];
      rot[i] += angle_about(t, T[i], next);
      T[i] = next;
    }
  }
  // The last step matched T against the start frame itself: T_i = sign_i start_pi(i).
  const auto& pi = m.pi;
  const auto& sg = m.sign;
  int fixed = -1, nfixed = 0;
  for (int i = 0; i < 3; ++i)
    if (pi[i] == i) { fixed = i; ++nfixed; }
  const int det = match_det(pi, sg);
  if (det < 0) {
    why = OtherEdgeType::Jump;
    return EdgeKind::Other;
  }
  if (nfixed == 0) {
    why = OtherEdgeType::ThreeCycle;
    return EdgeKind::Other;
  }
  if (nfixed == 3) {
    if (sg[0] < 0 || sg[1] < 0 || sg[2] < 0) {
      why = OtherEdgeType::HalfTurn;  // two signs flipped: a half turn about the third
      return EdgeKind::Other;
    }
    // The identity can still hide whole turns (index +-1: every direction back on
    // itself after turning by 2 pi about the edge): look at the accumulated rotation of
    // the two directions most transverse to the edge.
    int axial = 0;
    for (int d = 1; d < 3; ++d)
      if (std::abs(start[d].dot(t)) > std::abs(start[axial].dot(t))) axial = d;
    const int i = (axial + 1) % 3, j = (axial + 2) % 3;
    if (std::lround((rot[i] + rot[j]) / 2 / (kPi / 2)) == 0) return EdgeKind::Regular;
    why = OtherEdgeType::WholeTurn;
    return EdgeKind::Other;
  }
  const int i = (fixed + 1) % 3, j = (fixed + 2) % 3;  // exchanged: pi[i] = j, pi[j] = i
  if (sg[fixed] < 0) {
    why = OtherEdgeType::HalfTurn;  // the two exchanged with equal signs: about their bisector
    return EdgeKind::Other;
  }
  const double quarters = (rot[i] + rot[j]) / 2 / (kPi / 2);
  const long q = std::lround(quarters) * sense;
  if (q == 1) return EdgeKind::Valence3;
  if (q == -1) return EdgeKind::Valence5;
  // With the kept direction along the edge and the other two exchanged, the average
  // turn is an odd number of quarters; an even one means the kept direction does not
  // run along the edge.
  why = q % 2 != 0 ? OtherEdgeType::ThreeQuarterTurn : OtherEdgeType::QuarterTurnOffEdge;
  return EdgeKind::Other;
}

BoundaryEdgeKind classify_boundary_edge_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                                           int edge, double feature_angle_deg, int* hexes) {
  if (hexes) *hexes = 0;
  if (!topo.edge_boundary[edge]) return BoundaryEdgeKind::Regular;
  const auto& ring = topo.edge_tets[edge];
  const int n = static_cast<int>(ring.size());
  SKEWFRAME_CHECK(n >= 1);
  const int a = topo.edges[edge][0], b = topo.edges[edge][1];
  const Vec3& xa = mesh.vertices[a];
  const Vec3 t = (mesh.vertices[b] - xa).normalized();
  // The two vertices of tet k off the edge, and whether consecutive tets share a face.
  auto off_edge = [&](int k) {
    std::array<int, 2> o{-1, -1};
    int m = 0;
    for (int v : mesh.tets[k])
      if (v != a && v != b && m < 2) o[m++] = v;
    return o;
  };
  auto shares_face = [&](int k0, int k1) {
    int common = 0;
    for (int v : off_edge(k0))
      for (int w : off_edge(k1)) common += v == w;
    return common == 1;
  };
  for (int s = 0; s + 1 < n; ++s)
    if (!shares_face(ring[s], ring[s + 1])) return BoundaryEdgeKind::Regular;  // a pinch: several fans
  // The off-edge vertex of a tet on its boundary face through the edge (the ring's end
  // tets have one; the other off-edge vertex is shared with the ring neighbour).
  auto end_vertex = [&](int s, int neighbour) {
    const auto o = off_edge(ring[s]);
    if (neighbour < 0) {
      // A ring of one tet: its two faces through the edge are both on the boundary.
      return s == 0 ? o[0] : o[1];
    }
    const auto on = off_edge(ring[neighbour]);
    return (o[0] == on[0] || o[0] == on[1]) ? o[1] : o[0];
  };
  int p_first = end_vertex(0, n > 1 ? 1 : -1), p_last = end_vertex(n - 1, n > 1 ? n - 2 : -1);
  // A ring of more than one tet runs counter-clockwise about a -> b; order a lone tet's
  // two faces the same way.
  if (n == 1 && angle_about(t, mesh.vertices[p_first] - xa, mesh.vertices[p_last] - xa) < 0) std::swap(p_first, p_last);
  // The interior dihedral angle, swept counter-clockwise about a -> b (the ring's sense).
  double alpha = 0;
  {
    int prev = p_first;
    for (int s = 0; s < n; ++s) {
      const auto o = off_edge(ring[s]);
      const int next = (n == 1) ? p_last : (o[0] == prev ? o[1] : o[0]);
      alpha += std::abs(angle_about(t, mesh.vertices[prev] - xa, mesh.vertices[next] - xa));
      prev = next;
    }
  }
  if (std::abs(alpha - kPi) >= deg2rad(feature_angle_deg)) return BoundaryEdgeKind::Regular;
  // The normals of the two end faces (lines); the field holds each as a direction of its
  // tet (the boundary constraints).
  const Vec3 n_first = t.cross(mesh.vertices[p_first] - xa).normalized();
  const Vec3 n_last = t.cross(mesh.vertices[p_last] - xa).normalized();
  auto nearest = [](const std::array<Vec3, 3>& F, const Vec3& n) {
    int m = 0;
    for (int d = 1; d < 3; ++d)
      if (std::abs(F[d].dot(n)) > std::abs(F[m].dot(n))) m = d;
    return m;
  };
  std::array<Vec3, 3> T = unit_frame(field, ring[0]);
  const int m = nearest(T, n_first);
  std::array<double, 3> rot{0, 0, 0};
  for (int s = 1; s < n; ++s) {
    const std::array<Vec3, 3> B = unit_frame(field, ring[s]);
    const Match mt = best_match(T, B);
    for (int d = 0; d < 3; ++d) {
      const Vec3 next = double(mt.sign[d]) * B[mt.pi[d]];
      rot[d] += angle_about(t, T[d], next);
      T[d] = next;
    }
  }
  // The tracked normal direction turned about the edge by rot[m]; the boundary's own
  // normal turned by `bend` (in (-90, 90] deg: 0 on a flat boundary). The difference
  // psi counts the frame's sectors the sweep passes, in the frame's own angles: its two
  // transverse lines (the normal and the other direction off the edge) cut the plane
  // about the edge into sectors of beta and 180 - beta deg (beta = 90 for an
  // orthogonal frame), and each sector more that the frame turns with the sweep takes a
  // hex away from the 2 around a smooth boundary edge, each sector less adds one.
  //  - The tracked direction ends on the last face's normal (which direction it is
  //    comes from the matching): psi is a whole number k of half turns, q = 2k.
  //  - It ends on the other transverse direction, at beta_last (in (0, 180) deg
  //    counter-clockwise) from the last normal: psi = k 180 deg + beta_last, q = 2k + 1.
  //    Rounding psi to quarter turns instead miscounts skewed frames: a frame whose
  //    second transverse direction lies 30 deg from the normal turns by -30 deg (one
  //    sector, 3 hexes) or +150 deg (one sector the other way, 1 hex).
  //    With an edge diagonal to the frame (a mesh edge across a face) the projections
  //    of the two tangent directions fall on one line; where a free direction leaves
  //    the tangent plane the line the tracked direction ends on is the sector bound.
  //  - It ends along the edge (within the degenerate-frame angle): other.
  double bend = angle_about(t, n_first, n_last);
  if (bend > kPi / 2) bend -= kPi;
  if (bend <= -kPi / 2) bend += kPi;
  const double psi = rot[m] - bend;
  const int m_last = nearest(T, n_last);
  long q = 0;
  if (m_last == m) {
    q = 2 * std::lround(psi / kPi);
  } else {
    // The line it ends on bounds the sectors; one within the degenerate-frame angle of
    // the edge bounds none.
    if (std::abs(T[m].dot(t)) >= std::cos(deg2rad(kDegenerateFrameDeg))) {
      if (hexes) *hexes = -1;
      return BoundaryEdgeKind::Other;
    }
    double beta = angle_about(t, n_last, T[m]);
    if (beta <= 0) beta += kPi;  // as a line: counter-clockwise in (0, 180] deg
    q = 2 * std::lround((psi - beta) / kPi) + 1;
  }
  const int count = 2 - static_cast<int>(q);
  if (count == 2) {
    if (hexes) *hexes = 2;
    return BoundaryEdgeKind::Regular;
  }
  if (hexes) *hexes = count >= 1 ? count : -1;
  if (count == 1) return BoundaryEdgeKind::PlusQuarter;
  if (count == 3) return BoundaryEdgeKind::MinusQuarter;
  return BoundaryEdgeKind::Other;
}

// Polylines: from every vertex of singular degree other than 2 (in the order of the
// edges), along each of its singular edges while the path runs through degree-2
// vertices; what is left are closed loops, listed with their first vertex repeated at
// the end.
std::vector<std::vector<int>> singular_polylines(const TetTopology& topo, const std::vector<SingularEdge>& edges) {
  std::vector<std::vector<int>> polylines;
  const int ns = static_cast<int>(edges.size());
  std::vector<std::vector<int>> at(topo.boundary_vertex.size());
  for (int s = 0; s < ns; ++s)
    for (int v : topo.edges[edges[s].edge]) at[v].push_back(s);
  std::vector<char> used(ns, 0);
  auto other_end = [&](int s, int v) {
    const auto& ab = topo.edges[edges[s].edge];
    return ab[0] == v ? ab[1] : ab[0];
  };
  auto walk = [&](int v0, int s) {
    std::vector<int> line{v0};
    int v = v0;
    while (true) {
      used[s] = 1;
      v = other_end(s, v);
      line.push_back(v);
      if (at[v].size() != 2 || v == v0) break;
      const int next = used[at[v][0]] ? at[v][1] : at[v][0];
      if (used[next]) break;
      s = next;
    }
    polylines.push_back(std::move(line));
  };
  for (int s = 0; s < ns; ++s)
    for (int v : topo.edges[edges[s].edge])
      if (!used[s] && at[v].size() != 2) walk(v, s);
  for (int s = 0; s < ns; ++s)
    if (!used[s]) walk(topo.edges[edges[s].edge][0], s);
  return polylines;
}

SingularEdges3D singular_edges_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                                  double feature_angle_deg) {
  SKEWFRAME_CHECK(field.size() == mesh.num_facets());
  SingularEdges3D out;
  const int ne = static_cast<int>(topo.edges.size());
  for (int e = 0; e < ne; ++e) {
    if (topo.edge_boundary[e]) {
      int hexes = 0;
      const BoundaryEdgeKind kind = classify_boundary_edge_3d(mesh, topo, field, e, feature_angle_deg, &hexes);
      if (hexes == 0) { ++out.boundary_skipped; continue; }
      ++out.boundary_checked;
      if (kind == BoundaryEdgeKind::Regular) continue;
      out.boundary_edges.push_back({e, kind, hexes});
      if (kind == BoundaryEdgeKind::PlusQuarter) ++out.boundary_plus;
      else if (kind == BoundaryEdgeKind::MinusQuarter) ++out.boundary_minus;
      else ++out.boundary_other;
      continue;
    }
    OtherEdgeType why = OtherEdgeType::None;
    const EdgeKind kind = classify_edge_3d(mesh, topo, field, e, &why);
    if (kind == EdgeKind::Regular) continue;
    out.edges.push_back({e, kind, why});
    if (kind == EdgeKind::Valence3) ++out.valence3;
    else if (kind == EdgeKind::Valence5) ++out.valence5;
    else {
      ++out.other;
      ++out.other_by_type[static_cast<int>(why)];
    }
  }

  out.polylines = singular_polylines(topo, out.edges);
  return out;
}

}  // namespace skewframe
