// Every input scripts/fuzz found that crashed, hung or exhausted memory in a reader is
// kept in tests/io/fuzz_regressions/ (named <reader>-<kind>-<hash>) and must now be
// rejected with an InputError naming the problem. Plus the regressions found around
// the fuzzing (gmsh's own binary 2.2 files with parametric nodes).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "skewframe/core/errors.h"
#include "skewframe/io/read_mesh.h"
#include "support/test_domains.h"

namespace fs = std::filesystem;
using namespace skewframe;

namespace {

const fs::path kDir = fs::path(SKEWFRAME_SOURCE_DIR) / "tests/io/fuzz_regressions";

std::string message_of(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// CELLS declaring more cells than its entries hold: the binary block was read past
// its end (heap-buffer-overflow under ASan).
TEST(FuzzRegressions, VtkBinaryCellsBeyondTheirEntries) {
  const std::string msg = message_of((kDir / "vtk-crash-04944ba1.vtk").string());
  EXPECT_NE(msg.find("CELLS: 2 cells do not fit in 5 entries"), std::string::npos) << msg;
}

// Binary 4.1 $Nodes block declaring 2^32 nodes: gmsh allocated 32 GB.
TEST(FuzzRegressions, MshBinaryNodeBlockLargerThanTheFile) {
  const std::string msg = message_of((kDir / "msh-oom-c60c52c2.msh").string());
  EXPECT_NE(msg.find("$Nodes: 4294967296 nodes in a block declared"), std::string::npos) << msg;
}

// Binary 2.2 element block with 1.9e9 tags per element: gmsh allocated 7.7 GB.
TEST(FuzzRegressions, MshBinary22ElementTagsLargerThanTheFile) {
  // Its repeated, mangled $MeshFormat header is refused first now (gmsh's 2.x reader
  // takes every header it meets).
  const std::string msg = message_of((kDir / "msh-oom-ab4988c2.msh").string());
  EXPECT_NE(msg.find("line 13: $MeshFormat does not start its line"), std::string::npos) << msg;
}

// Every regression file, whatever its reader: an InputError, never a crash.
TEST(FuzzRegressions, EveryKeptInputIsAnInputError) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kDir)) {
    if (e.path().filename().string().rfind("msh-pview-", 0) == 0) continue;  // reads as its mesh
    ++n;
    EXPECT_FALSE(message_of(e.path().string()).empty()) << e.path();
  }
  EXPECT_GE(n, 3);
}

// Probing gmsh before initializing it (the old GmshSession did, to detect outside
// initialization) could make gmsh exit(1) from inside its error handler, depending on
// heap state: it did for this file (binary 2.2 with $ParametricNodes), read after the
// file's bytes had been loaded for the pre-checks.
TEST(FuzzRegressions, MshBinary22ParametricNodesReads) {
  test::TempDir dir;
  const std::string geo = test::write_temp_file(
      dir, "box.geo", "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\nMesh.MeshSizeMax = 0.5;\n");
  const std::string msh = dir.file("box.msh");
  const std::string cmd = "gmsh -3 " + geo + " -format msh22 -bin -save_parametric -o " + msh + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0 || !fs::exists(msh)) GTEST_SKIP() << "no gmsh command";
  for (int i = 0; i < 3; ++i) {
    const RawMesh m = read_mesh(msh);
    EXPECT_GT(m.tets.size(), 10u);
  }
}

// Binary 2.2 whose "$Nodes" count line runs into binary bytes ("12\0\0..."), with an
// element block of an unknown type: gmsh allocated gigabytes before checking the type
// (a 15 s timeout under ASan). The count is now read as gmsh reads it (leading
// digits) and the element blocks are walked.
TEST(FuzzRegressions, MshBinary22UnknownElementTypeBlock) {
  // The file repeats its header (mangled) and its node section: refused for that first.
  const std::string msg = message_of((kDir / "msh-timeout-fefe9db8.msh").string());
  EXPECT_NE(msg.find("line 43: $MeshFormat does not start its line"), std::string::npos) << msg;
}

// Binary 2.2 files whose "$Elements" count line is binary bytes: gmsh read an
// undefined count (2.5 GB allocated; under ASan a SEGV in GModel::_readMSH2).
TEST(FuzzRegressions, MshCountLineThatIsNotANumber) {
  for (const char* f : {"msh-oom-ffb25606.msh", "msh-segv-e69ece00.msh"}) {
    const std::string msg = message_of((kDir / f).string());
    EXPECT_NE(msg.find("expected a count on the line after it"), std::string::npos) << f << ": " << msg;
  }
}

// 4.1 node blocks holding more nodes than the section header's total: gmsh 4.8 filled
// an array of the declared total past its end (a heap overflow that corrupted the
// allocator and crashed later reads: the fuzzer's "unreproducible" msh crashes,
// found with valgrind).
TEST(FuzzRegressions, MshNodeBlocksBeyondTheDeclaredTotal) {
  const std::string msg = message_of((kDir / "msh-heapwrite-20e25dbf.msh").string());
  EXPECT_NE(msg.find("line 43: $Nodes: the node blocks hold more nodes than the 12 the section declares"),
            std::string::npos) << msg;
}

