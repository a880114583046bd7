// Deterministic parallel loops and sums: [0, n) is cut into kChunks fixed blocks,
// statically scheduled on the OpenMP team, and partial sums are added in block order,
// so a result does not depend on the number of threads (the blocks, not the threads,
// fix the order of the additions). Written by hand: OpenMP's reduction clause leaves
// the order of the partial sums to the runtime.
#pragma once

namespace skewframe {

constexpr int kChunks = 64;
inline int chunk_begin(int n, int c) { return static_cast<int>(static_cast<long long>(n) * c / kChunks); }

// Sum of f(k) for k in [0, n), over the kChunks blocks added in order.
template <class F>
double chunked_sum(int n, bool parallel, F&& f) {
  double part[kChunks] = {};
#pragma omp parallel for schedule(static) if (parallel)
  for (int c = 0; c < kChunks; ++c) {
    double s = 0;
    for (int k = chunk_begin(n, c); k < chunk_begin(n, c + 1); ++k) s += f(k);
    part[c] = s;
  }
  double s = 0;
  for (double p : part) s += p;
  return s;
}

}  // namespace skewframe
