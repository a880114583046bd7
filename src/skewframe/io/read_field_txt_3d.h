// Reads the field.txt of a previous 3D run (write_field_txt_3d): '#' comment lines, then
// one line per tet `facet ux uy uz vx vy vz wx wy wz min_angle_deg fixed`, tets 0..K-1
// in order. Throws InputError naming the file and line for a missing file, a malformed
// or out-of-order line, non-finite or zero directions, or a tet count that differs from
// the mesh's (the field belongs to another mesh: pass the mesh.msh of the same run).
#pragma once
#include <string>

#include "skewframe/field/frame_field_3d.h"
#include "skewframe/mesh/tet_mesh.h"

namespace skewframe {

FrameField3D read_field_txt_3d(const std::string& path, const TetMesh& mesh);

}  // namespace skewframe
