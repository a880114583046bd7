// Test helpers for 3D: round solids meshed by gmsh (OpenCASCADE kernel) into tets with
// target edge length h (ReadOptions{size = h, dim = 3}), as in tet_domains.h.
#pragma once
#include "skewframe/mesh/raw_mesh.h"

namespace skewframe::test {

// A solid cylinder of radius r about the z axis, z in [0, height].
RawMesh cylinder(double r, double height, double h);
// A tube: the cylinder of radius r_out minus the coaxial cylinder of radius r_in, both
// about the z axis, z in [0, height] (OpenCASCADE BooleanDifference).
RawMesh tube(double r_in, double r_out, double height, double h);

}  // namespace skewframe::test
