// The least-squares structure of the smoothness energy (Desobry et al. Eq. 2; MATH.md
// sec. 4), shared by 2D and 3D, for solvers that exploit it (field/gauss_newton.h):
//   E_s(X) = sum_{(i,j)} w_ij (c_i - c_j)^T B (c_i - c_j),   B = diag(band_weight),
// with c_t = c(x_t) the K coefficients of facet t, a function of its V variables only
// (2D: K = 4, V = 4, c from fourier_2d; 3D: K = 14, V = 9, c from sh_3d).
// On a curved surface (MATH.md sec. 9) c_j is transported into i's tangent basis first:
// coefficient pair (2q, 2q + 1) as a complex number times e^{-i k_q t_ij}, k_q =
// transport_orders[q], t_ij = WeightedPair::angle (0 on planar domains and in 3D).
#pragma once
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace skewframe {

struct WeightedPair {
  int i, j;
  double w;
  double angle = 0;  // connection angle t_ij (2D surfaces; see energy_2d.h FacetPair)
};

struct SmoothnessModel {
  int coeffs = 0;                // K, coefficients per facet
  int vars = 0;                  // V, variables per facet
  Eigen::VectorXd band_weight;   // size K: the diagonal of B
  std::vector<WeightedPair> pairs;
  std::vector<int> transport_orders;  // per coefficient pair (2D: {2, 4}); empty: none
  // c (size K) and, if J is non-null, the K x V Jacobian (column-major) of one facet
  // from its V variables x.
  std::function<void(const double* x, double* c, double* J)> coefficients;
};

}  // namespace skewframe
