// Initial 2D fields for the MBO scheme (Desobry et al. Sec. 2.3, "initialization";
// MATH.md sec. 4):
//  - Smooth: the smoothest orthogonal cross field. In the complex representation
//    z = e^{4ia} (Knoeppel et al. / Bommes et al. style), minimize sum_E w_ij |z_i - z_j|^2
//    with z fixed to dir^4 on constrained facets (one sparse linear solve, shared by
//    the real and imaginary parts), then z / |z|; frames {a, a + pi/2}.
//  - RandomOrthogonal: a random cross per facet (the paper's Fig. 13, "random").
//  - Random: two independent random directions per facet, possibly nearly flat
//    (Fig. 13, the degenerate start).
//  - PolyVector: the smoothest PolyVector field under the constraints, already skewed
//    where one-direction constraints ask for it (MATH.md sec. 8; polyvector_init_2d.h),
//    with the Smooth cross field where its roots degenerate (3D: polyvector_init_3d.h).
// Fixed directions are then imposed exactly (apply_constraints_2d).
#pragma once
#include <complex>
#include <cstdint>
#include <vector>

#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/energy_2d.h"
#include "skewframe/field/frame_field_2d.h"

namespace skewframe {

enum class InitKind { Smooth, RandomOrthogonal, Random, PolyVector };

struct InitOptions2D {
  InitKind kind = InitKind::PolyVector;  // 2D default; the 3D pipeline's default is Smooth
  std::uint64_t seed = 1;
};

// `curvature` (optional, mesh/curvature.h principal_cross_4): per-facet principal
// crosses of a curved surface, offered to components without constraints as a second
// candidate start beside the smoothest eigenvector field (the lower energy is kept).
FrameField2D init_field_2d(int num_facets, const std::vector<FacetPair>& pairs,
                           const Constraints2D& constraints, const InitOptions2D& opt,
                           const std::vector<std::complex<double>>& curvature = {});

// The Smooth start before the constraints are imposed: frames {a, a + pi/2} from the
// smoothest z = e^{4ia} with z = dir^4 on constrained facets (their first fixed
// direction); a component without constraints is pinned to the x axis at one facet on a
// planar domain, and on a curved surface takes the smoother (after normalization) of the
// connection Laplacian's smallest eigenvector and the curvature-aligned field.
FrameField2D smooth_cross_field_2d(int nf, const std::vector<FacetPair>& pairs, const Constraints2D& C,
                                   const std::vector<std::complex<double>>& curvature = {});

// Sets the fixed directions of every constrained facet; a facet with one fixed
// direction keeps its other direction unless it would coincide with the fixed one
// (then it is made orthogonal).
void apply_constraints_2d(FrameField2D& field, const Constraints2D& constraints);

}  // namespace skewframe
