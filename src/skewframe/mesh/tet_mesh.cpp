// Tetrahedral mesh construction (MATH.md sec. 1: the 3D domain and its facets):
// validation of a RawMesh's tets, positive orientation, dropping unreferenced points,
// surface hints carried over from the file's triangles.
#include "skewframe/mesh/tet_mesh.h"

#include <cmath>
#include <sstream>

#include "skewframe/core/errors.h"
#include "skewframe/mesh/tri_mesh.h"  // detail:: coordinate checks

namespace skewframe {

namespace {

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

[[noreturn]] void fail(const RawMesh& raw, const std::string& what) {
  throw InputError(raw.source + ": " + what);
}

}  // namespace

double TetMesh::volume(int k) const {
  const Tet& t = tets[k];
  return signed_volume(vertices[t[0]], vertices[t[1]], vertices[t[2]], vertices[t[3]]);
}

Vec3 TetMesh::centroid(int k) const {
  const Tet& t = tets[k];
  return (vertices[t[0]] + vertices[t[1]] + vertices[t[2]] + vertices[t[3]]) / 4.0;
}

double TetMesh::bbox_diagonal() const {
  if (vertices.empty()) return 0;
  Vec3 lo = vertices[0], hi = vertices[0];
  for (const auto& p : vertices) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  return (hi - lo).norm();
}

TetMesh build_tet_mesh(const RawMesh& raw) {
  if (raw.ignored_volumes > 0) {
    std::ostringstream os;
    os << raw.ignored_volumes << " volume elements are not tetrahedra (hexahedra, prisms or pyramids"
       << (raw.tets.empty() ? "" : ", beside " + std::to_string(raw.tets.size()) + " tetrahedra")
       << "): only tetrahedral meshes are supported; split them into tetrahedra first";
    fail(raw, os.str());
  }
  if (raw.tets.empty()) {
    std::ostringstream os;
    os << "no tetrahedra to work on (" << raw.triangles.size() << " triangles, " << raw.lines.size()
       << " lines, " << raw.ignored_elements << " other elements)";
    fail(raw, os.str());
  }
  const int np = static_cast<int>(raw.points.size());
  std::vector<int> newid(np, -1);
  TetMesh m;
  m.source = raw.source;
  for (std::size_t k = 0; k < raw.tets.size(); ++k) {
    const Tet& t = raw.tets[k];
    for (int i = 0; i < 4; ++i) {
      const int v = t[i];
      if (v < 0 || v >= np) {
        fail(raw, "tet " + std::to_string(k) + ": vertex index " + std::to_string(v) +
                      " out of range (" + std::to_string(np) + " points)");
      }
      if (newid[v] < 0) {
        if (!raw.points[v].allFinite()) {
          fail(raw, "point " + std::to_string(v) + " has a non-finite coordinate");
        }
        newid[v] = m.num_vertices();
        m.vertices.push_back(raw.points[v]);
        m.raw_vertex.push_back(v);
      }
    }
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (t[i] == t[j]) fail(raw, "tet " + std::to_string(k) + " repeats a vertex");
  }
  detail::check_coordinate_range(raw.source, m.vertices, m.raw_vertex);
  detail::check_duplicate_points(raw.source, m.vertices, m.raw_vertex);
  const double diag = m.bbox_diagonal();
  if (!(diag > 0)) fail(raw, "all points coincide");
  const double min_volume = 1e-14 * diag * diag * diag;
  m.tets.reserve(raw.tets.size());
  for (std::size_t k = 0; k < raw.tets.size(); ++k) {
    const Tet& r = raw.tets[k];
    Tet t = {newid[r[0]], newid[r[1]], newid[r[2]], newid[r[3]]};
    const double vol = signed_volume(m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]);
    if (!(std::abs(vol) >= min_volume)) fail(raw, "tet " + std::to_string(k) + " has zero volume");
    if (vol < 0) {
      std::swap(t[2], t[3]);
      ++m.reoriented;
    }
    m.tets.push_back(t);
  }
  const bool tagged = raw.triangle_tags.size() == raw.triangles.size();
  for (std::size_t i = 0; i < raw.triangles.size(); ++i) {
    const Tri& f = raw.triangles[i];
    bool inside = true;
    for (int v : f) inside = inside && v >= 0 && v < np && newid[v] >= 0;
    if (!inside) continue;
    m.surface_hints.push_back({newid[f[0]], newid[f[1]], newid[f[2]]});
    if (tagged) m.surface_hint_tags.push_back(raw.triangle_tags[i]);
  }
  auto mapped = [&](int v) { return v >= 0 && v < np && newid[v] >= 0; };
  const bool lines_tagged = raw.line_tags.size() == raw.lines.size();
  for (std::size_t i = 0; i < raw.lines.size(); ++i) {
    const Seg& l = raw.lines[i];
    if (!mapped(l[0]) || !mapped(l[1]) || l[0] == l[1]) continue;
    m.line_hints.push_back({newid[l[0]], newid[l[1]]});
    m.line_hint_tags.push_back(lines_tagged ? raw.line_tags[i] : -1);
  }
  for (int v : raw.corners) {
    if (mapped(v)) m.corner_hints.push_back(newid[v]);
  }
  return m;
}

}  // namespace skewframe
