// Shared body of the libFuzzer targets (fuzz/README in the top README, "Fuzzing").
// A reader must either return a RawMesh whose element indices are all in range, or
// throw InputError; anything else (a crash, a sanitizer report, another exception, a
// hang, an allocation beyond libFuzzer's limit) is a finding. A mesh that comes out is
// also put through the checks the pipelines run next (planar mesh and its topology,
// tet mesh and its topology), which must likewise only throw InputError.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "skewframe/core/errors.h"
#include "skewframe/mesh/raw_mesh.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

inline void check_indices(const RawMesh& m) {
  const auto n = static_cast<long long>(m.points.size());
  auto in = [n](int v) { return v >= 0 && v < n; };
  for (const auto& t : m.triangles)
    for (int v : t) SKEWFRAME_CHECK(in(v));
  for (const auto& t : m.tets)
    for (int v : t) SKEWFRAME_CHECK(in(v));
  for (const auto& l : m.lines)
    for (int v : l) SKEWFRAME_CHECK(in(v));
  for (int v : m.corners) SKEWFRAME_CHECK(in(v));
  SKEWFRAME_CHECK(m.triangle_tags.empty() || m.triangle_tags.size() == m.triangles.size());
  SKEWFRAME_CHECK(m.line_tags.empty() || m.line_tags.size() == m.lines.size());
}

// The mesh checks after reading (bounded: the fuzzer's inputs are small).
inline void check_mesh(const RawMesh& m) {
  if (!m.triangles.empty()) {
    try {
      const TriMesh2D tri = planar_tri_mesh(m);
      build_tri_topology(tri);
    } catch (const InputError&) {
    }
  }
  if (!m.tets.empty()) {
    try {
      const TetMesh tet = build_tet_mesh(m);
      build_tet_topology(tet);
    } catch (const InputError&) {
    }
  }
}

template <class Read>
int run_reader(Read&& read) {
  RawMesh m;
  try {
    m = read();
  } catch (const InputError&) {
    return 0;  // the expected answer to bad input
  }
  check_indices(m);
  check_mesh(m);
  return 0;
}

}  // namespace skewframe::fuzz
