// The `quad` section of report.json (skewframe quad; README "Quad meshes").
#pragma once
#include <map>
#include <nlohmann/json.hpp>

#include "skewframe/meshing/quad_pipeline_2d.h"
#include "skewframe/meshing/quad_quality.h"

namespace skewframe {

// {"valence": count, ...} of irregular vertices or edges (also the hex section's).
nlohmann::json valence_counts_json(const std::map<int, int>& counts);
// Quality measures only (also used by bench/quad for gmsh's meshes).
nlohmann::json quad_quality_json(const QuadQuality2D& q);
// The whole section: quality, edge lengths, parametrization and extraction facts, times.
nlohmann::json quad_report_json(const QuadResult2D& r, double domain_area);

}  // namespace skewframe