// 2.2 element naming node 15 of 14 dense nodes: gmsh 4.8's bound check is off by one
// and read one past its node array. This file is refused at an earlier element now, for
// its partition tags; the node check itself is ReadersTest's past.msh.
TEST(FuzzRegressions, MshElementNodeOnePastTheLast) {
  const std::string msg = message_of((kDir / "msh-heapread-0b297a3d.msh").string());
  EXPECT_NE(msg.find("line 27: $Elements: element 0: 4 tags with a partition count of 2"), std::string::npos) << msg;
}

// 2.2 node line "11 0.6479166666-669074 0.64 0": gmsh's fscanf reads the coordinate as
// two numbers, so the last node became node 0 and node 12 was missing; gmsh 4.8 then
// built triangles on a null node and crashed (SEGV in
// GModel::_associateEntityWithMeshVertices, without sanitizers too). The pre-read walk
// reads numbers as fscanf does and finds the element using the missing node.
TEST(FuzzRegressions, MshNumbersReadAsGmshReadsThem) {
  const std::string msg = message_of((kDir / "msh-nullnode-93c98cd2.msh").string());
  EXPECT_NE(msg.find("line 37: $Elements: element 17 uses node 12, which is not a node of the file"), std::string::npos) << msg;
}

// Binary 4.1 whose byte-order word is 48, not 1: gmsh swaps the bytes of every binary
// value unless the word is exactly 1, so the entity counts it read were 2^58 (a 2^58
// byte allocation). The pre-checks now decide the byte order as gmsh does.
TEST(FuzzRegressions, MshByteOrderDecidedAsGmshDoes) {
  const std::string msg = message_of((kDir / "msh-swap-4067c786.msh").string());
  EXPECT_NE(msg.find("line 5: $Entities declares 288230376151711744 entities"), std::string::npos) << msg;
}

// 2.2 $ParametricNodes with entity dimension 4 (and 924856622): gmsh creates no node
// for a dimension outside 0..3, stores the null one and dereferences it (SEGV in
// GModel::_storeVerticesInEntities).
TEST(FuzzRegressions, MshParametricNodeOfAnUnknownDimension) {
  EXPECT_NE(message_of((kDir / "msh-nullnode-ce63ea28.msh").string())
                .find("line 7: $ParametricNodes0: entity dimension 4 (expected 0 to 3)"),
            std::string::npos);
  EXPECT_NE(message_of((kDir / "msh-nullnode-61d281b9.msh").string())
                .find("$ParametricNodes: entity dimension 924856622 (expected 0 to 3)"),
            std::string::npos);
}

// 2.2 element with 7 tags declaring 8 partitions (ghost partition 0 among them): gmsh
// rebuilt partitions from the ids unchecked and crashed (SEGV in
// PartitionUsingThisSplit).
TEST(FuzzRegressions, MshPartitionTagsOfAnotherLayout) {
  const std::string msg = message_of((kDir / "msh-partition-5b62bb57.msh").string());
  EXPECT_NE(msg.find("line 30: $Elements: element 7: 7 tags with a partition count of 8"), std::string::npos) << msg;
}

// Binary 2.2 elements with three tags: gmsh takes a binary element's third tag as its
// parent element and asserts that the parent exists (abort in _readMSH2).
TEST(FuzzRegressions, MshBinaryThirdTagIsAParent) {
  const std::string msg = message_of((kDir / "msh-parent-41202efc.msh").string());
  EXPECT_NE(msg.find("$Elements: element 0: a third tag of 15 (read as a parent element)"), std::string::npos) << msg;
}

// 2.2 file where one element of 68 has partition tags (partition 10, none of 1..9):
// gmsh's conversion of old partitions read freed memory (a SEGV without sanitizers).
TEST(FuzzRegressions, MshPartitionsNotAsGmshWritesThem) {
  const std::string msg = message_of((kDir / "msh-partition-767c4e31.msh").string());
  EXPECT_NE(msg.find("line 90: $Elements: 1 of the 68 elements have partition tags (all or none expected)"),
            std::string::npos) << msg;
}

// A $NodeData section gmsh's view reader (PView) overflowed a buffer on (heap
// corruption without sanitizers: "malloc(): corrupted top size"). gmsh now reads a
// copy without the post-processing sections: the file reads as its mesh.
TEST(FuzzRegressions, MshViewSectionsAreNotReadByGmsh) {
  const RawMesh m = read_mesh((kDir / "msh-pview-af95dfde.msh").string());
  EXPECT_EQ(m.points.size(), 12u);
}

// A 2.2 element of type 84 ("Line 1", zero order: one node for a two-corner line):
// gmsh 4.8 dereferenced a null element (SEGV in _readMSH2).
TEST(FuzzRegressions, MshZeroOrderElementType) {
  const std::string msg = message_of((kDir / "msh-zeroorder-405d7ce8.msh").string());
  EXPECT_NE(msg.find("line 90: $Elements: element type 84 (Line 1) is not read"), std::string::npos) << msg;
}
