// Connection Laplacian preconditioner of 2D fields on curved surfaces (see
// connection_laplacian.h; Knoeppel et al. 2013).
#include "skewframe/field/connection_laplacian.h"

#include "skewframe/field/descend_detail.h"
#include "skewframe/field/sparse_cholesky.h"

namespace skewframe {

bool ConnectionLaplacian2D::needed(const SmoothnessModel& model, int dim) {
  if (dim != 2 || model.transport_orders.empty()) return false;
  for (const auto& p : model.pairs)
    if (p.angle != 0) return true;
  return false;
}

ConnectionLaplacian2D::ConnectionLaplacian2D(const SmoothnessModel& model, const std::vector<int>& free_slots,
                                             const Eigen::VectorXd& X) {
  const Eigen::Index n = X.size();
  using Cx = std::complex<double>;
  const int slots = model.vars / 2;  // 2: ub, vb
  row_.assign(static_cast<std::size_t>(n / 2), -1);
  for (int s : free_slots) { row_[s] = static_cast<int>(slot_.size()); slot_.push_back(s); }
  const int m = static_cast<int>(slot_.size());
  if (m == 0) return;
  std::vector<Eigen::Triplet<Cx>> trip;
  std::vector<double> diag(m, 0.0);
  for (const auto& p : model.pairs) {
    const Cx r = std::polar(1.0, -2 * p.angle);
    // Slot a of i against the slot of j that holds the same direction (the slots carry
    // no order).
    int perm[3] = {0, 1, 2};
    double sign[3];
    descend_detail::match_slots(X, 2, model.vars, p.i, p.j, p.angle, perm, sign);
    for (int a = 0; a < slots; ++a) {
      const int ri = row_[static_cast<std::size_t>(p.i) * slots + a], rj = row_[static_cast<std::size_t>(p.j) * slots + perm[a]];
      if (ri >= 0) diag[ri] += p.w;
      if (rj >= 0) diag[rj] += p.w;
      if (ri >= 0 && rj >= 0) {
        trip.emplace_back(ri, rj, -p.w * r);
        trip.emplace_back(rj, ri, -p.w * std::conj(r));
      }
    }
  }
  double sum = 0;
  for (double d : diag) sum += d;
  const double shift = 1e-4 * sum / m;
  for (int k = 0; k < m; ++k) trip.emplace_back(k, k, diag[k] + shift);
  Eigen::SparseMatrix<Cx> M(m, m);
  M.setFromTriplets(trip.begin(), trip.end());
  configure_cholmod(ldlt_, kSupernodalSwitch);
  ldlt_.compute(M);
  ok_ = ldlt_.info() == Eigen::Success;
}

void ConnectionLaplacian2D::apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  Eigen::VectorXcd rhs(static_cast<Eigen::Index>(slot_.size()));
  for (std::size_t r = 0; r < slot_.size(); ++r) rhs[static_cast<Eigen::Index>(r)] = {v[2 * slot_[r]], v[2 * slot_[r] + 1]};
  const Eigen::VectorXcd sol = ldlt_.solve(rhs);
  out.setZero(v.size());
  for (std::size_t r = 0; r < slot_.size(); ++r) {
    out[2 * slot_[r]] = sol[static_cast<Eigen::Index>(r)].real();
    out[2 * slot_[r] + 1] = sol[static_cast<Eigen::Index>(r)].imag();
  }
}

}  // namespace skewframe
