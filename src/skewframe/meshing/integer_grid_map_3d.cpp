// 3D integer-grid map (see integer_grid_map_3d.h for the method, papers and equations).
#include "skewframe/meshing/integer_grid_map_3d.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <queue>

#include "skewframe/core/errors.h"
#include "skewframe/meshing/greedy_rounding.h"

namespace skewframe {

namespace {

using Mat3 = Eigen::Matrix3d;
using SpMat = Eigen::SparseMatrix<double>;

int find_root(std::vector<int>& p, int x) {
  while (p[x] != x) { p[x] = p[p[x]]; x = p[x]; }
  return x;
}

int other_tet(const TetTopology& topo, int f, int t) {
  return topo.face_tets[f][0] == t ? topo.face_tets[f][1] : topo.face_tets[f][0];
}

// Tet t's terms of vol |grad f_c - J.row(c)|^2 (f linear on the tet): K = vol B B^T over
// its four corners, B the gradients of the barycentric coordinates, and for each
// coordinate c the right-hand side column vol B J.row(c)^T.
struct TetTerms {
  Eigen::Matrix4d K;
  Eigen::Matrix<double, 4, 3> rhs;
};
TetTerms tet_terms(const TetMesh& mesh, int t, const Mat3& J) {
  const Tet& k = mesh.tets[t];
  Mat3 E;
  for (int i = 0; i < 3; ++i) E.col(i) = mesh.vertices[k[i + 1]] - mesh.vertices[k[0]];
  const Mat3 Ei = E.inverse();
  Eigen::Matrix<double, 4, 3> B;
  B.row(1) = Ei.row(0);
  B.row(2) = Ei.row(1);
  B.row(3) = Ei.row(2);
  B.row(0) = -(B.row(1) + B.row(2) + B.row(3));
  const double vol = mesh.volume(t);
  TetTerms T;
  T.K = vol * B * B.transpose();
  for (int c = 0; c < 3; ++c) T.rhs.col(c) = vol * B * J.row(c).transpose();
  return T;
}

double tet_det(const std::array<Vec3, 4>& p) {
  Mat3 E;
  E.col(0) = p[1] - p[0];
  E.col(1) = p[2] - p[0];
  E.col(2) = p[3] - p[0];
  return E.determinant();
}

// Flipped (det < 0) and degenerate (|det| within 1e-9 of the mean |det|: a tet whose
// image collapses, e.g. three vertices on a straight singular line) parametric tets. A
// degenerate tet holds no lattice volume and does not fold the map; the extraction skips
// it and the checks of the hexes decide.
void classify_parametric_tets(GridMap3D& G) {
  G.flipped_tets = G.degenerate_tets = 0;
  G.flipped.clear();
  double mean = 0;
  for (const auto& p : G.f) mean += std::abs(tet_det(p));
  mean /= std::max<std::size_t>(1, G.f.size());
  for (std::size_t t = 0; t < G.f.size(); ++t) {
    const double d = tet_det(G.f[t]);
    if (std::abs(d) <= 1e-9 * mean) {
      ++G.degenerate_tets;
    } else if (d < 0) {
      ++G.flipped_tets;
      if (G.flipped.size() < 100) G.flipped.push_back(static_cast<int>(t));
    }
  }
}

// One coordinate's least-squares system over its unknown classes.
struct CoordinateSystem {
  int n = 0;                      // classes
  std::vector<int> cls;           // #V: class of each vertex
  SpMat H;                        // n x n normal matrix
  Eigen::VectorXd rhs;            // n
  std::vector<char> fixed;        // n
  Eigen::VectorXd value;          // n: current solution (fixed ones exact)
  double reg = 0;
};

void solve_coordinate(CoordinateSystem& S) {
  std::vector<int> free_id(S.n, -1);
  int nf = 0;
  for (int i = 0; i < S.n; ++i) if (!S.fixed[i]) free_id[i] = nf++;
  if (nf == 0) return;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(S.H.nonZeros());
  Eigen::VectorXd b(nf);
  for (int i = 0; i < S.n; ++i) if (free_id[i] >= 0) b[free_id[i]] = S.rhs[i];
  for (int c = 0; c < S.H.outerSize(); ++c) {
    for (SpMat::InnerIterator it(S.H, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (free_id[r] < 0) continue;
      if (free_id[c] >= 0) trip.emplace_back(free_id[r], free_id[c], it.value());
      else b[free_id[r]] -= it.value() * S.value[c];
    }
  }
  // The energy fixes the map up to a translation: while no class of this coordinate is
  // fixed, a tiny diagonal term picks one; afterwards the system is definite without it.
  if (nf == S.n) for (int i = 0; i < nf; ++i) trip.emplace_back(i, i, S.reg);
  SpMat A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<SpMat> ldlt(A);
  if (ldlt.info() != Eigen::Success) throw NumericalError("hex parametrization: the least-squares factorization failed");
  const Eigen::VectorXd x = ldlt.solve(b);
  if (!x.allFinite()) throw NumericalError("hex parametrization: the solve produced NaN or Inf");
  for (int i = 0; i < S.n; ++i) if (free_id[i] >= 0) S.value[i] = x[free_id[i]];
}

struct SingularEdgeHolonomy {
  int edge, tet;  // the edge, the first tet of its ring (the holonomy's chart)
  Mat3 acc;       // product of the matchings around the edge
};

// The map of a field with singular edges (or unmatched faces): the non-tree faces form
// the cut, pruned of faces that have an interior regular edge no other cut face shares
// (their matching is then the identity); unknowns per tet corner (merged across uncut
// faces) plus an integer translation per cut face; transitions x_0 = Q x_1 + T across the
// cut (Q = P^T for the matching F_1 P ~ F_0, since J_0 = P^T J_1); boundary faces on
// integer iso-surfaces; the vertices of singular edges integer in the two coordinates the
// holonomy turns (CubeCover Sec. 5); greedy rounding with augmented-Lagrangian solves as
// in the 2D map (integer_grid_map.cpp), the coordinates being coupled by the transitions.
void cut_map(const TetMesh& mesh, const TetTopology& topo, const std::vector<Mat3>& F, const std::vector<int>& match,
             const std::vector<char>& tree_face, const std::vector<SingularEdgeHolonomy>& holonomy, double H, GridMap3D& G) {
  const int nk = mesh.num_facets();
  const int nfaces = static_cast<int>(topo.faces.size()), nedges = static_cast<int>(topo.edges.size());
  const auto& group = chiral_octahedral_group();
  auto local = [&](int k, int v) {
    for (int i = 0; i < 4; ++i) if (mesh.tets[k][i] == v) return i;
    return -1;
  };
  // 1. Cut faces: the interior faces not in the combing tree, pruned: a face is removable
  // when one of its edges is interior, regular and lies on no other cut face.
  std::vector<char> cut(nfaces, 0), singular_edge(nedges, 0);
  for (int e : G.singular_edges) singular_edge[e] = 1;
  for (int f : topo.pairs) cut[f] = !tree_face[f];
  // Edge -> faces around it (through the tets of its ring).
  std::map<std::pair<int, int>, int> edge_id;
  for (int e = 0; e < nedges; ++e) edge_id[{topo.edges[e][0], topo.edges[e][1]}] = e;
  std::vector<std::array<int, 3>> face_edges(nfaces);
  std::vector<std::vector<int>> edge_faces(nedges);
  for (int f = 0; f < nfaces; ++f) {
    const Tri& t = topo.faces[f];
    for (int i = 0; i < 3; ++i) {
      const int a = std::min(t[i], t[(i + 1) % 3]), b = std::max(t[i], t[(i + 1) % 3]);
      const int e = edge_id.at({a, b});
      face_edges[f][i] = e;
      edge_faces[e].push_back(f);
    }
  }
  std::vector<int> cut_degree(nedges, 0);
  for (int f = 0; f < nfaces; ++f) if (cut[f]) for (int e : face_edges[f]) ++cut_degree[e];
  auto removable_edge = [&](int e) { return !topo.edge_boundary[e] && !singular_edge[e] && cut_degree[e] == 1; };
  std::vector<int> stack;
  for (int e = 0; e < nedges; ++e) if (removable_edge(e)) stack.push_back(e);
  while (!stack.empty()) {
    const int e = stack.back();
    stack.pop_back();
    if (!removable_edge(e)) continue;
    for (int f : edge_faces[e]) {
      if (!cut[f]) continue;
      if (match[f] != 0) break;  // not removable after all (inconsistent matchings)
      cut[f] = 0;
      for (int e2 : face_edges[f]) {
        --cut_degree[e2];
        if (removable_edge(e2)) stack.push_back(e2);
      }
      break;
    }
  }
  // 2. Corner unknowns: (tet, local vertex) merged across uncut interior faces.
  std::vector<int> parent(4 * nk);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> cut_list;
  for (int f : topo.pairs) {
    if (cut[f]) { cut_list.push_back(f); continue; }
    const int k0 = topo.face_tets[f][0], k1 = topo.face_tets[f][1];
    for (int p : topo.faces[f]) {
      const int a = find_root(parent, 4 * k0 + local(k0, p)), b = find_root(parent, 4 * k1 + local(k1, p));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  G.cut_faces = static_cast<int>(cut_list.size());
  std::vector<int> wedge(4 * nk), root_id(4 * nk, -1);
  int nw = 0;
  for (int c = 0; c < 4 * nk; ++c) {
    const int r = find_root(parent, c);
    if (root_id[r] < 0) root_id[r] = nw++;
    wedge[c] = root_id[r];
  }
  auto var = [&](int k, int p, int coord) { return 3 * wedge[4 * k + local(k, p)] + coord; };
  const int n = 3 * nw + 3 * static_cast<int>(cut_list.size());

  // 3. Energy.
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd Atb = Eigen::VectorXd::Zero(n);
  for (int t = 0; t < nk; ++t) {
    const TetTerms T = tet_terms(mesh, t, F[t].transpose() / H);
    for (int c = 0; c < 3; ++c) {
      for (int i = 0; i < 4; ++i) {
        const int vi = 3 * wedge[4 * t + i] + c;
        Atb[vi] += T.rhs(i, c);
        for (int j = 0; j < 4; ++j) trip.emplace_back(vi, 3 * wedge[4 * t + j] + c, T.K(i, j));
      }
    }
  }
  SpMat Hm(n, n);
  Hm.setFromTriplets(trip.begin(), trip.end());
  double mean_diag = 0;
  for (int i = 0; i < n; ++i) mean_diag += Hm.coeff(i, i);
  mean_diag = std::max(mean_diag / std::max(n, 1), 1e-300);

  // 4. Constraints and integer candidates.
  std::vector<LinearRow> rows;
  std::vector<int> candidates, group_of(n, 9);  // 0 singular, 2 boundary, 3 translation
  G.face_matching.assign(nfaces, 0);
  G.face_translation.assign(nfaces, Vec3::Zero());
  for (std::size_t ci = 0; ci < cut_list.size(); ++ci) {
    const int f = cut_list[ci];
    const int k0 = topo.face_tets[f][0], k1 = topo.face_tets[f][1];
    const Mat3 Q = group[match[f]].transpose();
    const int tv = 3 * nw + 3 * static_cast<int>(ci);
    for (int p : topo.faces[f])
      for (int r = 0; r < 3; ++r) {
        LinearRow row;  // x0_r - sum_c Q_rc x1_c - T_r = 0
        row.terms.push_back({var(k0, p, r), 1.0});
        for (int c = 0; c < 3; ++c) if (Q(r, c) != 0) row.terms.push_back({var(k1, p, c), -Q(r, c)});
        row.terms.push_back({tv + r, -1.0});
        rows.push_back(row);
      }
    for (int r = 0; r < 3; ++r) { candidates.push_back(tv + r); group_of[tv + r] = 3; }
  }
  G.boundary_coordinate.resize(topo.boundary_faces.size());
  for (std::size_t j = 0; j < topo.boundary_faces.size(); ++j) {
    const int f = topo.boundary_faces[j];
    const int t = topo.face_tets[f][0];
    int c = 0;
    double best = -1;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(F[t].col(k).dot(topo.boundary_normal[j]));
      if (d > best) { best = d; c = k; }
    }
    G.boundary_coordinate[j] = c;
    const Tri& tri = topo.faces[f];
    for (int i = 1; i < 3; ++i) rows.push_back({{{var(t, tri[i], c), 1.0}, {var(t, tri[0], c), -1.0}}, 0.0});
    const int v0 = var(t, tri[0], c);
    candidates.push_back(v0);
    group_of[v0] = std::min(group_of[v0], 2);
  }
  for (const auto& h : holonomy) {
    if (h.tet < 0) continue;
    int axis = -1;
    for (int c = 0; c < 3; ++c) if (std::abs(h.acc(c, c) - 1) < 1e-9) axis = c;
    // The edge runs along the axis of its holonomy: the other two coordinates are equal
    // at both ends (and integer).
    const Seg& ed = topo.edges[h.edge];
    for (int c = 0; c < 3; ++c) {
      if (c == axis) continue;
      if (axis >= 0) rows.push_back({{{var(h.tet, ed[0], c), 1.0}, {var(h.tet, ed[1], c), -1.0}}, 0.0});
      for (int p : ed) {
        const int v = var(h.tet, p, c);
        candidates.push_back(v);
        group_of[v] = 0;
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  G.patches = static_cast<int>(candidates.size());

  // 5. Greedy rounding with augmented-Lagrangian solves.
  ConstrainedSolve constrained(Hm, Atb, 1e8 * mean_diag, 1e-9 * mean_diag, 6, "hex parametrization");
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<char> fixed(n, 0);
  double residual = 0;
  auto solve = [&]() { residual = constrained(rows, x); };
  auto corner = [&](int t, int i) { const int w = wedge[4 * t + i]; return Vec3(x[3 * w], x[3 * w + 1], x[3 * w + 2]); };
  auto count_flips = [&]() {
    int flips = 0;
    for (int t = 0; t < nk; ++t) if (tet_det({corner(t, 0), corner(t, 1), corner(t, 2), corner(t, 3)}) <= 0) ++flips;
    return flips;
  };
  // Batches of 2% of the candidates (rounded one at a time, a 14k-tet CAD part with 108
  // singular edges took more than 300 s per size).
  const int batch = std::max(1, static_cast<int>(candidates.size()) / 50);
  G.rounding_steps += greedy_round(x, candidates, group_of, fixed, rows, [&] {
    solve();
    return residual;
  }, count_flips, batch);
  G.max_constraint_residual = residual;
  for (int j : candidates) if (std::abs(x[j] - std::round(x[j])) < 1e-6) x[j] = std::round(x[j]);
  for (std::size_t ci = 0; ci < cut_list.size(); ++ci) {
    const int f = cut_list[ci];
    G.face_matching[f] = match[f] == 0 ? 0 : static_cast<int>(std::find_if(group.begin(), group.end(), [&](const Mat3& P) {
                                                return (P - group[match[f]].transpose()).norm() < 1e-12;
                                              }) - group.begin());
    for (int r = 0; r < 3; ++r) G.face_translation[f][r] = std::round(x[3 * nw + 3 * ci + r]);
  }
  // 6. Per-corner coordinates, snapped to integers within 1e-6.
  G.f.resize(nk);
  G.flipped_tets = 0;
  G.flipped.clear();
  for (int t = 0; t < nk; ++t) {
    for (int i = 0; i < 4; ++i) {
      Vec3 c = corner(t, i);
      for (int r = 0; r < 3; ++r) if (std::abs(c[r] - std::round(c[r])) < 1e-6) c[r] = std::round(c[r]);
      G.f[t][i] = c;
    }
  }
  classify_parametric_tets(G);
  if (G.max_constraint_residual > 1e-6) {
    G.failure = "the cut parametrization does not satisfy its constraints (residual " + std::to_string(G.max_constraint_residual) + ")";
    return;
  }
  G.cut = true;
  G.ok = true;
}

}  // namespace

const std::vector<Mat3>& chiral_octahedral_group() {
  static const std::vector<Mat3> group = [] {
    std::vector<Mat3> g;
    std::array<int, 3> perm = {0, 1, 2};
    do {
      for (int s = 0; s < 8; ++s) {
        Mat3 P = Mat3::Zero();
        for (int c = 0; c < 3; ++c) P(perm[c], c) = (s >> c) & 1 ? -1.0 : 1.0;
        if (P.determinant() > 0) g.push_back(P);
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    return g;  // 24 elements; element 0 is the identity
  }();
  return group;
}

int best_matching_3d(const Mat3& A, const Mat3& B) {
  const auto& G = chiral_octahedral_group();
  // |B P - A|^2 = |B|^2 + |A|^2 - 2 tr(A^T B P): maximise the trace term.
  const Mat3 M = A.transpose() * B;
  int best = 0;
  double bv = -1e300;
  for (int i = 0; i < static_cast<int>(G.size()); ++i) {
    const double v = (M * G[i]).trace();
    if (v > bv + 1e-12) { bv = v; best = i; }
  }
  return best;
}

GridMap3D integer_grid_map_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                              const GridMapOptions3D& opt) {
  if (!(opt.edge_length > 0) || !std::isfinite(opt.edge_length)) throw UsageError("the hex edge length must be a positive number");
  const int nk = mesh.num_facets(), nv = mesh.num_vertices();
  SKEWFRAME_CHECK(field.size() == nk);
  const double H = opt.edge_length;
  const auto& group = chiral_octahedral_group();
  GridMap3D G;

  // 1. Right-handed frames, combed along a dual BFS tree.
  std::vector<Mat3> F(nk);
  for (int t = 0; t < nk; ++t) {
    for (int c = 0; c < 3; ++c) F[t].col(c) = field.dirs[t][c].normalized();
    if (F[t].determinant() < 0) F[t].col(2) = -F[t].col(2);
    if (!(F[t].determinant() > 1e-3)) {
      const Vec3 c = mesh.centroid(t);
      char msg[200];
      std::snprintf(msg, sizeof msg, "tet %d near (%.4g, %.4g, %.4g) has a degenerate frame (coplanar directions): no hex mesh can follow it",
                    t, c.x(), c.y(), c.z());
      G.failure = msg;
      return G;
    }
  }
  std::vector<char> visited(nk, 0), tree_face(topo.faces.size(), 0);
  for (int root = 0; root < nk; ++root) {
    if (visited[root]) continue;
    std::queue<int> q;
    q.push(root);
    visited[root] = 1;
    while (!q.empty()) {
      const int t = q.front();
      q.pop();
      for (int i = 0; i < 4; ++i) {
        const int f = topo.tet_faces[t][i];
        const int o = other_tet(topo, f, t);
        if (o < 0 || visited[o]) continue;
        visited[o] = 1;
        tree_face[f] = 1;
        F[o] = F[o] * group[best_matching_3d(F[t], F[o])];
        q.push(o);
      }
    }
  }
  G.frame = F;

  // 2. Face matchings (F_{k1} P ~ F_{k0}) and edge holonomies.
  std::vector<int> match(topo.faces.size(), 0);
  for (int f : topo.pairs) {
    match[f] = best_matching_3d(F[topo.face_tets[f][0]], F[topo.face_tets[f][1]]);
    if (match[f] != 0) ++G.unmatched_faces;
  }
  if (G.unmatched_faces > 0) {
    std::vector<SingularEdgeHolonomy> holonomy;
    for (std::size_t e = 0; e < topo.edges.size(); ++e) {
      if (topo.edge_boundary[e]) continue;
      const auto& ring = topo.edge_tets[e];
      Mat3 acc = Mat3::Identity();
      for (std::size_t i = 0; i < ring.size(); ++i) {
        const int a = ring[i], b = ring[(i + 1) % ring.size()];
        int face = -1;
        for (int j = 0; j < 4; ++j) if (other_tet(topo, topo.tet_faces[a][j], a) == b) face = topo.tet_faces[a][j];
        if (face < 0) continue;
        const Mat3& P = group[match[face]];
        acc = (topo.face_tets[face][0] == a ? P : Mat3(P.transpose())) * acc;  // F_a ~ F_b P_ab
      }
      if ((acc - Mat3::Identity()).norm() > 1e-9) {
        G.singular_edges.push_back(static_cast<int>(e));
        holonomy.push_back({static_cast<int>(e), ring.empty() ? -1 : ring[0], acc});
      }
    }
    if (opt.allow_cuts) {
      cut_map(mesh, topo, F, match, tree_face, holonomy, H, G);
      if (G.ok) return G;
    }
    char msg[300];
    if (!G.singular_edges.empty()) {
      const auto& ed = topo.edges[G.singular_edges[0]];
      const Vec3 p = 0.5 * (mesh.vertices[ed[0]] + mesh.vertices[ed[1]]);
      std::snprintf(msg, sizeof msg,
                    "the field has %zu singular edges (e.g. near (%.4g, %.4g, %.4g)) and no cut map was made",
                    G.singular_edges.size(), p.x(), p.y(), p.z());
    } else {
      std::snprintf(msg, sizeof msg,
                    "%d faces do not match after combing the frames although no edge is singular, and no cut map was made",
                    G.unmatched_faces);
    }
    G.failure = G.failure.empty() ? std::string(msg) : G.failure;
    return G;
  }

  // 3. Boundary patches: (vertex, coordinate) classes.
  std::vector<int> parent(3 * nv);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> constrained(3 * nv, 0);
  G.boundary_coordinate.resize(topo.boundary_faces.size());
  for (std::size_t j = 0; j < topo.boundary_faces.size(); ++j) {
    const int f = topo.boundary_faces[j];
    const int t = topo.face_tets[f][0];
    const Vec3& n = topo.boundary_normal[j];
    int c = 0;
    double best = -1;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(F[t].col(k).dot(n));
      if (d > best) { best = d; c = k; }
    }
    G.boundary_coordinate[j] = c;
    const Tri& tri = topo.faces[f];
    for (int v : tri) constrained[3 * v + c] = 1;
    for (int i = 1; i < 3; ++i) {
      const int a = find_root(parent, 3 * tri[0] + c), b = find_root(parent, 3 * tri[i] + c);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  for (int x = 0; x < 3 * nv; ++x) if (constrained[x]) constrained[find_root(parent, x)] = 1;
  std::array<CoordinateSystem, 3> S;
  std::vector<std::pair<int, int>> candidates;  // (coordinate, class)
  for (int c = 0; c < 3; ++c) {
    std::vector<int> id(3 * nv, -1);
    S[c].cls.resize(nv);
    for (int v = 0; v < nv; ++v) {
      const int r = find_root(parent, 3 * v + c);
      if (id[r] < 0) {
        id[r] = S[c].n++;
        if (constrained[r]) candidates.push_back({c, id[r]});
      }
      S[c].cls[v] = id[r];
    }
    S[c].fixed.assign(S[c].n, 0);
    S[c].value = Eigen::VectorXd::Zero(S[c].n);
    S[c].rhs = Eigen::VectorXd::Zero(S[c].n);
  }
  G.patches = static_cast<int>(candidates.size());

  // 4. Energy sum_t vol |grad f - J_t|^2, one system per coordinate (the energy and the
  // constraints do not couple coordinates).
  std::array<std::vector<Eigen::Triplet<double>>, 3> trip;
  for (int t = 0; t < nk; ++t) {
    const Tet& k = mesh.tets[t];
    const TetTerms T = tet_terms(mesh, t, F[t].transpose() / H);
    for (int c = 0; c < 3; ++c) {
      for (int i = 0; i < 4; ++i) {
        const int ci = S[c].cls[k[i]];
        S[c].rhs[ci] += T.rhs(i, c);
        for (int j = 0; j < 4; ++j) trip[c].emplace_back(ci, S[c].cls[k[j]], T.K(i, j));
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    S[c].H.resize(S[c].n, S[c].n);
    S[c].H.setFromTriplets(trip[c].begin(), trip[c].end());
    double mean_diag = 0;
    for (int i = 0; i < S[c].n; ++i) mean_diag += S[c].H.coeff(i, i);
    S[c].reg = 1e-9 * std::max(mean_diag / std::max(S[c].n, 1), 1e-300);
    trip[c].clear();
    solve_coordinate(S[c]);
  }

  auto corner = [&](int t, int i) {
    const int v = mesh.tets[t][i];
    return Vec3(S[0].value[S[0].cls[v]], S[1].value[S[1].cls[v]], S[2].value[S[2].cls[v]]);
  };
  auto count_flips = [&]() {
    int flips = 0;
    for (int t = 0; t < nk; ++t) {
      if (tet_det({corner(t, 0), corner(t, 1), corner(t, 2), corner(t, 3)}) <= 0) ++flips;
    }
    return flips;
  };

  // 5. Greedy rounding of the patch unknowns.
  int flips = count_flips();
  for (;;) {
    int best = -1;
    double bd = 1e300;
    for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
      const auto [c, k] = candidates[i];
      if (S[c].fixed[k]) continue;
      const double d = std::abs(S[c].value[k] - std::round(S[c].value[k]));
      if (d < bd) { bd = d; best = i; }
    }
    if (best < 0) break;
    const auto [c, k] = candidates[best];
    const double x = S[c].value[k];
    const double near = std::round(x), other = x > near ? near + 1 : near - 1;
    const Eigen::VectorXd before = S[c].value;
    S[c].fixed[k] = 1;
    S[c].value[k] = near;
    solve_coordinate(S[c]);
    int f_near = count_flips();
    if (f_near > flips) {
      const Eigen::VectorXd v_near = S[c].value;
      S[c].value = before;
      S[c].value[k] = other;
      solve_coordinate(S[c]);
      const int f_other = count_flips();
      if (f_other < f_near) f_near = f_other;
      else S[c].value = v_near;
    }
    flips = f_near;
    ++G.rounding_steps;
  }

  // 6. Per-corner coordinates, flips and the constraint residual.
  G.f.resize(nk);
  for (int t = 0; t < nk; ++t)
    for (int i = 0; i < 4; ++i) G.f[t][i] = corner(t, i);
  classify_parametric_tets(G);
  for (int v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) {
      if (!constrained[find_root(parent, 3 * v + c)]) continue;
      const double x = S[c].value[S[c].cls[v]];
      G.max_constraint_residual = std::max(G.max_constraint_residual, std::abs(x - std::round(x)));
    }
  G.ok = true;
  return G;
}

}  // namespace skewframe
