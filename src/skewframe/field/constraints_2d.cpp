// Boundary, sharp-corner and user constraints of 2D frame fields (Desobry et al.,
// Sec. 2.4 "boundary alignment" and "sharp features"; MATH.md sec. 5), in each facet's
// tangent basis; on curved surfaces also the sharp or CAD feature curves (MATH.md sec. 9).
#include "skewframe/field/constraints_2d.h"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"  // detail::printable

namespace skewframe {

int Constraints2D::fixed_directions() const {
  int n = 0;
  for (const auto& f : facets) n += f.count;
  return n;
}

int Constraints2D::constrained_facets() const {
  int n = 0;
  for (const auto& f : facets) n += f.count > 0;
  return n;
}

namespace {

// Signed turning angle at b of the polyline a -> b -> c, in (-pi, pi].
double turning(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 t1 = b - a, t2 = c - b;
  return std::atan2(t1.x() * t2.y() - t1.y() * t2.x(), t1.dot(t2));
}

// Angle in [0, pi/2] between two lines.
double line_gap(const Vec2& a, const Vec2& b) {
  const double c = std::abs(a.normalized().dot(b.normalized()));
  return std::acos(std::min(1.0, c));
}

// Turning angle of the boundary at loop[i]: planar, of the polyline; on a surface, pi
// minus the interior angle of the vertex's fan (the discrete geodesic curvature).
double boundary_turning(const TriMesh2D& mesh, const TriTopology& topo, const std::vector<int>& loop, int i) {
  const int n = static_cast<int>(loop.size());
  if (!mesh.is_surface()) {
    return turning(mesh.vertices[loop[(i + n - 1) % n]], mesh.vertices[loop[i]], mesh.vertices[loop[(i + 1) % n]]);
  }
  const int v = loop[i];
  double inner = 0;
  for (int t : topo.vertex_tris[v]) {
    const auto& f = mesh.triangles[t];
    inner += mesh.corner_angle(t, f[0] == v ? 0 : f[1] == v ? 1 : 2);
  }
  return kPi - inner;
}

}  // namespace

std::vector<int> feature_edges_2d(const TriMesh2D& mesh, const TriTopology& topo, const ConstraintOptions2D& opt) {
  std::vector<int> out;
  if (!mesh.is_surface()) return out;
  if (!mesh.line_hints.empty()) {
    std::vector<char> hinted(topo.edges.size(), 0);
    std::map<std::pair<int, int>, int> id;
    for (int e = 0; e < static_cast<int>(topo.edges.size()); ++e) id[{topo.edges[e][0], topo.edges[e][1]}] = e;
    for (const auto& l : mesh.line_hints) {
      const auto it = id.find(std::minmax(l[0], l[1]));
      if (it == id.end() || topo.is_boundary_edge(it->second)) continue;
      // A curve inside one model surface (the seam of a sphere or a cylinder) separates
      // nothing: the same rule as in 3D (constraints_3d.cpp).
      const auto& ts = topo.edge_tris[it->second];
      if (!mesh.triangle_tags.empty() && mesh.triangle_tags[ts[0]] == mesh.triangle_tags[ts[1]]) continue;
      hinted[it->second] = 1;
    }
    for (int e = 0; e < static_cast<int>(topo.edges.size()); ++e)
      if (hinted[e]) out.push_back(e);
    return out;
  }
  const double c = std::cos(deg2rad(opt.feature_angle_deg));
  for (int e : topo.pairs) {
    const Vec3 a = mesh.basis[topo.edge_tris[e][0]].n, b = mesh.basis[topo.edge_tris[e][1]].n;
    if (a.dot(b) <= c + 1e-12) out.push_back(e);
  }
  return out;
}

namespace {

// Position of v in triangle f.
int corner_of(const Tri& f, int v) { return f[0] == v ? 0 : f[1] == v ? 1 : 2; }

// The vertices at which feature curves (edges marked in `curve`, boundary edges count
// too) meet or turn sharply: three or more curve edges, or two with at least one a
// feature edge turning by at least the feature angle (inside a uniformly turning run,
// at least max(2 x feature angle, 60 deg), as on boundaries). CAD input: only the
// model's points are candidates.
std::vector<int> feature_corners(const TriMesh2D& mesh, const TriTopology& topo, const std::vector<char>& feature,
                                 const ConstraintOptions2D& opt) {
  const int nv = mesh.num_vertices();
  std::vector<std::vector<int>> at(nv);
  bool any = false;
  for (int e = 0; e < static_cast<int>(topo.edges.size()); ++e) {
    if (!feature[e] && !topo.is_boundary_edge(e)) continue;
    at[topo.edges[e][0]].push_back(e);
    at[topo.edges[e][1]].push_back(e);
    any = any || feature[e];
  }
  std::vector<int> corners;
  if (!any) return corners;
  std::vector<char> hinted(nv, 0);
  for (int v : mesh.corner_hints) hinted[v] = 1;
  const bool cad = !mesh.corner_hints.empty();
  const double fa = deg2rad(opt.feature_angle_deg), run_threshold = std::max(2 * fa, deg2rad(60.0));
  // Turning of the curve through v along edges e and g (pi minus the angle between them).
  auto other = [&](int e, int v) { return topo.edges[e][0] == v ? topo.edges[e][1] : topo.edges[e][0]; };
  auto turn = [&](int v, int e, int g) {
    const Vec3 a = mesh.points[other(e, v)] - mesh.points[v], b = mesh.points[other(g, v)] - mesh.points[v];
    return kPi - std::atan2(a.cross(b).norm(), a.dot(b));
  };
  // Turning at the far end of e from v (0 unless the curve goes on there with two edges).
  auto far_turn = [&](int v, int e) {
    const int w = other(e, v);
    if (at[w].size() != 2) return 0.0;
    return turn(w, at[w][0], at[w][1]);
  };
  for (int v = 0; v < nv; ++v) {
    const auto& es = at[v];
    bool has_feature = false;
    for (int e : es) has_feature = has_feature || feature[e];
    if (!has_feature || es.size() < 2) continue;
    if (cad && !hinted[v]) continue;
    if (es.size() >= 3) { corners.push_back(v); continue; }
    const double a = turn(v, es[0], es[1]);
    if (a < fa - 1e-9) continue;
    const double p = far_turn(v, es[0]), q = far_turn(v, es[1]);
    const bool uniform_run = !cad && p >= 0.5 * a && q >= 0.5 * a;
    if (uniform_run && a < run_threshold - 1e-9) continue;
    corners.push_back(v);
  }
  return corners;
}

}  // namespace

std::vector<int> detect_corners_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                   const ConstraintOptions2D& opt) {
  const double fa = deg2rad(opt.feature_angle_deg);
  const double run_threshold = std::max(2 * fa, deg2rad(60.0));
  std::vector<int> corners;
  std::vector<char> hinted(mesh.num_vertices(), 0);
  for (int v : mesh.corner_hints) hinted[v] = 1;
  const bool cad = !mesh.corner_hints.empty();
  for (const auto& loop : topo.boundary_loops) {
    const int n = static_cast<int>(loop.size());
    std::vector<double> th(n);
    for (int i = 0; i < n; ++i) th[i] = boundary_turning(mesh, topo, loop, i);
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(th[i]);
      if (cad) {
        // The actual turning between the two model curves: each chord next to v is
        // turned toward the curve's tangent at v by half the turning at its other end
        // (exact for circular arcs; nothing for straight curves or one-chord curves).
        if (!hinted[loop[i]]) continue;
        const int ip = (i + n - 1) % n, in = (i + 1) % n;
        const double actual = th[i] - (hinted[loop[ip]] ? 0.0 : 0.5 * th[ip]) - (hinted[loop[in]] ? 0.0 : 0.5 * th[in]);
        if (std::abs(actual) >= fa - 1e-9) corners.push_back(loop[i]);
        continue;
      }
      if (a < fa - 1e-9) continue;
      const double p = th[(i + n - 1) % n], q = th[(i + 1) % n];
      const bool uniform_run = p * th[i] > 0 && q * th[i] > 0 && std::abs(p) >= 0.5 * a &&
                               std::abs(q) >= 0.5 * a;
      if (uniform_run && a < run_threshold - 1e-9) continue;
      corners.push_back(loop[i]);
    }
  }
  return corners;
}

