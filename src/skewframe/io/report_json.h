// report.json of a field run: energies, iterations, timings, frame statistics,
// constraints and singularities (README, "report.json").
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"

namespace skewframe {

// `parameters` is stored as given (every option used, filled by the caller).
nlohmann::json report_2d(const FieldResult2D& result, const nlohmann::json& parameters);
nlohmann::json report_3d(const FieldResult3D& result, const nlohmann::json& parameters);

// Adds parameters.mesh_size (the target edge length the model was meshed at, null for
// an input mesh or a .geo file's own sizes) and parameters.mesh_size_rule (why).
void add_mesh_size(nlohmann::json& parameters, double mesh_size, const std::string& rule);

}  // namespace skewframe
