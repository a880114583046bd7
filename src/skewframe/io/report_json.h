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
// The 3D final descent's repair rule in effect (MboOptions::final_descent,
// repair_iterations, repair_energy_slack; an unbounded slack is null), the "repair"
// entry of report.json's 3D parameters: {final_descent, max_iterations, energy_slack}.
nlohmann::json repair_parameters_json(const MboOptions& mbo);
// report.json "parameters": the optimizer's settings in effect (tau, b, the stop rules,
// phases, warm start, solver and descent), as the CLI and the Python module write them.
nlohmann::json mbo_parameters_json(const MboOptions& mbo);

}  // namespace skewframe
