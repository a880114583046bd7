// Principal curvature directions of a curved triangle surface, per facet, as the
// 4-fold complex number a cross field aligned with them has (used by the start of
// closed surfaces without constraints, field/init_2d.cpp).
//
// Per-facet second fundamental form by the finite differences of vertex normals along
// the facet's edges (Rusinkiewicz 2004, "Estimating curvatures and their derivatives on
// triangle meshes", Sec. 3: II e = dn for each edge e, least squares for the symmetric
// 2x2 II in the facet's tangent basis). Written by hand: no Debian package offers it
// for our mesh type, and it is a dozen lines.
#pragma once
#include <complex>
#include <vector>

#include "skewframe/mesh/tri_mesh.h"

namespace skewframe {

// For each facet, q = ((a - c) + 2ib)^2 where II = [[a, b], [b, c]] in the facet's tangent
// basis: |q| = (k1 - k2)^2 and arg q = 4 theta, theta the angle of a principal direction
// (either one: they are a quarter turn apart). All zeros on a planar domain.
std::vector<std::complex<double>> principal_cross_4(const TriMesh2D& mesh);

}  // namespace skewframe
