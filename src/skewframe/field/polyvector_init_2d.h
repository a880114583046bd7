// The PolyVector start of a 2D frame field: a smooth, generally non-orthogonal initial
// field that already honours the one-direction boundary constraints (MATH.md sec. 8,
// first bullet; the PolyVector representation of Desobry et al. Sec. 2.5, Eqs. 7-8,
// after Diamanti et al.'s PolyVector fields).
//
// With the double angles of a frame's two directions as unit complex numbers ub, vb
// (FrameField2D), the frame is the monic quadratic z^2 - s1 z + s2 with roots ub, vb:
// s1 = ub + vb, s2 = ub vb. The start is the smoothest (s1, s2),
//     minimize  sum_{(i,j) in pairs} w_ij ( |s1_i - s1_j|^2 + |s2_i - s2_j|^2 ),
// under the constraints, all linear in (s1, s2):
//  - a facet with one fixed direction (double angle t) has t as a root:
//    t^2 - s1 t + s2 = 0, so s2 = s1 t - t^2 is eliminated (s1 stays free);
//  - a facet with two fixed directions (corners, user constraints) has s1 and s2 fixed;
//  - a connected component whose conditions leave a constant (s1, s2) shift free (no
//    constrained facet, or every fixed direction the same line) is pinned at one facet
//    to the cross containing that line (the x axis without one).
// That is one sparse Hermitian positive definite solve (complex LDL^T). Each facet's
// roots, in closed form (larger-magnitude root first, the other from the product s2 or,
// on a one-constraint facet, from the sum s1 - t), normalized to unit length give ub, vb.
// Where a root nearly vanishes (|r| below 1e-3 absolute or relative to the other root:
// near a singularity of the PolyVector field) or the two lines are less than 10 deg
// apart, the facet takes the smooth cross field's frame instead (smooth_cross_field_2d,
// init_2d.h). Finally the fixed directions are imposed exactly (apply_constraints_2d).
//
// On a parallelogram the constant skewed frame meets every condition at zero cost, so
// the start is that field (to rounding); elsewhere it is a skewed smooth field, not the
// minimizer of E_s (its coefficients are not the Fourier ones of Eq. 4).
//
// Inputs: the number of facets, the adjacent facet pairs with weights (facet_pairs_2d),
// the constraints (constraints.facets.size() == num_facets). Output: the field (unit
// double-angle vectors, fixed directions held exactly) and the number of facets that
// fell back to the cross field. Deterministic. Throws NumericalError when the
// factorization fails or the solve is not finite.
#pragma once
#include <complex>
#include <vector>

#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/energy_2d.h"
#include "skewframe/field/frame_field_2d.h"

namespace skewframe {

struct PolyVectorStart2D {
  FrameField2D field;
  int fallback_facets = 0;  // facets holding the cross field's frame instead
};

// `curvature`: passed on to the cross field of components without constraints
// (smooth_cross_field_2d).
PolyVectorStart2D polyvector_start_2d(int num_facets, const std::vector<FacetPair>& pairs,
                                      const Constraints2D& constraints,
                                      const std::vector<std::complex<double>>& curvature = {});

}  // namespace skewframe
