// Greedy rounding with the fold check (see greedy_rounding.h; MIQ Sec. 3.2).
#include "skewframe/meshing/greedy_rounding.h"

#include <algorithm>
#include <cmath>

#include "skewframe/core/errors.h"

namespace skewframe {

ConstrainedSolve::ConstrainedSolve(const SpMat& H, const Eigen::VectorXd& g, double W, double reg,
                                   int multiplier_iterations, std::string what)
    : H_(H), g_(g), W_(W), reg_(H.rows(), H.cols()), iterations_(multiplier_iterations), what_(std::move(what)) {
  reg_.setIdentity();
  reg_ *= reg;
}

double ConstrainedSolve::operator()(const std::vector<LinearRow>& rows, Eigen::VectorXd& x) {
  const int m = static_cast<int>(rows.size()), n = static_cast<int>(H_.cols());
  std::vector<Eigen::Triplet<double>> ct;
  Eigen::VectorXd d(m);
  for (int i = 0; i < m; ++i) {
    for (auto [j, a] : rows[i].terms) ct.emplace_back(i, j, a);
    d[i] = rows[i].rhs;
  }
  SpMat C(m, n);
  C.setFromTriplets(ct.begin(), ct.end());
  SpMat M = H_ + reg_ + W_ * SpMat(C.transpose()) * C;
  if (!analyzed_) {
    solver_.analyzePattern(M);
    analyzed_ = true;
  }
  solver_.factorize(M);
  if (solver_.info() != Eigen::Success) {
    solver_.compute(M);
    if (solver_.info() != Eigen::Success) throw NumericalError(what_ + ": the constrained least-squares factorization failed");
  }
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
  for (int it = 0; it <= iterations_; ++it) {
    x = solver_.solve(g_ + C.transpose() * (W_ * d - y));
    y += W_ * (C * x - d);
  }
  if (!x.allFinite()) throw NumericalError(what_ + ": the solve produced NaN or Inf");
  return m ? (C * x - d).cwiseAbs().maxCoeff() : 0.0;
}

int greedy_round(Eigen::VectorXd& x, const std::vector<int>& candidates, const std::vector<int>& group,
                 std::vector<char>& fixed, std::vector<LinearRow>& rows, const std::function<double()>& solve,
                 const std::function<int()>& count_flips, int batch) {
  constexpr double kConflict = 1e-6;
  auto fix = [&](int j, double value) {
    fixed[j] = 1;
    rows.push_back({{{j, 1.0}}, value});
  };
  solve();
  int flips = count_flips();
  int steps = 0;
  for (;;) {
    int best = -1, bg = 1 << 30;
    double bd = 1e300;
    for (int j : candidates) {
      if (fixed[j]) continue;
      const double dist = std::abs(x[j] - std::round(x[j]));
      if (dist < 1e-9) {
        fix(j, std::round(x[j]));
        continue;
      }
      if (group[j] < bg || (group[j] == bg && dist < bd)) {
        bd = dist;
        best = j;
        bg = group[j];
      }
    }
    if (best < 0) break;
    if (batch > 1) {
      // The `batch` unfixed candidates of the lowest group nearest to integers, fixed
      // together and solved once; kept when the constraints hold and no more elements
      // fold, else undone and the batch halved (the single rounding below goes on).
      std::vector<std::pair<double, int>> near_ones;
      for (int j : candidates)
        if (!fixed[j] && group[j] == bg) near_ones.push_back({std::abs(x[j] - std::round(x[j])), j});
      if (static_cast<int>(near_ones.size()) > 1) {
        const int k = std::min(batch, static_cast<int>(near_ones.size()));
        std::partial_sort(near_ones.begin(), near_ones.begin() + k, near_ones.end());
        const Eigen::VectorXd x_before = x;
        for (int i = 0; i < k; ++i) fix(near_ones[i].second, std::round(x[near_ones[i].second]));
        const double residual = solve();
        const int f = residual <= kConflict ? count_flips() : -1;
        if (f >= 0 && f <= flips) {
          flips = f;
          ++steps;
          continue;
        }
        for (int i = 0; i < k; ++i) {
          rows.pop_back();
          fixed[near_ones[i].second] = 0;
        }
        x = x_before;
        batch /= 2;
      }
    }
    const double near = std::round(x[best]);
    const double other = x[best] > near ? near + 1 : near - 1;
    const Eigen::VectorXd x_before = x;
    fix(best, near);
    if (solve() > kConflict) {  // implied by the constraints: drop it
      rows.pop_back();
      x = x_before;
      continue;
    }
    int f_near = count_flips();
    if (f_near > flips) {
      const Eigen::VectorXd x_near = x;
      rows.back().rhs = other;
      const double residual = solve();
      const int f_other = count_flips();
      if (f_other < f_near && residual <= kConflict) {
        f_near = f_other;
      } else {
        rows.back().rhs = near;
        x = x_near;
      }
    }
    flips = f_near;
    ++steps;
  }
  solve();
  return steps;
}

RowClasses row_classes(int n, const std::vector<LinearRow>& rows) {
  // Union-find with x_i = s_i x_parent + c_i; node n is the constant 0 (the fixed class).
  std::vector<int> parent(n + 1);
  std::vector<double> s(n + 1, 1.0), c(n + 1, 0.0);
  for (int i = 0; i <= n; ++i) parent[i] = i;
  std::vector<int> path;
  auto find = [&](int i) {  // with path compression, iterative (chains run along whole cuts)
    path.clear();
    while (parent[i] != i) { path.push_back(i); i = parent[i]; }
    // From the node next to the root down: each one's parent already points at the root.
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const int j = *it, p = parent[j];
      if (p != i) {
        c[j] = s[j] * c[p] + c[j];
        s[j] = s[j] * s[p];
      }
      parent[j] = i;
    }
    return i;
  };
  const int ground = n;
  std::vector<char> done(rows.size(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      if (done[k]) continue;
      // sum_j a_j x_j = rhs with x_j = s_j x_r + c_j: coefficients per root.
      std::vector<std::pair<int, double>> t;
      double rhs = rows[k].rhs;
      for (const auto& [j, a] : rows[k].terms) {
        const int r = find(j);
        rhs -= a * c[j];
        if (r == ground) continue;
        bool merged = false;
        for (auto& [q, b] : t) if (q == r) { b += a * s[j]; merged = true; }
        if (!merged) t.push_back({r, a * s[j]});
      }
      t.erase(std::remove_if(t.begin(), t.end(), [](const auto& q) { return std::abs(q.second) <= 1e-12; }), t.end());
      if (t.empty()) {
        done[k] = 1;
      } else if (t.size() == 1) {  // x_r = rhs / a
        const int r = t[0].first;
        parent[r] = ground;
        s[r] = 1;
        c[r] = rhs / t[0].second;
        done[k] = 1;
        changed = true;
      } else if (t.size() == 2 && std::abs(std::abs(t[0].second) - std::abs(t[1].second)) <= 1e-12) {
        // a0 x0 + a1 x1 = rhs: x0 = -(a1 / a0) x1 + rhs / a0
        const int r = t[0].first;
        parent[r] = t[1].first;
        s[r] = -t[1].second / t[0].second;
        c[r] = rhs / t[0].second;
        done[k] = 1;
        changed = true;
      }
    }
  }
  RowClasses R;
  R.root.resize(n);
  R.sign.resize(n);
  R.offset.resize(n);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    R.root[i] = r == ground ? -1 : r;
    R.sign[i] = r == ground ? 0.0 : s[i];
    R.offset[i] = c[i];
  }
  return R;
}

}  // namespace skewframe