// Corner sectors of a surface narrower than this hold one direction: a cusp. Below the
// 10 deg under which analysis/frame_stats_2d.h calls a frame degenerate, because a CAD
// corner of 10 deg measures a little under 10 on its mesh (the acute line n13o: 9.99
// deg), and holding both of its lines is what lets a quad mesh follow it (at its file's
// size its surface map folded 116 triangles with one line held, none with both; at some
// other sizes a cone beside the corner still folds it, docs/quad-meshing.md). Such a
// corner's frames are then counted as degenerate, which they are.
constexpr double kCuspSectorDeg = 8.0;

Constraints2D boundary_constraints_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                      const ConstraintOptions2D& opt) {
  Constraints2D C;
  C.facets.assign(mesh.num_facets(), {});
  const double fa = deg2rad(opt.feature_angle_deg);
  // Boundary edges: tangent along the loop direction (domain on the left).
  std::vector<std::vector<Vec2>> tangents(mesh.num_facets());
  for (int e : topo.boundary_edges) {
    const int t = topo.edge_tris[e][0];
    const auto& f = mesh.triangles[t];
    int k = 0;
    while (topo.tri_edges[t][k] != e) ++k;
    tangents[t].push_back(mesh.tangent(t, f[k], f[(k + 1) % 3]).normalized());
  }
  // Feature edges (surfaces): both triangles take the edge's tangent, signed like the
  // triangle's first tangent so that nearly parallel ones merge below.
  const std::vector<int> features = feature_edges_2d(mesh, topo, opt);
  std::vector<char> is_feature(topo.edges.size(), 0);
  for (int e : features) {
    is_feature[e] = 1;
    for (int t : topo.edge_tris[e]) {
      Vec2 d = mesh.tangent(t, topo.edges[e][0], topo.edges[e][1]).normalized();
      if (!tangents[t].empty() && d.dot(tangents[t][0]) < 0) d = -d;
      tangents[t].push_back(d);
    }
  }
  C.feature_edges = features;
  std::vector<int> third_tangent;  // triangles with a tangent left over (if not at a corner)
  for (int t = 0; t < mesh.num_facets(); ++t) {
    auto& ts = tangents[t];
    if (ts.empty()) continue;
    // Merge tangents that turn by less than the feature angle (one smooth boundary).
    std::vector<Vec2> merged;
    for (const Vec2& d : ts) {
      bool done = false;
      for (Vec2& m : merged) {
        if (std::acos(std::clamp(m.normalized().dot(d), -1.0, 1.0)) < fa) {
          m += d;
          done = true;
          break;
        }
      }
      if (!done) merged.push_back(d);
    }
    auto& fc = C.facets[t];
    fc.source = ConstraintSource::Boundary;  // a feature curve counts as boundary
    fc.count = 0;
    for (const Vec2& m : merged) {
      bool same = false;
      for (int i = 0; i < fc.count; ++i) same = same || line_gap(fc.dir[i], m) < deg2rad(1.0);
      if (same) continue;
      if (fc.count == 2) { third_tangent.push_back(t); continue; }
      fc.dir[fc.count++] = m.normalized();
    }
  }
  // Sharp corners: every incident triangle takes both corner tangents.
  C.corner_vertices = detect_corners_2d(mesh, topo, opt);
  C.from_cad = !mesh.corner_hints.empty();
  const std::vector<int> fcorners = feature_corners(mesh, topo, is_feature, opt);
  std::vector<char> taken(mesh.num_facets(), 0);
  // Planar domains: the corner's two boundary edges, whose tangents are the same in
  // every triangle's basis (surfaces: the fan sectors below).
  for (const auto& loop : topo.boundary_loops) {
    if (mesh.is_surface()) break;
    const int n = static_cast<int>(loop.size());
    for (int i = 0; i < n; ++i) {
      const int v = loop[i];
      if (std::find(C.corner_vertices.begin(), C.corner_vertices.end(), v) == C.corner_vertices.end()) continue;
      for (int t : topo.vertex_tris[v]) {
        const Vec2 t_in = mesh.tangent(t, loop[(i + n - 1) % n], v).normalized();
        const Vec2 t_out = mesh.tangent(t, v, loop[(i + 1) % n]).normalized();
        auto& fc = C.facets[t];
        if (taken[t]) {
          // A triangle at two corners keeps the first one's tangents; the second's that
          // are not on those lines cannot be held (a frame has two directions).
          for (const Vec2& d : {t_in, t_out}) {
            bool held = false;
            for (int k = 0; k < fc.count; ++k) held = held || line_gap(fc.dir[k], d) < deg2rad(1.0);
            if (!held && fc.count < 2) fc.dir[fc.count++] = d;
            else if (!held) C.dropped.add(t, "a triangle at two corners");
          }
          continue;
        }
        taken[t] = 1;
        fc.source = ConstraintSource::Corner;
        fc.dir[0] = t_in;
        fc.count = 1;
        if (line_gap(t_in, t_out) >= deg2rad(1.0)) fc.dir[fc.count++] = t_out;
      }
    }
  }
  // Corners of a surface (boundary and feature corners): the fan around the vertex is cut
  // into sectors by the curve edges (feature and boundary) at it; each triangle takes the
  // two curve edges that bound its sector, carried into its basis by the connection
  // angles along the sector (the sector unfolded).
  for (int v : fcorners) {
    if (std::find(C.corner_vertices.begin(), C.corner_vertices.end(), v) == C.corner_vertices.end()) {
      C.corner_vertices.push_back(v);
    }
  }
  for (int v : C.corner_vertices) {
    if (!mesh.is_surface()) break;
    const auto& ring = topo.vertex_tris[v];
    // Triangle (v, p, q) counter-clockwise: entry edge (v, p), exit edge (q, v); the next
    // triangle counter-clockwise is across the exit edge. Start after a curve edge.
    auto entry = [&](int t) { return topo.tri_edges[t][corner_of(mesh.triangles[t], v)]; };
    auto exit_edge = [&](int t) { return topo.tri_edges[t][(corner_of(mesh.triangles[t], v) + 2) % 3]; };
    auto curve = [&](int e) { return is_feature[e] || topo.is_boundary_edge(e); };
    int start = -1;
    for (int t : ring)
      if (curve(entry(t))) { start = t; break; }
    if (start < 0) continue;
    std::vector<int> sector;
    std::vector<double> S;  // connection angles from the sector's first triangle
    double run = 0;
    int t = start;
    for (std::size_t step = 0; step <= ring.size() && t >= 0; ++step) {
      S.push_back(run);
      sector.push_back(t);
      const int e = exit_edge(t);
      const int n = topo.edge_tris[e][0] == t ? topo.edge_tris[e][1] : topo.edge_tris[e][0];
      if (curve(e) || n < 0) {
        const int e_in = entry(sector.front());
        const int a = topo.edges[e_in][0] == v ? topo.edges[e_in][1] : topo.edges[e_in][0];
        const int b = topo.edges[e][0] == v ? topo.edges[e][1] : topo.edges[e][0];
        const Vec2 ta = mesh.tangent(sector.front(), v, a), tb = mesh.tangent(sector.back(), v, b);
        const double alpha = std::atan2(ta.y(), ta.x()), beta = std::atan2(tb.y(), tb.x()) - S.back();
        const bool boundary_corner = topo.is_boundary_edge(e_in) && topo.is_boundary_edge(e);
        for (std::size_t k = 0; k < sector.size(); ++k) {
          const int s = sector[k];
          const Vec2 d1(std::cos(alpha + S[k]), std::sin(alpha + S[k])), d2(std::cos(beta + S[k]), std::sin(beta + S[k]));
          auto& fc = C.facets[s];
          if (taken[s]) {
            for (const Vec2& d : {d1, d2}) {
              bool held = false;
              for (int k = 0; k < fc.count; ++k) held = held || line_gap(fc.dir[k], d) < deg2rad(1.0);
              if (!held && fc.count < 2) fc.dir[fc.count++] = d;
              else if (!held) C.dropped.add(s, "a triangle at two corners");
            }
            continue;
          }
          taken[s] = 1;
          fc.source = ConstraintSource::Corner;
          fc.count = 1;
          if (d1.dot(d2) < -std::cos(fa)) {
            // A curve running on almost straight through the vertex (another curve, a
            // seam say, ends on it): one direction, its mean tangent.
            fc.dir[0] = (d2 - d1).normalized();
          } else if (line_gap(d1, d2) < deg2rad(kCuspSectorDeg)) {
            // A cusp: two curves leaving the vertex almost tangent to each other (a
            // fillet's edge meeting a straight one). Both lines would make a frame no
            // quad can follow: the mean line is held, the other dropped.
            fc.dir[0] = (d1.dot(d2) >= 0 ? Vec2(d1 + d2) : Vec2(d1 - d2)).normalized();
            C.dropped.add(s, "a cusp sector narrower than 8 deg");
          } else if (boundary_corner) {
            // As the planar loop lists them: the incoming boundary edge (b -> v: the fan
            // runs counter-clockwise from the outgoing edge v -> a to it) first. The
            // smooth cross start holds a corner's first line (init_2d.h), so the order
            // must not depend on the code path (test
            // SurfaceField.SkewedCornersGiveTheSameStartAsASurface).
            fc.dir[0] = d2;
            if (line_gap(d1, d2) >= deg2rad(1.0)) fc.dir[fc.count++] = d1;
          } else {
            fc.dir[0] = d1;
            if (line_gap(d1, d2) >= deg2rad(1.0)) fc.dir[fc.count++] = d2;
          }
        }
        sector.clear();
        S.clear();
        run = 0;
      } else if (n >= 0) {
        run += mesh.connection_angle(t, n, v, topo.edges[e][0] == v ? topo.edges[e][1] : topo.edges[e][0]);
      }
      if (n < 0) break;
      t = n;
      if (t == start) break;
    }
  }
  for (int t : third_tangent)
    if (!taken[t]) C.dropped.add(t, "a third boundary tangent");
  return C;
}

