// Reads the field.txt of a previous 2D run (write_field_txt_2d): '#' comment lines, then
// one line per facet `facet ux uy uz vx vy vz angle_deg fixed`, facets 0..F-1 in order.
// The 3D directions are taken into the mesh's plane frame. Throws InputError naming the
// file and line for a missing file, a malformed or out-of-order line, non-finite or zero
// directions, or a facet count that differs from the mesh's (the field belongs to
// another mesh: pass the mesh.msh of the same run).
#pragma once
#include <string>

#include "skewframe/field/frame_field_2d.h"
#include "skewframe/mesh/tri_mesh.h"

namespace skewframe {

FrameField2D read_field_txt_2d(const std::string& path, const TriMesh2D& mesh);

}  // namespace skewframe
