// hex_compare OUTDIR FILE.geo=H=SIZE=SUB.msh=REC.msh [...]
// For each model: the tet mesh gmsh makes of the .geo at target size SIZE, our 3D field
// (default options) and hex mesh with layer distance H (skewframe hex), and gmsh's own
// hexes of the same .geo, made by compare.sh with the gmsh command in child processes
// (Debian's gmsh 4.8.4 may crash): SUB.msh by tet-to-hex subdivision
// (Mesh.SubdivisionAlgorithm 2: every tet split into 4 hexes) and REC.msh by 3D
// recombination (Mesh.Recombine3DAll 1). A missing .msh is a failed gmsh run. All hex
// meshes are measured by hex_quality_3d (hex_quality.h) against the same tet mesh (its
// volume and boundary surface); elements other than hexes in gmsh's files are counted.
// Writes OUTDIR/comparison.md (one table) and OUTDIR/<name>_side_by_side.png (ours,
// subdivision, recombination). `hex_compare --mean-edge MSH` prints the mean hex edge
// length of a gmsh file (compare.sh uses it to match sizes).
#include <gmsh.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/io/gmsh_session.h"
#include "skewframe/io/hex_outputs_3d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/meshing/hex_pipeline_3d.h"

using namespace skewframe;
namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct GmshHexes {
  bool ok = false;
  HexMesh mesh;
  int other_elements = 0;  // 3D elements that are not hexes
  int flipped = 0;         // hexes given with negative orientation (reoriented)
};

GmshHexes gmsh_hexes(const std::string& msh) {
  GmshHexes R;
  if (!fs::is_regular_file(msh)) return R;
  GmshSession session;
  gmsh::model::add("hex_compare");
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
    R.mesh.vertices.push_back(Vec3(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]));
  }
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> etags, enodes;
  gmsh::model::mesh::getElements(types, etags, enodes, 3, -1);
  for (std::size_t k = 0; k < types.size(); ++k) {
    if (types[k] != 5) {
      R.other_elements += static_cast<int>(etags[k].size());
      continue;
    }
    for (std::size_t e = 0; e < etags[k].size(); ++e) {
      Hex h;
      for (int c = 0; c < 8; ++c) h[c] = index[enodes[k][8 * e + c]];
      R.mesh.hexes.push_back(h);
      if (hex_volume(R.mesh, R.mesh.num_hexes() - 1) < 0) {
        std::swap(R.mesh.hexes.back()[1], R.mesh.hexes.back()[3]);
        std::swap(R.mesh.hexes.back()[5], R.mesh.hexes.back()[7]);
        ++R.flipped;
      }
    }
  }
  gmsh::model::remove();
  R.ok = true;
  return R;
}

double mean_edge(const HexMesh& M) {
  std::set<std::pair<int, int>> edges;
  for (const Hex& h : M.hexes)
    for (const auto& e : hex_edges()) edges.insert({std::min(h[e[0]], h[e[1]]), std::max(h[e[0]], h[e[1]])});
  double s = 0;
  for (const auto& [a, b] : edges) s += (M.vertices[a] - M.vertices[b]).norm();
  return edges.empty() ? 0 : s / edges.size();
}

