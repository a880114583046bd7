// The least-squares structure of the smoothness energy (Desobry et al. Eq. 2; MATH.md
// sec. 4), shared by 2D and 3D, for solvers that exploit it (field/gauss_newton.h):
//   E_s(X) = sum_{(i,j)} w_ij (c_i - c_j)^T B (c_i - c_j),   B = diag(band_weight),
// with c_t = c(x_t) the K coefficients of facet t, a function of its V variables only
// (2D: K = 4, V = 4, c from fourier_2d; 3D: K = 14, V = 9, c from sh_3d).
#pragma once
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace skewframe {

struct WeightedPair {
  int i, j;
  double w;
};

struct SmoothnessModel {
  int coeffs = 0;                // K, coefficients per facet
  int vars = 0;                  // V, variables per facet
  Eigen::VectorXd band_weight;   // size K: the diagonal of B
  std::vector<WeightedPair> pairs;
  // c (size K) and, if J is non-null, the K x V Jacobian (column-major) of one facet
  // from its V variables x.
  std::function<void(const double* x, double* c, double* J)> coefficients;
};

}  // namespace skewframe
