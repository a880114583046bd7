#include "skewframe/core/errors.h"

#include <cstdio>
#include <cstdlib>

namespace skewframe {

void invariant_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "skewframe: internal error: invariant '%s' failed at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace skewframe
