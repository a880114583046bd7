// Boundary, sharp-feature and user constraints of 3D frame fields (Desobry et al.,
// Sec. 3 "boundary alignment" and sharp features; MATH.md sec. 5). Frames are the
// normals of the hexes' faces, so boundary tets fix directions to face normals.
//
// Feature detection from the feature angle:
//  - a boundary edge is a sharp feature edge when the angle between the normals of its
//    two boundary faces reaches the feature angle;
//  - a boundary vertex is a sharp corner when the normals of its boundary faces fall
//    into three or more clusters (greedy: each normal joins the nearest cluster whose
//    mean is within the feature angle, else starts a new one).
// Per tet, candidate directions in order of priority: the three most distinct cluster
// normals of each corner it touches (the triple of largest |det|; corners in vertex
// order), the two face normals of each sharp edge it contains, its own boundary normals
// (merged as vectors when closer than the feature angle, area-weighted). A corner or
// edge normal more than 0.5 deg off one of the tet's own boundary faces in that
// direction is replaced by that face's normal (so every face is held within 1 deg,
// also where a corner's faces twist). A candidate
// within the feature angle (at least 1 deg) of an accepted direction, as vectors, or on
// its line within 1 deg, is absorbed; one on its line within 9.5 deg (the faces of a
// wedge or slab too thin for a non-degenerate frame) is dropped; at most three are kept,
// and a third that is
// nearly coplanar with the first two (|det| < sin 5 deg) is dropped: boundary data
// never make a tet's constraints linearly dependent. Every candidate that is neither
// absorbed nor kept is counted in Constraints3D::dropped. Tets taking corner or sharp-edge
// normals have source Corner (a sharp feature), the others Boundary.
#include "skewframe/field/constraints_3d.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <map>
#include <unordered_map>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"  // detail::printable
#include "skewframe/field/frame_field_3d.h"

