// quad_compare OUTDIR FILE=H=GMSH.msh=LABEL[=LAMBDA] [...]
// For each domain: the triangle mesh gmsh makes of the .geo (its own sizes), our field
// (default options) and quad mesh with edge length H (skewframe quad), and gmsh's own quad
// mesh of the same .geo with target size H: Mesh.Algorithm = 8 (Frontal-Delaunay for
// quads), Mesh.RecombinationAlgorithm = 2 (blossom full-quad), Mesh.RecombineAll = 1
// (gmsh 4.8 option names), run by compare.sh with the gmsh command; where that crashes
// (Debian's 4.8.4 segfaults in Frontal-Delaunay for quads) compare.sh falls back to
// Mesh.Algorithm = 6 (Frontal-Delaunay) with the same recombination, and the table says
// which one ran. gmsh's full-quad meshes come out finer than the size asked for, so
// compare.sh meshes twice, the second time with the size scaled so that gmsh's mean edge
// length matches H (`quad_compare --mean-edge MSH` prints it). Arguments:
// FILE.geo=H=GMSH.msh=LABEL. Both are measured by measure_quads_2d (quad_quality.h) against
// the same triangulated domain, its sharp corners and its field. Writes OUTDIR/comparison.md
// (one table), OUTDIR/<name>_side_by_side.png (ours left, gmsh right) and both meshes.
// FILE may be a curved surface (a mesh, or a model whose surfaces gmsh meshes, as
// `skewframe quad --surface`): gmsh's quads are then measured in 3D against our
// triangulation (each gmsh vertex takes the normal of the nearest triangle, and a quad
// is turned to face the same side); the table adds the field's singularities and its
// index sum against chi. LAMBDA: the field's band-2 weight (default: the default).
#include <gmsh.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/quad_outputs_2d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/meshing/quad_pipeline_2d.h"
#include "skewframe/meshing/quad_quality.h"

using namespace skewframe;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct GmshQuads {
  QuadMesh2D mesh;
  int other_elements = 0;  // triangles left by the recombination
  double time_s = 0;
};

// Reads the quads of a .msh written by the gmsh command (compare.sh runs it in a child
// process: Debian's gmsh 4.8.4 may crash in Frontal-Delaunay for quads).
GmshQuads gmsh_quads(const std::string& msh, const PlaneFrame& plane, const TriMesh2D* surface = nullptr) {
  GmshQuads R;
  GmshSession session;
  gmsh::model::add("quad_compare");
  gmsh::merge(msh);
  session.throw_on_error(msh, "read");
  std::vector<std::size_t> tags;
  std::vector<double> coords, param;
  gmsh::model::mesh::getNodes(tags, coords, param, -1, -1, true, false);
  std::size_t max_tag = 0;
  for (auto t : tags) max_tag = std::max(max_tag, t);
  std::vector<int> index(max_tag + 1, -1);
  for (std::size_t i = 0; i < tags.size(); ++i) {
    index[tags[i]] = static_cast<int>(i);
    const Vec3 x(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
    R.mesh.vertices.push_back(plane.to2d(x));
    if (surface) {
      // The nearest triangle (by centroid; a benchmark, so by brute force).
      int best = 0;
      double bd = 1e300;
      for (int t = 0; t < surface->num_facets(); ++t) {
        const double d = (surface->centroid3d(t) - x).squaredNorm();
        if (d < bd) { bd = d; best = t; }
      }
      R.mesh.points.push_back(x);
      R.mesh.normals.push_back(surface->normal(best));
      R.mesh.host.push_back(best);
    }
  }
  std::vector<std::size_t> etags, enodes;
  gmsh::model::mesh::getElementsByType(3, etags, enodes, -1);
  for (std::size_t e = 0; e < etags.size(); ++e) {
    Quad q;
    for (int k = 0; k < 4; ++k) q[k] = index[enodes[4 * e + k]];
    if (surface) {
      const auto& P = R.mesh.points;
      const Vec3 n = R.mesh.normals[q[0]] + R.mesh.normals[q[1]] + R.mesh.normals[q[2]] + R.mesh.normals[q[3]];
      if ((P[q[2]] - P[q[0]]).cross(P[q[3]] - P[q[1]]).dot(n) < 0) std::swap(q[1], q[3]);
    } else {
      const Vec2 &a = R.mesh.vertices[q[0]], &b = R.mesh.vertices[q[1]], &c = R.mesh.vertices[q[2]], &d = R.mesh.vertices[q[3]];
      const double area = (a.x() * b.y() - b.x() * a.y()) + (b.x() * c.y() - c.x() * b.y()) + (c.x() * d.y() - d.x() * c.y()) + (d.x() * a.y() - a.x() * d.y());
      if (area < 0) std::swap(q[1], q[3]);
    }
    R.mesh.quads.push_back(q);
  }
  etags.clear();
  enodes.clear();
  gmsh::model::mesh::getElementsByType(2, etags, enodes, -1);
  R.other_elements = static_cast<int>(etags.size());
  // Drop nodes no quad uses (geometry points, curve ends): measures count used vertices.
  R.mesh.boundary_vertex.assign(R.mesh.vertices.size(), 0);
  R.mesh.plane = plane;
  gmsh::model::remove();
  return R;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string valences(const std::map<int, int>& m) {
  if (m.empty()) return "-";
  std::string s;
  for (const auto& [v, c] : m) s += (s.empty() ? "" : ", ") + std::to_string(c) + "x v" + std::to_string(v);
  return s;
}

double mean_edge(const QuadMesh2D& M) {
  std::set<std::pair<int, int>> edges;
  for (const auto& q : M.quads)
    for (int i = 0; i < 4; ++i) edges.insert({std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4])});
  double s = 0;
  for (const auto& [a, b] : edges) s += (M.point3d(a) - M.point3d(b)).norm();
  return edges.empty() ? 0 : s / edges.size();
}

