// Runs a fuzz target's LLVMFuzzerTestOneInput on the files named on the command line,
// in one process and without libFuzzer or sanitizers, so that valgrind can watch it:
// ASan sees the code it instruments only, not gmsh's, and a heap overflow inside gmsh
// surfaces under ASan as a crash in some later input. valgrind reports the bad access
// itself; the "input:" line printed before each input names the file that caused it.
// Built as fuzz_replay_<target> (top CMakeLists) and run by scripts/fuzz.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "fuzz_replay: cannot open %s\n", argv[i]);
      return 2;
    }
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "input: %s\n", argv[i]);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  return 0;
}
