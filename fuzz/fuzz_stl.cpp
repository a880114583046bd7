// libFuzzer target: parse_stl on arbitrary bytes (see fuzz_common.h).
#include "fuzz/fuzz_common.h"
#include "skewframe/io/read_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return skewframe::fuzz::run_reader(
      [&] { return skewframe::parse_stl(skewframe::fuzz::as_text(data, size), "fuzz-input"); });
}