std::string read_constraints_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(path + ": cannot open the constraints file: no such file");
  if (fs::is_directory(st)) throw InputError(path + ": cannot open the constraints file: it is a directory");
  if (!fs::is_regular_file(st)) throw InputError(path + ": cannot open the constraints file: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the constraints file: " + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error in the constraints file");
  return data;
}

std::vector<std::vector<std::string>> constraint_lines(std::string_view text) {
  std::vector<std::vector<std::string>> lines;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    if (const auto h = line.find('#'); h != std::string_view::npos) line = line.substr(0, h);
    std::vector<std::string>& tok = lines.emplace_back();
    std::size_t i = 0;
    auto blank = [](char c) { return static_cast<unsigned char>(c) <= ' '; };  // NUL, CR, tabs too
    while (i < line.size()) {
      while (i < line.size() && blank(line[i])) ++i;
      const std::size_t b = i;
      while (i < line.size() && !blank(line[i])) ++i;
      if (i > b) tok.emplace_back(line.substr(b, i - b));
    }
    if (eol == text.size()) break;
    pos = eol + 1;
  }
  return lines;
}

void parse_user_constraints_2d(std::string_view text, const std::string& path, int num_facets,
                               Constraints2D& C) {
  if (static_cast<int>(C.facets.size()) != num_facets) C.facets.resize(num_facets);
  std::vector<char> seen(num_facets, 0);
  int lineno = 0;
  auto fail = [&](const std::string& what) {
    throw InputError(path + ": line " + std::to_string(lineno) + ": " + what);
  };
  using detail::printable;
  for (const std::vector<std::string>& tok : constraint_lines(text)) {
    ++lineno;
    if (tok.empty()) continue;
    if (tok.size() < 2 || tok.size() > 3) {
      fail("expected 'facet_id angle_deg [angle_deg]' (got " + std::to_string(tok.size()) + " fields)");
    }
    long long id = 0;
    std::size_t used = 0;
    try {
      id = std::stoll(tok[0], &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != tok[0].size()) fail("facet id '" + printable(tok[0]) + "' is not an integer");
    if (id < 0 || id >= num_facets) {
      fail("facet id " + printable(tok[0]) + " out of range (the mesh has " + std::to_string(num_facets) +
           " facets, ids 0.." + std::to_string(num_facets - 1) + ")");
    }
    if (seen[id]) fail("facet " + printable(tok[0]) + " is constrained twice");
    seen[id] = 1;
    FacetConstraint2D fc;
    fc.source = ConstraintSource::User;
    for (std::size_t k = 1; k < tok.size(); ++k) {
      double a = 0;
      try {
        a = std::stod(tok[k], &used);
      } catch (...) {
        used = 0;
      }
      if (used == 0 || used != tok[k].size()) fail("angle '" + printable(tok[k]) + "' is not a number");
      if (!std::isfinite(a)) fail("angle '" + printable(tok[k]) + "' is not finite");
      if (std::abs(a) > 1e6) fail("angle '" + printable(tok[k]) + "' is out of range (|angle| <= 1e6 deg)");
      fc.dir[fc.count++] = Vec2(std::cos(deg2rad(a)), std::sin(deg2rad(a)));
    }
    if (fc.count == 2 && line_gap(fc.dir[0], fc.dir[1]) < deg2rad(1.0)) {
      fail("the two directions of facet " + printable(tok[0]) + " are parallel (closer than 1 deg)");
    }
    C.facets[id] = fc;
  }
}

void apply_user_constraints_2d(const std::string& path, const TriMesh2D& mesh,
                               Constraints2D& C) {
  parse_user_constraints_2d(read_constraints_file(path), path, mesh.num_facets(), C);
}

}  // namespace skewframe
