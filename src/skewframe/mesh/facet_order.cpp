// Breadth-first facet order (facet_order.h). Written by hand: a queue over a CSR
// adjacency; the sparse libraries at hand (Eigen, CHOLMOD) order matrices for fill,
// not a caller's arrays for locality.
#include "skewframe/mesh/facet_order.h"

namespace skewframe {

std::vector<int> breadth_first_order(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> start(n + 1, 0), nbr(2 * pairs.size());
  for (const auto& [i, j] : pairs) {
    ++start[i + 1];
    ++start[j + 1];
  }
  for (int t = 0; t < n; ++t) start[t + 1] += start[t];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const auto& [i, j] : pairs) {
    nbr[fill[i]++] = j;
    nbr[fill[j]++] = i;
  }
  std::vector<int> order;
  order.reserve(n);
  std::vector<char> seen(n, 0);
  for (int root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    order.push_back(root);
    // order doubles as the queue: everything after `head` is still to be expanded.
    for (std::size_t head = order.size() - 1; head < order.size(); ++head) {
      const int t = order[head];
      for (int e = start[t]; e < start[t + 1]; ++e) {
        if (seen[nbr[e]]) continue;
        seen[nbr[e]] = 1;
        order.push_back(nbr[e]);
      }
    }
  }
  return order;
}

}  // namespace skewframe
