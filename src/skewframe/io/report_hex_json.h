// The `hex` section of report.json (skewframe hex; README "Hex meshes").
#pragma once
#include <nlohmann/json.hpp>

#include "skewframe/meshing/hex_pipeline_3d.h"
#include "skewframe/meshing/hex_quality.h"

namespace skewframe {

// Counts, quality and fit only (also used by bench/hex for gmsh's meshes).
nlohmann::json hex_quality_json(const HexQuality3D& q);
// The whole section: quality and fit, edge lengths, parametrization and extraction facts, times.
nlohmann::json hex_report_json(const HexResult3D& r);

}  // namespace skewframe
