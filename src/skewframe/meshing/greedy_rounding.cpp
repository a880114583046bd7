// Greedy rounding with the fold check (see greedy_rounding.h; MIQ Sec. 3.2).
#include "skewframe/meshing/greedy_rounding.h"

#include <cmath>

namespace skewframe {

int greedy_round(Eigen::VectorXd& x, const std::vector<int>& candidates, const std::vector<int>& group,
                 std::vector<char>& fixed, std::vector<LinearRow>& rows, const std::function<double()>& solve,
                 const std::function<int()>& count_flips) {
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

}  // namespace skewframe
