// See sparse_cholesky.h.
#include "skewframe/field/sparse_cholesky.h"

#include <dlfcn.h>

namespace skewframe {

void single_threaded_blas() {
  static const bool done = [] {
    using SetThreads = void (*)(int);
    if (auto* f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(1);
    return true;
  }();
  (void)done;
}

bool DefiniteCholesky::positive_definite() const {
  const cholmod_factor* L = m_cholmodFactor;
  if (L == nullptr || info() != Eigen::Success) return false;
  if (L->is_super || L->is_ll) return true;
  const auto* p = static_cast<const int*>(L->p);
  const auto* x = static_cast<const double*>(L->x);
  for (std::size_t j = 0; j < L->n; ++j)
    if (!(x[p[j]] > 0)) return false;  // simplicial LDL^T: D_jj leads column j
  return true;
}

}  // namespace skewframe