std::string row(const std::string& name, const std::string& method, const QuadQuality2D& q, double edge,
                int other, double time_s, const std::string& surface_cols = "") {
  std::ostringstream r;
  r << "| " << name << " | " << method << surface_cols << " | " << q.quads << (other ? " (+" + std::to_string(other) + " tri)" : "")
    << " | " << q.vertices << " | " << q.irregular_interior << " (" << valences(q.interior_irregular) << ")"
    << " | " << q.irregular_boundary << " | " << fmt("%.3f", q.sj_min) << " | " << fmt("%.3f", q.sj_mean)
    << " | " << q.inverted << " | " << q.corners_kept << "/" << q.corners << " | " << fmt("%.1e", q.boundary_distance)
    << " | " << fmt("%.2f", q.angle_dev_mean_deg) << " / " << fmt("%.1f", q.angle_dev_max_deg)
    << " | " << fmt("%.3f", edge) << " | " << (time_s >= 0 ? fmt("%.2f", time_s) : std::string("-")) << " |\n";
  return r.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--mean-edge") {  // used by compare.sh to match sizes
    try {
      std::printf("%.10g\n", mean_edge(gmsh_quads(argv[2], PlaneFrame{}).mesh));
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "quad_compare: %s\n", e.what());
      return 3;
    }
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: quad_compare OUTDIR FILE.geo=H=GMSH.msh=LABEL [...]\n");
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out);
  std::ostringstream md;
  md << "| domain | method | triangles | singularities | index sum + corner terms / chi | quads | vertices | irregular interior"
        " | irregular boundary | SJ min | SJ mean | inverted"
        " | sharp corners kept | boundary dist. | field angle dev. mean / max (deg) | mean edge | time (s) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  try {
    for (int i = 2; i < argc; ++i) {
      std::vector<std::string> parts;
      std::stringstream ss(argv[i]);
      for (std::string p; std::getline(ss, p, '=');) parts.push_back(p);
      if (parts.size() != 4 && parts.size() != 5)
        throw UsageError(std::string("expected FILE=H=GMSH.msh=LABEL[=LAMBDA], not '") + argv[i] + "'");
      const std::string file = parts[0], gmsh_msh = parts[2], label = parts[3];
      const double H = std::stod(parts[1]);
      const std::string name = fs::path(file).stem().string();
      std::fprintf(stderr, "quad_compare: %s (H = %g)\n", name.c_str(), H);
      ReadOptions ro;
      ro.dim = 2;
      TriMesh2D domain = build_tri_mesh(read_mesh(file, ro));
      const bool surface = domain.is_surface();
      FieldOptions2D fo;
      if (parts.size() == 5) fo.lambda = std::stod(parts[4]);
      const auto t0 = std::chrono::steady_clock::now();
      FieldResult2D F = compute_field_2d(std::move(domain), fo);
      const double t_field = seconds_since(t0);
      QuadOptions2D qo;
      qo.edge_length = H;
      qo.feature_edges = F.constraints.feature_edges;
      const auto t1 = std::chrono::steady_clock::now();
      QuadResult2D ours = quad_mesh_2d(F.mesh, F.topo, F.field, F.constraints.corner_vertices, qo);
      const double t_quad = seconds_since(t1);
      GmshQuads g = gmsh_quads(gmsh_msh, F.mesh.plane, surface ? &F.mesh : nullptr);
      const auto& corners = F.constraints.corner_vertices;
      const QuadQuality2D qg = measure_quads_2d(g.mesh, F.mesh, F.topo, corners, &F.field);
      char cols[200];
      std::snprintf(cols, sizeof cols, " | %d | %zu | %g + %g / %d", F.mesh.num_facets(), F.singularities.size(), F.index_sum(),
                    F.corner_terms, F.topo.euler_characteristic());
      md << row(name, "skewframe", ours.quality, ours.mean_edge_length, ours.extraction.non_quad_faces, t_field + t_quad, cols);
      md << row(name, "gmsh " + label, qg, mean_edge(g.mesh), g.other_elements, -1, " | - | - | -");
      char t_ours[160], t_gmsh[160];
      std::snprintf(t_ours, sizeof t_ours, "skewframe: %d quads, SJ min %.2f, %d irregular", ours.quality.quads,
                    ours.quality.sj_min, ours.quality.irregular_interior);
      std::snprintf(t_gmsh, sizeof t_gmsh, "gmsh: %d quads, SJ min %.2f, %d irregular", qg.quads, qg.sj_min,
                    qg.irregular_interior);
      render_quads_png_2d((out / (name + "_side_by_side.png")).string(), F.mesh, F.topo, corners,
                          {{&ours.extraction.mesh, t_ours}, {&g.mesh, t_gmsh}}, 1000);
      write_quad_msh((out / (name + "_skewframe.msh")).string(), ours.extraction.mesh);
      write_quad_msh((out / (name + "_gmsh.msh")).string(), g.mesh);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quad_compare: %s\n", e.what());
    return 3;
  }
  md << "\nSJ: scaled Jacobian (1 for a rectangle, sin(30 deg) = 0.5 for a 30 deg rhombus). Irregular interior: "
        "valence != 4; irregular boundary: valence != 3 away from sharp corners. Field angle deviation: angle between "
        "each quad edge and the nearer line of the frame field under its midpoint. skewframe time: field + quad mesh; "
        "gmsh: its own quad mesh, at the size (method column) that makes its mean edge length about H; its time is not measured here.\n";
  std::ofstream(out / "comparison.md") << md.str();
  std::fputs(md.str().c_str(), stdout);
  return 0;
}
