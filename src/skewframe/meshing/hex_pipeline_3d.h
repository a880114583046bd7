// The 3D hex meshing pipeline as one library call: integer-grid map of the frame field
// (integer_grid_map_3d.h), hex extraction from its integer lattice (extract_hexes.h) and
// the quality and fit measures (hex_quality.h), with the validity test every written hex
// mesh passes. The CLI (`skewframe hex`) fills the options, calls this and writes.
#pragma once
#include <functional>
#include <map>
#include <string>

#include "skewframe/field/frame_field_3d.h"
#include "skewframe/meshing/extract_hexes.h"
#include "skewframe/meshing/hex_quality.h"
#include "skewframe/meshing/integer_grid_map_3d.h"

namespace skewframe {

struct HexResult3D;

struct HexOptions3D {
  // Target distance H between hex layers; <= 0: 3 x the mean edge length of the tet mesh.
  double edge_length = 0;
  double max_volume_error = 0.01;  // relative
  // When the mesh at H is not valid, retry with H scaled by 0.95, 1.05, 0.9, 1.1, ...
  // (at most `attempts` runs in all) and keep the first valid one; not after two sizes
  // in a row whose maps fold more than 20 tets (HexResult3D::folds_from_field).
  int attempts = 7;
  // Called after each attempt (progress on long runs): its number (1-based), the most
  // that will run, its result and the seconds since hex_mesh_3d began.
  std::function<void(int attempt, int attempts, const HexResult3D& result, double seconds)> on_attempt;
};

struct HexResult3D {
  double edge_length = 0;       // H used
  double requested_edge_length = 0;
  int attempts = 1;
  // The sizes stopped early: the last two tried both folded more than 20 tets, folds that
  // come from the field (its singular graph), which no other size undoes.
  bool folds_from_field = false;
  double mean_edge_length = 0;  // measured on the hex mesh
  GridMap3D map;
  HexExtraction3D extraction;
  HexQuality3D quality;
  // Valid: the map was computed without a flipped tet, every lattice cell inside the image
  // became a hex, the mesh is conforming, every corner's scaled Jacobian is > 0, the volume
  // is within max_volume_error of the tet mesh's and every boundary hex vertex lies on the
  // tet mesh's boundary (within 1e-6 H). Otherwise `failure` says why, in one line.
  bool valid = false;
  std::string failure;
  std::map<std::string, double> timings_s;  // parametrization, extraction, quality (summed over attempts)
};

double mean_edge_length_3d(const TetMesh& mesh, const TetTopology& topo);

HexResult3D hex_mesh_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                        const HexOptions3D& opt);

}  // namespace skewframe