namespace skewframe {

namespace {
constexpr double kThinWedgeDeg = 9.5;
constexpr double kOwnFaceDeg = 0.5;
}  // namespace

int Constraints3D::fixed_directions() const {
  int n = 0;
  for (const auto& f : facets) n += f.count;
  return n;
}

int Constraints3D::constrained_facets() const {
  int n = 0;
  for (const auto& f : facets) n += f.count > 0;
  return n;
}

namespace {

// Angle in [0, pi] between two vectors.
double vec_angle(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

double abs_det(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::abs(a.normalized().dot(b.normalized().cross(c.normalized())));
}

struct Cluster {
  Vec3 sum = Vec3::Zero();
  Vec3 mean() const { return sum.normalized(); }
};

// Greedy clustering of unit vectors: each joins the nearest cluster whose mean is
// closer than `radius`, else starts a new one. Weights scale the contributions.
std::vector<Cluster> cluster_normals(const std::vector<Vec3>& n, const std::vector<double>& w, double radius) {
  std::vector<Cluster> cl;
  for (std::size_t i = 0; i < n.size(); ++i) {
    int best = -1;
    double best_angle = radius;
    for (std::size_t c = 0; c < cl.size(); ++c) {
      const double a = vec_angle(cl[c].mean(), n[i]);
      if (a < best_angle) { best_angle = a; best = static_cast<int>(c); }
    }
    if (best < 0) { cl.emplace_back(); best = static_cast<int>(cl.size()) - 1; }
    cl[best].sum += w[i] * n[i];
  }
  return cl;
}

// A constraint with no fixed direction and zeroed (not indeterminate) vectors.
FacetConstraint3D unconstrained() {
  FacetConstraint3D fc;
  fc.dir.fill(Vec3::Zero());
  return fc;
}

struct Candidate {
  Vec3 dir;
  bool feature;  // from a corner or a sharp edge
};

}  // namespace

Constraints3D boundary_constraints_3d(const TetMesh& mesh, const TetTopology& topo,
                                      const ConstraintOptions3D& opt) {
  Constraints3D C;
  const int nk = mesh.num_facets(), nv = mesh.num_vertices(), ne = static_cast<int>(topo.edges.size());
  C.facets.assign(nk, unconstrained());
  const double fa = deg2rad(opt.feature_angle_deg);
  const double sharp_angle = fa - 1e-9;
  const double merge_angle = std::max(fa - 1e-9, deg2rad(1.0));
  const double min_det = std::sin(deg2rad(5.0));
  const double same_line = deg2rad(1.0);
  // Two fixed directions closer than this as lines would make a degenerate frame (a pair
  // under 10 deg, analysis/frame_stats_3d.h): the faces of a wedge or slab thinner than
  // that. The first is kept and the other dropped. Just under 10 deg, so that a 10 deg
  // wedge keeps both of its normals.
  const double thin_line = deg2rad(kThinWedgeDeg);
  const int nb = static_cast<int>(topo.boundary_faces.size());

  std::vector<double> area(nb);
  for (int j = 0; j < nb; ++j) {
    const auto& t = topo.boundary_tri[j];
    area[j] = 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
  }

  // Boundary faces around each boundary edge and vertex.
  std::unordered_map<long long, int> edge_id;
  edge_id.reserve(std::size_t(ne));
  for (int e = 0; e < ne; ++e)
    if (topo.edge_boundary[e]) edge_id.emplace((long long)topo.edges[e][0] * nv + topo.edges[e][1], e);
  std::vector<std::vector<int>> edge_faces(ne), vertex_faces(nv);
  for (int j = 0; j < nb; ++j) {
    const auto& t = topo.boundary_tri[j];
    for (int i = 0; i < 3; ++i) {
      vertex_faces[t[i]].push_back(j);
      const int a = std::min(t[i], t[(i + 1) % 3]), b = std::max(t[i], t[(i + 1) % 3]);
      const auto it = edge_id.find((long long)a * nv + b);
      SKEWFRAME_CHECK(it != edge_id.end());
      edge_faces[it->second].push_back(j);
    }
  }

  // Candidates: the model's curves and points when the mesh has them (CAD features).
  std::vector<char> candidate_edge(ne, 1), candidate_vertex(nv, 1);
  std::vector<int> edge_curve(ne, -1);
  if (!mesh.line_hints.empty()) {
    C.from_cad = true;
    std::fill(candidate_edge.begin(), candidate_edge.end(), 0);
    std::fill(candidate_vertex.begin(), candidate_vertex.end(), mesh.corner_hints.empty() ? 1 : 0);
    for (std::size_t i = 0; i < mesh.line_hints.size(); ++i) {
      const auto& l = mesh.line_hints[i];
      const auto it = edge_id.find((long long)std::min(l[0], l[1]) * nv + std::max(l[0], l[1]));
      if (it == edge_id.end()) continue;
      candidate_edge[it->second] = 1;
      edge_curve[it->second] = mesh.line_hint_tags[i];
    }
    for (int v : mesh.corner_hints) candidate_vertex[v] = 1;
    // A curve inside one model surface (a seam, e.g. of a cylinder) separates nothing.
    if (mesh.surface_hint_tags.size() == mesh.surface_hints.size() && !mesh.surface_hints.empty()) {
      std::map<std::array<int, 3>, int> tag_of;
      for (std::size_t i = 0; i < mesh.surface_hints.size(); ++i) {
        std::array<int, 3> key = mesh.surface_hints[i];
        std::sort(key.begin(), key.end());
        tag_of.emplace(key, mesh.surface_hint_tags[i]);
      }
      std::vector<int> face_tag(nb, -1);
      for (int j = 0; j < nb; ++j) {
        std::array<int, 3> key = topo.boundary_tri[j];
        std::sort(key.begin(), key.end());
        const auto it = tag_of.find(key);
        if (it != tag_of.end()) face_tag[j] = it->second;
      }
      for (int e = 0; e < ne; ++e) {
        const auto& fs = edge_faces[e];
        if (!candidate_edge[e] || fs.size() != 2) continue;
        if (face_tag[fs[0]] >= 0 && face_tag[fs[0]] == face_tag[fs[1]]) candidate_edge[e] = 0;
      }
    }
  }

  // Sharp feature edges: the two boundary faces' normals (on a non-manifold boundary
  // edge, the most different pair).
  std::vector<std::array<Vec3, 2>> edge_normals(ne);
  for (int e = 0; e < ne; ++e) {
    const auto& fs = edge_faces[e];
    double best = -1;
    for (std::size_t p = 0; p < fs.size(); ++p) {
      for (std::size_t q = p + 1; q < fs.size(); ++q) {
        const double a = vec_angle(topo.boundary_normal[fs[p]], topo.boundary_normal[fs[q]]);
        if (a > best) {
          best = a;
          edge_normals[e] = {topo.boundary_normal[fs[p]], topo.boundary_normal[fs[q]]};
        }
      }
    }
    if (best >= sharp_angle && candidate_edge[e]) C.feature_edges.push_back(e);
  }
  if (C.from_cad) {
    std::vector<int> tags;
    for (int e : C.feature_edges) tags.push_back(edge_curve[e]);
    std::sort(tags.begin(), tags.end());
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    C.feature_curves = (!tags.empty() && tags.front() < 0) ? -1 : static_cast<int>(tags.size());
  }

  // Sharp corners and their three most distinct cluster normals.
  std::vector<std::array<Vec3, 3>> corner_normals;
  for (int v = 0; v < nv; ++v) {
    if (vertex_faces[v].size() < 3 || !candidate_vertex[v]) continue;
    std::vector<Vec3> n;
    std::vector<double> w;
    for (int j : vertex_faces[v]) { n.push_back(topo.boundary_normal[j]); w.push_back(area[j]); }
    const auto cl = cluster_normals(n, w, sharp_angle);
    if (cl.size() < 3) continue;
    std::array<Vec3, 3> best_triple{cl[0].mean(), cl[1].mean(), cl[2].mean()};
    double best = -1;
    for (std::size_t a = 0; a < cl.size(); ++a)
      for (std::size_t b = a + 1; b < cl.size(); ++b)
        for (std::size_t c = b + 1; c < cl.size(); ++c) {
          const double d = abs_det(cl[a].mean(), cl[b].mean(), cl[c].mean());
          if (d > best + 1e-12) { best = d; best_triple = {cl[a].mean(), cl[b].mean(), cl[c].mean()}; }
        }
    C.corner_vertices.push_back(v);
    corner_normals.push_back(best_triple);
  }

  // Per tet: the corners it touches (in vertex order), its sharp edges, its faces.
  std::vector<std::vector<int>> tet_corners(nk);
  {
    std::vector<int> corner_index(nv, -1);
    for (std::size_t c = 0; c < C.corner_vertices.size(); ++c) corner_index[C.corner_vertices[c]] = static_cast<int>(c);
    for (int k = 0; k < nk; ++k) {
      std::array<int, 4> vs = mesh.tets[k];
      std::sort(vs.begin(), vs.end());
      for (int v : vs)
        if (corner_index[v] >= 0) tet_corners[k].push_back(corner_index[v]);
    }
  }
  std::vector<std::vector<int>> tet_edges(nk), tet_bfaces(nk);
  for (int e : C.feature_edges)
    for (int k : topo.edge_tets[e]) tet_edges[k].push_back(e);
  for (int j = 0; j < nb; ++j) tet_bfaces[topo.face_tets[topo.boundary_faces[j]][0]].push_back(j);

  for (int k = 0; k < nk; ++k) {
    if (tet_corners[k].empty() && tet_edges[k].empty() && tet_bfaces[k].empty()) continue;
    std::vector<Candidate> cand;
    // A corner's cluster normal is the mean of every face of that cluster around the
    // vertex, and a sharp edge's normal may be the face of the tet across it: where the
    // tet has a boundary face of its own in that direction (within the feature angle, as
    // vectors) more than kOwnFaceDeg off it, it holds its own face's normal instead, so
    // that each of its faces is a frame direction within 1 deg (frame_stats_3d.h,
    // face_alignment_3d). Closer than that, the tets around the corner or edge keep one
    // shared direction. Each own face stands in for one candidate at most.
    std::vector<char> own_used(tet_bfaces[k].size(), 0);
    auto own_normal = [&](const Vec3& n) {
      int best = -1;
      double best_angle = merge_angle;
      for (std::size_t i = 0; i < tet_bfaces[k].size(); ++i) {
        const double a = vec_angle(topo.boundary_normal[tet_bfaces[k][i]], n);
        if (a < best_angle) { best_angle = a; best = static_cast<int>(i); }
      }
      if (best < 0 || own_used[best] || best_angle <= deg2rad(kOwnFaceDeg)) return n;
      own_used[best] = 1;
      return topo.boundary_normal[tet_bfaces[k][best]];
    };
    for (int c : tet_corners[k])
      for (const Vec3& n : corner_normals[c]) cand.push_back({own_normal(n), true});
    for (int e : tet_edges[k])
      for (const Vec3& n : edge_normals[e]) cand.push_back({own_normal(n), true});
    {
      // Own boundary normals, merged as vectors (faces turning less than the feature
      // angle), area-weighted. As vectors, not lines: the two faces of a wedge narrower
      // than the feature angle are nearly antiparallel, and both are kept.
      std::vector<Vec3> merged;
      for (int j : tet_bfaces[k]) {
        const Vec3 n = topo.boundary_normal[j] * area[j];
        bool done = false;
        for (Vec3& m : merged) {
          if (vec_angle(m, n) < merge_angle) {
            m += n;
            done = true;
            break;
          }
        }
        if (!done) merged.push_back(n);
      }
      for (const Vec3& m : merged) cand.push_back({m.normalized(), false});
    }
    auto& fc = C.facets[k];
    bool feature = false;
    for (const Candidate& c : cand) {
      // Absorbed by a kept direction: the same face orientation within the feature
      // angle (as vectors), or the same line within 1 deg (opposite faces of a slab).
      bool absorbed = false;
      double nearest_line = kPi;  // the smallest line angle to a kept direction
      for (int i = 0; i < fc.count; ++i) {
        absorbed = absorbed || vec_angle(fc.dir[i], c.dir) < merge_angle;
        nearest_line = std::min(nearest_line, line_angle_3d(fc.dir[i], c.dir));
      }
      if (absorbed || nearest_line < same_line) continue;
      if (nearest_line < thin_line) { C.dropped.add(k, "within 9.5 deg of a fixed line (a wedge or slab thinner than that)"); continue; }
      if (fc.count == 3) { C.dropped.add(k, "more than three distinct normals"); continue; }
      if (fc.count == 2 && abs_det(fc.dir[0], fc.dir[1], c.dir) < min_det) {
        C.dropped.add(k, "coplanar with two fixed directions");
        continue;
      }
      fc.dir[fc.count++] = c.dir.normalized();
      feature = feature || c.feature;
    }
    if (fc.count > 0) fc.source = feature ? ConstraintSource::Corner : ConstraintSource::Boundary;
  }
  return C;
}

void parse_user_constraints_3d(std::string_view text, const std::string& path, int nk, Constraints3D& C) {
  if (C.facets.empty()) C.facets.assign(nk, unconstrained());
  SKEWFRAME_CHECK(static_cast<int>(C.facets.size()) == nk);
  std::vector<char> seen(nk, 0);
  int lineno = 0;
  auto fail = [&](const std::string& what) {
    throw InputError(path + ": line " + std::to_string(lineno) + ": " + what);
  };
  using detail::printable;
  for (const std::vector<std::string>& tok : constraint_lines(text)) {
    ++lineno;
    if (tok.empty()) continue;
    const std::size_t numbers = tok.size() - 1;
    if (numbers != 3 && numbers != 6 && numbers != 9) {
      fail("expected 'facet_id x y z [x y z [x y z]]' (3, 6 or 9 numbers after the id, got " +
           std::to_string(numbers) + ")");
    }
    long long id = 0;
    std::size_t used = 0;
    try {
      id = std::stoll(tok[0], &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != tok[0].size()) fail("facet id '" + printable(tok[0]) + "' is not an integer");
    if (id < 0 || id >= nk) {
      fail("facet id " + printable(tok[0]) + " out of range (the mesh has " + std::to_string(nk) + " tets)");
    }
    const std::string tet = "tet " + std::to_string(id);
    if (seen[id]) fail(tet + " is constrained twice");
    seen[id] = 1;
    FacetConstraint3D fc = unconstrained();
    fc.source = ConstraintSource::User;
    std::array<double, 9> x{};
    for (std::size_t i = 0; i < numbers; ++i) {
      const std::string& s = tok[i + 1];
      try {
        x[i] = std::stod(s, &used);
      } catch (...) {
        used = 0;
      }
      if (used == 0 || used != s.size()) fail("'" + printable(s) + "' is not a number");
      if (!std::isfinite(x[i])) fail("'" + printable(s) + "' is not finite");
    }
    for (std::size_t d = 0; d < numbers / 3; ++d) {
      const Vec3 v(x[3 * d], x[3 * d + 1], x[3 * d + 2]);
      // Scaled first: the norm of (1e300, 1e300, 0) would overflow.
      const double scale = v.cwiseAbs().maxCoeff();
      if (!(scale > 0)) {
        fail("direction " + std::to_string(d + 1) + " of " + tet + " is the zero vector");
      }
      fc.dir[fc.count++] = (v / scale).normalized();
    }
    for (int a = 0; a < fc.count; ++a)
      for (int b = a + 1; b < fc.count; ++b)
        if (line_angle_3d(fc.dir[a], fc.dir[b]) < deg2rad(1.0)) {
          fail("directions " + std::to_string(a + 1) + " and " + std::to_string(b + 1) + " of " + tet +
               " are parallel (closer than 1 deg): linearly dependent");
        }
    if (fc.count == 3) {
      const double d = abs_det(fc.dir[0], fc.dir[1], fc.dir[2]);
      if (d < 1e-3) {
        std::ostringstream os;
        os << "the three directions of " << tet << " are linearly dependent (coplanar: |det| = " << d << ")";
        fail(os.str());
      }
    }
    C.facets[id] = fc;
  }
}

void apply_user_constraints_3d(const std::string& path, const TetMesh& mesh, Constraints3D& C) {
  parse_user_constraints_3d(read_constraints_file(path), path, mesh.num_facets(), C);
}

}  // namespace skewframe