std::string fmt(double x, const char* f = "%.3f") {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string row(const std::string& model, const std::string& method, const HexQuality3D& q, int other, double edge,
                double time_s, const std::string& note) {
  return "| " + model + " | " + method + " | " + std::to_string(q.hexes) + " | " + std::to_string(other) + " | " +
         std::to_string(q.vertices) + " | " + std::to_string(q.irregular_interior_edges()) + " | " + fmt(q.sj_min) + " | " +
         fmt(q.sj_mean) + " | " + std::to_string(q.non_positive_corners) + " | " + fmt(100 * q.volume_error, "%.3g") + "% | " +
         fmt(q.boundary_distance, "%.2g") + " | " + fmt(edge, "%.3g") + " | " + (time_s >= 0 ? fmt(time_s, "%.2f") : "-") + " | " + note + " |\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--mean-edge") {
    try {
      std::printf("%.10g\n", mean_edge(gmsh_hexes(argv[2]).mesh));
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hex_compare: %s\n", e.what());
      return 3;
    }
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: hex_compare OUTDIR FILE.geo=H=SIZE=SUB.msh=REC.msh [...]\n");
    return 2;
  }
  const fs::path out = argv[1];
  fs::create_directories(out);
  std::ostringstream md;
  md << "| model | method | hexes | other 3D elements | vertices | irregular interior edges | SJ min | SJ mean | "
        "corners SJ <= 0 | volume error | boundary distance | mean edge | time (s, ours: tet meshing + field + hexes) | note |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int i = 2; i < argc; ++i) {
    std::vector<std::string> parts;
    std::stringstream ss(argv[i]);
    for (std::string p; std::getline(ss, p, '=');) parts.push_back(p);
    if (parts.size() != 5) {
      std::fprintf(stderr, "hex_compare: expected FILE.geo=H=SIZE=SUB.msh=REC.msh, not '%s'\n", argv[i]);
      return 2;
    }
    const std::string file = parts[0], name = fs::path(file).stem().string();
    const double H = std::stod(parts[1]);
    try {
      ReadOptions ro;
      ro.dim = 3;
      ro.size = std::stod(parts[2]);
      const auto t0 = std::chrono::steady_clock::now();
      TetMesh tets = build_tet_mesh(read_mesh(file, ro));
      FieldResult3D F = compute_field_3d(std::move(tets), FieldOptions3D{});
      HexOptions3D ho;
      ho.edge_length = H;
      HexResult3D X = hex_mesh_3d(F.mesh, F.topo, F.field, ho);
      const double ours_s = seconds_since(t0);
      std::vector<HexPanel> panels;
      if (X.valid) {
        md << row(name, "skewframe hex", X.quality, 0, X.mean_edge_length, ours_s,
                  std::to_string(F.mesh.num_facets()) + " tets");
        panels.push_back({&X.extraction.mesh, "skewframe hex: " + std::to_string(X.quality.hexes) + " hexes, SJ min " + fmt(X.quality.sj_min, "%.2f")});
      } else {
        md << "| " << name << " | skewframe hex | failed (exit 4) | | | | | | | | | | " << fmt(ours_s, "%.2f") << " | "
           << X.failure << " |\n";
      }
      std::vector<GmshHexes> g;
      const char* labels[2] = {"gmsh subdivision", "gmsh recombination"};
      for (int k = 0; k < 2; ++k) g.push_back(gmsh_hexes(parts[3 + k]));
      for (int k = 0; k < 2; ++k) {
        if (!g[k].ok || g[k].mesh.hexes.empty()) {
          md << "| " << name << " | " << labels[k] << " | " << (g[k].ok ? "0" : "failed") << " | "
             << (g[k].ok ? std::to_string(g[k].other_elements) : "") << " | | | | | | | | | | "
             << (g[k].ok ? "no hexes" : "gmsh crashed or failed, see the log") << " |\n";
          continue;
        }
        const HexQuality3D q = hex_quality_3d(g[k].mesh, F.mesh, F.topo);
        md << row(name, labels[k], q, g[k].other_elements, mean_edge(g[k].mesh), -1,
                  g[k].flipped ? std::to_string(g[k].flipped) + " hexes reoriented" : "");
        panels.push_back({&g[k].mesh, std::string(labels[k]) + ": " + std::to_string(q.hexes) + " hexes, SJ min " + fmt(q.sj_min, "%.2f")});
      }
      if (!panels.empty()) render_hexes_png((out / (name + "_side_by_side.png")).string(), panels, 600 * static_cast<int>(panels.size()));
      if (X.valid) write_hex_medit((out / (name + "_skewframe.mesh")).string(), X.extraction.mesh);
      std::fprintf(stderr, "hex_compare: %s done\n", name.c_str());
    } catch (const std::exception& e) {
      md << "| " << name << " | skewframe hex | error | | | | | | | | | | | " << e.what() << " |\n";
    }
  }
  std::ofstream f(out / "comparison.md");
  f << "# Hex meshes: skewframe hex against gmsh\n\n" << md.str();
  return 0;
}
