// libFuzzer target: the 3D user constraints parser on arbitrary text, for a mesh of 16
// tets. It must either fill constraints (unit, independent directions, at most three
// per tet) or throw InputError.
#include <cmath>

#include "fuzz/fuzz_common.h"
#include "skewframe/field/constraints_3d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skewframe;
  Constraints3D C;
  try {
    parse_user_constraints_3d(fuzz::as_text(data, size), "fuzz-input", 16, C);
  } catch (const InputError&) {
    return 0;
  }
  SKEWFRAME_CHECK(C.facets.size() == 16);
  for (const auto& f : C.facets) {
    SKEWFRAME_CHECK(f.count >= 0 && f.count <= 3);
    for (int i = 0; i < f.count; ++i) SKEWFRAME_CHECK(std::abs(f.dir[i].norm() - 1) < 1e-9);
  }
  return 0;
}
