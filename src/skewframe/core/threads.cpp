// OpenMP thread count of a computation (see threads.h).
#include "skewframe/core/threads.h"

#include <omp.h>

namespace skewframe {

int resolve_threads(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

ScopedThreads::ScopedThreads(int requested) : previous_(omp_get_max_threads()) {
  omp_set_num_threads(resolve_threads(requested));
  used_ = omp_get_max_threads();
}

ScopedThreads::~ScopedThreads() { omp_set_num_threads(previous_); }

}  // namespace skewframe
