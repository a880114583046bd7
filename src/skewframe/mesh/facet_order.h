// A cache-friendly order of a mesh's facets: breadth first over the facet graph (the
// Cuthill-McKee order without its degree sort), from the lowest-numbered facet of each
// connected component. The field optimizer's kernels gather every facet's neighbours;
// in the order gmsh writes elements, adjacent triangles of the 100k bench plate sit a
// median 4,900 indices apart, and breadth first they sit within two levels of the
// search, whose vectors stay in cache. The optimize phase is 11-13% faster
// (docs/design-2d.md, "Facet order"); a Morton order of the centroids gave the same.
// The order depends on the connectivity alone, so it is the same for a rotated or
// scaled copy of the input. The pipelines optimize in this order and hand every
// per-facet result back in the input's order.
#pragma once
#include <utility>
#include <vector>

namespace skewframe {

// order[k] = the input index of the k-th facet; `pairs` are the adjacent facets, and
// each facet's neighbours are visited in the order the pairs list them.
std::vector<int> breadth_first_order(int n, const std::vector<std::pair<int, int>>& pairs);
// The same from the field's pair lists (FacetPair, TetPair: members i and j).
template <class Pair>
std::vector<int> breadth_first_order(int n, const std::vector<Pair>& pairs) {
  std::vector<std::pair<int, int>> adjacent;
  adjacent.reserve(pairs.size());
  for (const Pair& p : pairs) adjacent.emplace_back(p.i, p.j);
  return breadth_first_order(n, adjacent);
}

// a[order[k]] for k = 0 .. n-1 (input order -> work order).
template <class T>
std::vector<T> gather(const std::vector<T>& a, const std::vector<int>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (int f : order) out.push_back(a[f]);
  return out;
}

// The inverse: out[order[k]] = a[k] (work order -> input order).
template <class T>
std::vector<T> scatter(const std::vector<T>& a, const std::vector<int>& order) {
  std::vector<T> out(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[order[k]] = a[k];
  return out;
}

}  // namespace skewframe
