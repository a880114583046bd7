// Energies of a 2D frame field (Desobry et al., Eqs. 2 and 6; MATH.md sec. 4).
//
// State vector X: 4 values per facet, (ub1, ub2, vb1, vb2) in double-angle variables.
//   E_s(X) = sum_{(i,j) in E} w_ij [ lambda |c2_i - c2_j|^2 + |c4_i - c4_j|^2 ]   (Eq. 2)
//   E_b(X) = sum over boundary facets, over their free directions x: (|x|^2 - 1)^2
// with c = frame_coefficients_2d (representation/fourier_2d.h). On a curved surface c_j
// is first transported into facet i's tangent basis, band k turned by e^{-i k t_ij}
// (MATH.md sec. 9; t_ij = FacetPair::angle); a planar domain has every t_ij = 0 and
// skips the rotation. Pair weights w_ij are 1
// (uniform, the paper's Eq. 2) or the shared edge length over the distance between
// the two centroids (geometric: a discrete Dirichlet energy, mesh-independent).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/frame_field_2d.h"
#include "skewframe/field/smoothness_model.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"
#include "skewframe/representation/fourier_2d.h"

namespace skewframe {

enum class PairWeighting { Uniform, Geometric };

struct FacetPair {
  int i, j;
  double w;
  // Connection angle t_ij of the pair (TriMesh2D::connection_angle; 0 on planar domains).
  double angle = 0;
};

std::vector<FacetPair> facet_pairs_2d(const TriMesh2D& mesh, const TriTopology& topo,
                                      PairWeighting weighting);

Eigen::VectorXd pack_field_2d(const FrameField2D& field);
FrameField2D unpack_field_2d(const Eigen::VectorXd& X);

struct EnergyBands {
  double total = 0, band2 = 0, band4 = 0;  // total = lambda * band2 + band4
};

class SmoothnessEnergy2D {
 public:
  SmoothnessEnergy2D(std::vector<FacetPair> pairs, int num_facets, double lambda,
                     FourierOptions fourier);
  // E_s at X; if grad is non-null, dE_s/dX is ADDED to *grad (size 4F).
  double evaluate(const Eigen::VectorXd& X, Eigen::VectorXd* grad) const;
  EnergyBands bands(const Eigen::VectorXd& X) const;
  // Each pair's term split half and half between its two facets (sums to E_s).
  std::vector<double> facet_density(const Eigen::VectorXd& X) const;

  // The least-squares structure of this energy (for the Gauss-Newton solver).
  SmoothnessModel model() const;

  double lambda() const { return lambda_; }
  const std::vector<FacetPair>& pairs() const { return pairs_; }
  int num_facets() const { return nf_; }

 private:
  std::vector<FacetPair> pairs_;
  int nf_;
  double lambda_;
  FourierOptions fourier_;
  std::vector<Vec4> rot_;  // per pair: band_rotation_2d(angle); empty when every angle is 0
  Vec4 seen(const std::vector<Vec4>& c, std::size_t p) const {
    return rot_.empty() ? c[pairs_[p].j] : transport_coefficients_2d(c[pairs_[p].j], rot_[p]);
  }
};

// Indices (into X, in units of 2: slot s covers X[2s], X[2s+1]) of the free directions
// of boundary facets (facets with a boundary edge): slot 2t is ub of facet t, 2t+1 vb.
std::vector<int> boundary_free_slots_2d(const TriTopology& topo, const Constraints2D& cons);

// weight * E_b over the given direction slots (slot s = X[dim*s .. dim*s+dim-1]), in
// 2D or 3D; adds its gradient to *grad if non-null.
double unit_norm_energy(const Eigen::VectorXd& X, const std::vector<int>& slots,
                        Eigen::VectorXd* grad, double weight = 1.0, int dim = 2);

}  // namespace skewframe
