// report.json of a field run: energies, iterations, timings, frame statistics,
// constraints and singularities (README, "report.json").
#pragma once
#include <nlohmann/json.hpp>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"

namespace skewframe {

// `parameters` is stored as given (every option used, filled by the caller).
nlohmann::json report_2d(const FieldResult2D& result, const nlohmann::json& parameters);
nlohmann::json report_3d(const FieldResult3D& result, const nlohmann::json& parameters);

}  // namespace skewframe
