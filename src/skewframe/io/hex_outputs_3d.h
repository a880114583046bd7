// Writers of a hex mesh (skewframe hex): MEDIT .mesh (the hex-meshing benchmarks'
// format: Vertices with reference 0 or 1 for boundary vertices, Hexahedra), gmsh .msh
// (4.1, hexahedra with a scaled-Jacobian view), ParaView VTU (binary or text,
// VtkEncoding; hexahedra with cell data scaled_jacobian, point data boundary) and a PNG
// of the hex mesh's boundary quads from the fixed 3D view (png_canvas.h), Lambert-shaded
// and semi-transparent, with the irregular interior edges drawn on top (valence 3 red,
// 5 blue, other green); one panel or several side by side for comparisons. All throw
// OutputError when a file cannot be written.
#pragma once
#include <string>
#include <vector>

#include "skewframe/io/vtk_encoding.h"
#include "skewframe/meshing/hex_mesh.h"

namespace skewframe {

void write_hex_medit(const std::string& path, const HexMesh& hexes);
void write_hex_msh(const std::string& path, const HexMesh& hexes);
void write_hex_vtu(const std::string& path, const HexMesh& hexes, VtkEncoding encoding = VtkEncoding::Binary);

struct HexPanel {
  const HexMesh* hexes = nullptr;
  std::string title;  // drawn at the top left of the panel
};
void render_hexes_png(const std::string& path, const std::vector<HexPanel>& panels, int long_side_px = 1600);

// The boundary quads of a hex mesh (faces used by one hex), oriented outwards.
std::vector<std::array<int, 4>> hex_boundary_quads(const HexMesh& hexes);
// Interior edges of valence other than 4: (a, b, valence).
std::vector<std::array<int, 3>> hex_irregular_edges(const HexMesh& hexes);

}  // namespace skewframe
