// libFuzzer target: read_msh (the gmsh SDK behind our pre-checks) on arbitrary bytes,
// written to a temporary .msh file per input (gmsh reads files only). Every call opens
// and closes its own GmshSession, so no gmsh state carries over from one input to the
// next; gmsh itself is not instrumented, so coverage guides only our code around it.
#include <unistd.h>

#include <cstdio>
#include <string>

#include "fuzz/fuzz_common.h"
#include "skewframe/io/read_mesh.h"

namespace {

std::string temp_path() {
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  return std::string(dir) + "/skewframe-fuzz-" + std::to_string(getpid()) + ".msh";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = temp_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  const int r = skewframe::fuzz::run_reader([&] { return skewframe::read_msh(path); });
  std::remove(path.c_str());
  return r;
}
