// Builds the JSON report of a 2D field run.
#include "skewframe/io/report_json.h"

namespace skewframe {

nlohmann::json report_2d(const FieldResult2D& R, const nlohmann::json& parameters) {
  using nlohmann::json;
  json j;
  j["dim"] = 2;
  j["input"] = R.mesh.source;
  j["facets"] = R.mesh.num_facets();
  j["vertices"] = R.mesh.num_vertices();
  j["components"] = R.topo.num_components;
  j["boundary_loops"] = R.topo.boundary_loops.size();
  j["parameters"] = parameters;
  j["energy"] = {{"initial", R.mbo.initial_energy},
                 {"final", R.mbo.final_energy},
                 {"band2", R.final_bands.band2},
                 {"band4", R.final_bands.band4},
                 {"initial_band2", R.initial_bands.band2},
                 {"initial_band4", R.initial_bands.band4}};
  json its = json::array();
  for (const auto& it : R.mbo.iterations) {
    its.push_back({{"iteration", it.iteration}, {"energy", it.energy}, {"tau", it.tau},
                   {"inner_iterations", it.inner_iterations},
                   {"phase", it.descend ? "descend" : "explore"}});
  }
  j["iterations"] = its;
  j["mbo"] = {{"iterations", R.mbo.iterations.size()},
              {"rejected_steps", R.mbo.rejected_steps},
              {"stop_reason", R.mbo.stop_reason}};
  json tm = json::object();
  for (const auto& [k, v] : R.timings_s) tm[k] = v;
  j["timings_s"] = tm;
  j["frames"] = {{"min_angle_deg", R.stats.min_angle_deg},
                 {"mean_angle_deg", R.stats.mean_angle_deg},
                 {"max_angle_deg", R.stats.max_angle_deg},
                 {"degenerate", R.stats.degenerate}};
  j["constraints"] = {{"fixed_directions", R.stats.fixed_directions},
                      {"constrained_facets", R.constraints.constrained_facets()},
                      {"sharp_corners", R.constraints.corner_vertices.size()},
                      {"max_residual", R.stats.max_residual}};
  json sing = json::array();
  double sum = 0;
  int pos = 0, neg = 0;
  for (const auto& s : R.singularities) {
    const Vec3 p = R.mesh.plane.to3d(s.position);
    sing.push_back({{"index", s.index}, {"position", {p.x(), p.y(), p.z()}},
                    {"vertex", R.mesh.raw_vertex[s.vertex]}, {"boundary", s.boundary}});
    sum += s.index;
    (s.index > 0 ? pos : neg)++;
  }
  j["singularities"] = sing;
  j["singularity_summary"] = {{"count", R.singularities.size()}, {"positive", pos},
                              {"negative", neg}, {"index_sum", sum},
                              {"euler_characteristic", R.topo.euler_characteristic()}};
  return j;
}

}  // namespace skewframe
