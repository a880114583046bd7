// Integer-grid map of a tetrahedral mesh guided by a 3D non-orthogonal frame field: a
// parametrization f: tets -> R^3 whose integer iso-surfaces are the faces of a hex mesh
// aligned with the frames. The method is the volumetric counterpart of mixed-integer
// quadrangulation (Nieser, Reitebuch, Polthier, "CubeCover - Parameterization of 3D
// Volumes", SGP 2011, Sec. 3-5; Bommes et al., "Integer-Grid Maps for Reliable Quad
// Meshing", SIGGRAPH 2013, Eqs. 1-3, in 3D), adapted to non-orthogonal frames:
//  - the 3D frame directions (u, v, w) of a tet are the NORMALS of the hexes' faces, i.e.
//    the gradients of the three coordinates (MATH.md sec. 3 "3D boundary",
//    frame_field_3d.h), so the target Jacobian is J_t = [u v w]^T / H: its rows are the
//    frame directions scaled by 1/H, and the layers of hexes are H apart along each
//    direction (for an orthonormal frame this equals [u v w]^{-1} / H, the dual-basis
//    form of the 2D map, whose frames are edge directions);
//  - frames are made right-handed (det [u v w] > 0) and combed along a dual BFS tree by
//    the element P of the chiral octahedral group (the 24 signed permutation matrices of
//    determinant +1) minimising |F_o P - F_t|_F (CubeCover Sec. 4, matchings of skewed
//    frames compare the permuted, signed frame vectors themselves);
//  - the holonomy of an interior edge is the product of the face matchings around it;
//    an edge whose holonomy is not the identity is singular;
//  - energy: sum_t vol_t |grad f_t - J_t|_F^2 (CubeCover Eq. 3 with the skewed target);
//  - constraints: each boundary face lies on an iso-surface of the coordinate whose
//    frame direction is closest to its normal; boundary faces joined by boundary edges
//    with the same coordinate share one unknown (a patch), rounded to an integer, so
//    feature curves and corners, where patches of different coordinates meet, become
//    integer in two and three coordinates;
//  - greedy rounding (MIQ Sec. 3.2): solve, fix the patch unknown closest to an integer
//    (to the other neighbouring integer when the nearer one folds more tets), re-solve;
//    the cut map first tries batches of its candidates nearest to integers, one solve
//    per batch (greedy_rounding.h).
// The constraints are imposed exactly by elimination: the unknowns are the classes of
// (vertex, coordinate) pairs a patch ties together, rounded ones move to the right-hand
// side, and every solve is a sparse SPD system factored by Eigen's SimplicialLDLT.
// Written by hand because no Debian package offers a mixed-integer volume
// parametrization (CubeCover, CoMISo and libigl's MIQ are not packaged).
//
// Fields without singular edges on simply connected domains: every face matching is the
// identity after combing and one global chart holds the whole mesh (no cut; the solve
// decouples into three systems). Otherwise (singular edges, or a domain that is not
// simply connected) the cut map of cut_map() in the .cpp: the non-tree faces pruned to a
// cut, per-corner unknowns, integer transitions across the cut, singular-edge vertices
// integer in the coordinates their holonomy turns (CubeCover Sec. 5); allow_cuts = false
// reports the singular edges instead (ok = false).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "skewframe/core/types.h"
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

struct GridMapOptions3D {
  double edge_length = 0;  // H > 0: the distance between hex layers (parametric unit)
  bool allow_cuts = true;  // fields with singular edges: the cut map (see below); false: report only
};

struct GridMap3D {
  bool ok = false;                       // the map was computed (no singular edge, no unmatched face)
  std::string failure;                   // why not, one line
  std::vector<std::array<Vec3, 4>> f;    // #K x 4: parametric coordinates of each tet corner
  std::vector<Eigen::Matrix3d> frame;    // #K: combed frame, columns (u, v, w), det > 0
  std::vector<int> singular_edges;       // interior edges whose holonomy is not the identity
  int unmatched_faces = 0;               // interior faces whose matching is not the identity after combing
  std::vector<int> boundary_coordinate;  // per boundary face (TetTopology::boundary_faces order): 0, 1 or 2
  int patches = 0;                       // integer unknowns (boundary patches)
  int rounding_steps = 0;
  int flipped_tets = 0;                  // det of the parametric tet < 0 (folds)
  int degenerate_tets = 0;               // det 0 (within 1e-9 of the mean |det|): collapsed, not folded
  std::vector<int> flipped;              // their ids (the first 100)
  double max_constraint_residual = 0;    // largest |f_c - round(f_c)| over constrained corners
  // The cut map (fields with singular edges): per face, the transition from the chart of
  // face_tets[f][1] to that of face_tets[f][0], x_0 = Q x_1 + T (Q = the group element
  // face_matching[f], T = face_translation[f], integer); identity and 0 off the cut.
  bool cut = false;
  int cut_faces = 0;
  std::vector<int> face_matching;
  std::vector<Vec3> face_translation;
};

// The 24 rotations of the cube as signed permutation matrices (det +1).
const std::vector<Eigen::Matrix3d>& chiral_octahedral_group();
// The element P of the group minimising |B P - A|_F (A, B: frames as columns).
int best_matching_3d(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

// Throws UsageError when H <= 0, NumericalError when a solve fails; a degenerate frame is
// a failure (ok = false, `failure` says where).
GridMap3D integer_grid_map_3d(const TetMesh& mesh, const TetTopology& topo, const FrameField3D& field,
                              const GridMapOptions3D& opt);

}  // namespace skewframe
