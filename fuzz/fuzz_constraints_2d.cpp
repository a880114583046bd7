// libFuzzer target: the 2D user constraints parser on arbitrary text, for a mesh of 16
// triangles. It must either fill constraints (unit directions, at most two per facet)
// or throw InputError.
#include <cmath>

#include "fuzz/fuzz_common.h"
#include "skewframe/field/constraints_2d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skewframe;
  Constraints2D C;
  C.facets.resize(16);
  try {
    parse_user_constraints_2d(fuzz::as_text(data, size), "fuzz-input", 16, C);
  } catch (const InputError&) {
    return 0;
  }
  SKEWFRAME_CHECK(C.facets.size() == 16);
  for (const auto& f : C.facets) {
    SKEWFRAME_CHECK(f.count >= 0 && f.count <= 2);
    for (int i = 0; i < f.count; ++i) SKEWFRAME_CHECK(std::abs(f.dir[i].norm() - 1) < 1e-9);
  }
  return 0;
}
