// The PolyVector start of a 3D frame field: a smooth, generally non-orthogonal initial
// field that already honours the fixed directions, the 3D analogue of the 2D PolyVector
// start (polyvector_init_2d.h; MATH.md sec. 8, first bullet, whose 2D form is Diamanti
// et al.'s PolyVector fields, Desobry et al. Sec. 2.5, Eqs. 7-8).
//
// Representation. A frame {+-u, +-v, +-w} is the degree-6 homogeneous polynomial
//     f(s) = <u, s>^2 <v, s>^2 <w, s>^2                         (28 coefficients),
// which is invariant under the signs and the order of the directions. "The fixed
// direction n is one of the lines" is "f is divisible by <n, s>^2": f = <n, s>^2 g with g
// of degree 4, a LINEAR subspace (15 dimensions); two fixed directions give
// f = <n1, s>^2 <n2, s>^2 g2 (6 dimensions); three fix f. The scale is fixed by one
// linear condition per tet, the mean of f over the unit sphere is 1 (the analogue of the
// monic condition in 2D: any frame's f is >= 0 and not 0, so its mean is > 0).
//
// Solve. Coefficients are compared in the Bombieri-Weyl norm (|x^a y^b z^c|^2 =
// a! b! c! / 6!), which is invariant under rotations, so the start does not depend on
// the orientation of the input. The start is the smoothest f under these affine
// conditions,
//     minimize  sum_{(i,j) in pairs} w_ij |f_i - f_j|^2     subject to f_k in A_k,
// A_k the affine set of tet k. With an orthonormal basis B_k of A_k's direction, the
// normal equations have the diagonal blocks (sum_j w_kj) I, so block Jacobi is exact on
// them; they are solved by preconditioned conjugate gradients in the 28-dimensional
// coefficient space, projecting onto each tet's subspace (written here: Eigen's CG
// would need the 28 x 28 projectors assembled into a sparse matrix).
//
// Frames from f. Per tet the three lines are fitted to f by Levenberg-Marquardt on
// unnormalized (u, v, w) (fixed directions held, only their lengths free), started from
// the smooth orthogonal field (init_3d.h, Ray et al. 2016) scaled to f. A tet whose fit
// leaves more than kFitTolerance of |f| (near a singular line of the PolyVector field,
// where f is no product of three lines) or gives a degenerate frame keeps the orthogonal
// start's frame. Then the fixed directions are imposed exactly (apply_constraints_3d).
//
// On a parallelepiped or a prism over a parallelogram, the constant skewed frame meets
// every condition at zero cost, so the start is that field to rounding; on round parts
// it is a skewed smooth field, not a minimizer of E_s.
#pragma once
#include <vector>

#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/field/init_3d.h"

namespace skewframe {

struct PolyVectorStart3D {
  FrameField3D field;
  int fallback_facets = 0;  // tets holding the orthogonal start's frame instead
  int cg_iterations = 0;
  double cg_relative_residual = 0;
};

// `orthogonal` is the smooth orthogonal start (init_field_3d with InitKind::Smooth), the
// warm start of the fits and the fallback. Deterministic; throws NumericalError when
// the solve is not finite.
PolyVectorStart3D polyvector_start_3d(int num_facets, const std::vector<TetPair>& pairs,
                                      const Constraints3D& constraints, const FrameField3D& orthogonal);

}  // namespace skewframe
