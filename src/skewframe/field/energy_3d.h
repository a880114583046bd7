// Energies of a 3D frame field (Desobry et al., Eqs. 2, 6 and 9; MATH.md secs. 3-4).
//
// State vector X: 9 values per tet, the three directions u, v, w. With the unscaled
// coefficients of Eq. 9, c2 = sum_i Y2(d_i), c4 = sum_i Y4(d_i) (representation/sh_3d.h),
//   E_s(X) = sum_{(i,j) in E} w_ij [ 20.25 lambda |c2_i - c2_j|^2 + |c4_i - c4_j|^2 ]
// so that lambda = 1 is the geometric L2 distance of the frame polynomials, as in 2D
// (the paper's printed convention: printed_lambda = 20.25 lambda). The unit-norm term
// E_b on the free directions of boundary tets is unit_norm_energy (energy_2d.h) with
// dim = 3.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/energy_2d.h"  // EnergyBands
#include "skewframe/field/frame_field_3d.h"
#include "skewframe/field/init_3d.h"    // TetPair
#include "skewframe/field/smoothness_model.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

Eigen::VectorXd pack_field_3d(const FrameField3D& field);
FrameField3D unpack_field_3d(const Eigen::VectorXd& X);

class SmoothnessEnergy3D {
 public:
  SmoothnessEnergy3D(std::vector<TetPair> pairs, int num_facets, double lambda);
  // E_s at X; if grad is non-null, dE_s/dX is ADDED to *grad (size 9K).
  double evaluate(const Eigen::VectorXd& X, Eigen::VectorXd* grad) const;
  // band2 in geometric units (20.25 sum w |dc2|^2), band4 = sum w |dc4|^2;
  // total = lambda band2 + band4 = E_s.
  EnergyBands bands(const Eigen::VectorXd& X) const;
  std::vector<double> facet_density(const Eigen::VectorXd& X) const;
  // The least-squares structure of this energy (for the Gauss-Newton solver):
  // c = (c2, c4), band weights 20.25 lambda (band 2) and 1 (band 4).
  SmoothnessModel model() const;
  double lambda() const { return lambda_; }

 private:
  std::vector<TetPair> pairs_;
  int nf_;
  double lambda_;
};

// Direction slots (slot 3k + i = direction i of tet k) of the free directions of tets
// with a boundary face.
std::vector<int> boundary_free_slots_3d(const TetTopology& topo, const Constraints3D& cons);

}  // namespace skewframe
