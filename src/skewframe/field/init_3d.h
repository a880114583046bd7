// Initial 3D fields for the MBO scheme (Desobry et al. Sec. 2.3 and 3, "initialization";
// MATH.md sec. 4):
//  - Smooth: the smooth octahedral field of Ray, Sokolov and Levy 2016 ("Practical 3D
//    frame field generation", their initialization): a band-4 vector q (9 values) per
//    tet from one sparse linear least-squares solve of the Dirichlet energy
//    sum_E w_ij |q_i - q_j|^2 (conjugate gradients) with
//      * boundary tets (one fixed direction n) restricted to the band-4 vectors of the
//        octahedral frames that have n as an axis, q = D(R_n) (h0 + c h4 + s h_-4)
//        (boundary_family_band4; (c, s) = (cos 4t, sin 4t) is the frame rotated by t
//        about n), (c, s) the two unknowns, the zonal part h0 held at full strength so
//        that the solution is never zero;
//      * fully constrained tets (two or three fixed directions) held at the band-4
//        vector of the nearest rotation to their fixed directions;
//      * interior tets free (9 unknowns);
//    then every q is projected onto the nearest rotated reference frame
//    (project_to_octahedral_frame; boundary tets within their family), then a few
//    smoothing sweeps (10, Jacobi) q_i <- projection(q_i + weighted mean of the
//    neighbours' frames), boundary tets re-projected within their family, fully
//    constrained ones fixed. Output: the three columns of each rotation.
//  - RandomOrthogonal: a random rotation per tet (Fig. 13, "random"); on tets with one
//    fixed direction its two free directions are made perpendicular to it (the nearest
//    orthonormal pair), with two the free one is their cross product, so frames stay
//    orthonormal wherever the fixed directions are.
//  - Random: three independent random unit directions per tet, possibly nearly flat
//    (Fig. 13, the degenerate start).
// Fixed directions are then imposed exactly (apply_constraints_3d). Deterministic for a
// given seed. InitKind::PolyVector: the 3D PolyVector start (polyvector_init_3d.h) from
// the smooth one; the pipeline keeps it only where its energy is lower (pipeline_3d.h).
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/energy_2d.h"  // PairWeighting
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/field/init_2d.h"    // InitKind, InitOptions2D
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/representation/sh_3d.h"

namespace skewframe {

// An adjacent tet pair (an interior face) with its smoothness weight.
struct TetPair {
  int i, j;
  double w;
};

// Uniform: w = 1 (Desobry et al. Eq. 2); Geometric: w = face area / distance between
// the two tet centroids (a discrete Dirichlet energy, MATH.md sec. 4).
std::vector<TetPair> facet_pairs_3d(const TetMesh& mesh, const TetTopology& topo,
                                    PairWeighting weighting);

FrameField3D init_field_3d(const TetMesh& mesh, const TetTopology& topo,
                           const std::vector<TetPair>& pairs, const Constraints3D& constraints,
                           const InitOptions2D& opt);

// Sets dirs[k][0..count-1] to the fixed directions of every constrained tet. The free
// directions (count 1 or 2) are the field's own ones (for count 1 the two least aligned
// with the fixed direction, for count 2 the one most transversal to the plane of the
// fixed two), kept unless the frame would be degenerate (two lines closer than 10 deg or
// a direction within about 10 deg of the plane of the other two); then they are
// completed orthogonally: count 1, the orthonormal pair perpendicular to the fixed
// direction closest to the field's two; count 2, the normalized cross product.
void apply_constraints_3d(FrameField3D& field, const Constraints3D& constraints);

// ---- Building blocks of the smooth initialization (exposed for tests) ----

// Band-4 angular momentum generators: L_k = d/dtheta D(exp(theta [e_k]x)) at theta = 0,
// i.e. L_k sh4(p) = J4(p) (e_k x p) for every p. Skew-symmetric 9 x 9.
const std::array<Mat9, 3>& band4_generators();

// A rotation mapping z to the unit vector n (any one will do: the boundary family is
// the same set for every choice; this one is the minimal rotation for n.z >= -1/2 and
// the minimal rotation to -n after a half turn about x otherwise).
Eigen::Matrix3d rotation_z_to(const Vec3& n);

// The rotation about z by angle t.
Eigen::Matrix3d rotation_about_z(double t);

// The boundary family basis: D(R_z(t)) ref = h0 + cos(4t) h4 + sin(4t) h_-4, derived
// numerically from reference_octahedral_band4() and band4_rotation().
struct OctahedralZFamily {
  Vec9 h0, h4, hm4;
};
const OctahedralZFamily& octahedral_z_family();

// q = D(R_n) (h0 + c h4 + s h_-4); equals D(R_n R_z(t)) ref for (c, s) = (cos 4t, sin 4t).
Vec9 boundary_family_band4(const Vec3& n, double c, double s);

// The frame rotation R_n R_z(t) whose band-4 vector is nearest to q among the frames
// with n as an axis (t = atan2(<q', h_-4>, <q', h4>) / 4, q' = D(R_n)^T q). Its third
// column is n.
Eigen::Matrix3d project_to_boundary_family(const Vec3& n, const Vec9& q);

// The rotation Q maximizing <D(Q) ref, q> (the nearest rotated reference frame for
// |q| = |ref|): Newton ascent with the generators from several starts (identity, and
// the frame read off the largest values of the polynomial <q, sh4(p)> over sample
// directions p), keeping the best. Defined up to the octahedral symmetry.
Eigen::Matrix3d project_to_octahedral_frame(const Vec9& q);
// Local version: Newton ascent from `start` only.
Eigen::Matrix3d refine_octahedral_frame(const Vec9& q, const Eigen::Matrix3d& start);

// The rotation nearest to the (unit) fixed directions of a fully constrained tet
// (count 2: completed by their cross product; polar decomposition, det +1).
Eigen::Matrix3d nearest_rotation_to_directions(const std::array<Vec3, 3>& dirs, int count);

}  // namespace skewframe
