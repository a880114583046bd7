// Builds the JSON report of a 2D field run.
#include "skewframe/io/report_json.h"

#include <cmath>

#include <map>
#include <string>
#include <vector>

namespace skewframe {

namespace {

// Energies, iterations and timings: the same keys in 2D and 3D.
nlohmann::json energy_json(double initial, double final, const EnergyBands& ib, const EnergyBands& fb) {
  return {{"initial", initial}, {"final", final}, {"band2", fb.band2}, {"band4", fb.band4},
          {"initial_band2", ib.band2}, {"initial_band4", ib.band4}};
}

nlohmann::json iterations_json(const std::vector<MboIteration>& iterations) {
  nlohmann::json its = nlohmann::json::array();
  for (const auto& it : iterations) {
    nlohmann::json j = {{"iteration", it.iteration}, {"energy", it.energy}, {"tau", it.tau},
                        {"inner_iterations", it.inner_iterations}, {"seconds", it.seconds},
                        {"phase", it.descend ? "descend" : "explore"}};
    if (it.gradient_norm >= 0) j["projected_gradient_norm"] = it.gradient_norm;
    its.push_back(j);
  }
  return its;
}

nlohmann::json dropped_json(const DroppedConstraints& d) {
  nlohmann::json by = nlohmann::json::object();
  for (const auto& [reason, n] : d.by_reason) by[reason] = n;
  return {{"count", d.count()}, {"by_reason", by},
          {"first_facet", d.first_facet < 0 ? nlohmann::json(nullptr) : nlohmann::json(d.first_facet)}};
}

nlohmann::json timings_json(const std::map<std::string, double>& t) {
  nlohmann::json tm = nlohmann::json::object();
  for (const auto& [k, v] : t) tm[k] = v;
  return tm;
}

nlohmann::json component_solves_json(const std::vector<ComponentSolve>& solves) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& c : solves)
    list.push_back({{"facets", c.facets}, {"initial_energy", c.initial_energy}, {"final_energy", c.final_energy},
                    {"iterations", c.iterations}, {"iterations_run", c.iterations_run}, {"stop_reason", c.stop_reason}});
  return list;
}

// iterations, mbo, stop_reason, optimality, threads and timings_s: the same keys in 2D
// and 3D. mbo.iterations_run counts every iteration that ran (continuation stage and
// rejected steps included), summed over the components.
template <class Mbo>
void add_run(nlohmann::json& j, const Mbo& mbo, const std::vector<ComponentSolve>& solves, int threads,
             const std::map<std::string, double>& timings) {
  int run = 0;
  for (const auto& c : solves) run += c.iterations_run;
  j["iterations"] = iterations_json(mbo.iterations);
  j["mbo"] = {{"iterations", mbo.iterations.size()}, {"iterations_run", run},
              {"rejected_steps", mbo.rejected_steps}, {"descent_evaluations", mbo.evaluations},
              {"descent_factorizations", mbo.factorizations}, {"descent_cg_iterations", mbo.cg_iterations},
              {"repair_descent", mbo.repair}, {"stop_reason", mbo.stop_reason}};
  j["stop_reason"] = mbo.stop_reason;
  // The Riemannian gradient norm of E_s over the free directions (at unit vectors).
  j["optimality"] = {{"projected_gradient_norm", mbo.gradient_norm},
                     {"initial_projected_gradient_norm", mbo.initial_gradient_norm},
                     {"held_facets", mbo.held_facets}, {"repaired_facets", mbo.repaired_facets}};
  j["parameters"]["threads"] = threads;  // read back from OpenMP during the run
  j["timings_s"] = timings_json(timings);
}

}  // namespace

nlohmann::json mbo_parameters_json(const MboOptions& mbo) {
  return {{"tau", mbo.tau}, {"boundary_weight", mbo.b}, {"max_iterations", mbo.max_iterations},
          {"tolerance", mbo.tolerance}, {"window", mbo.window}, {"explore_iterations", mbo.explore_iterations},
          {"settle_tolerance", mbo.settle_tolerance}, {"momentum", mbo.momentum}, {"warm_start", mbo.warm_start},
          {"inner_iterations", mbo.inner_max_iterations}, {"solver", solver_name(mbo.solver)},
          {"descent", descent_name(mbo.descend.method)}};
}

nlohmann::json repair_parameters_json(const MboOptions& mbo) {
  return {{"final_descent", mbo.final_descent},
          {"max_iterations", mbo.repair_iterations},
          {"energy_slack", std::isfinite(mbo.repair_energy_slack) ? nlohmann::json(mbo.repair_energy_slack)
                                                                  : nlohmann::json(nullptr)}};
}

void add_mesh_size(nlohmann::json& p, double mesh_size, const std::string& rule) {
  p["mesh_size"] = mesh_size > 0 ? nlohmann::json(mesh_size) : nlohmann::json(nullptr);
  p["mesh_size_rule"] = rule.empty() ? "the input mesh" : rule;
}

nlohmann::json report_2d(const FieldResult2D& R, const nlohmann::json& parameters) {
  using nlohmann::json;
  json j;
  j["dim"] = 2;
  j["input"] = R.mesh.source;
  j["facets"] = R.mesh.num_facets();
  j["vertices"] = R.mesh.num_vertices();
  j["components"] = R.topo.num_components;
  j["component_solves"] = component_solves_json(R.component_solves);
  j["boundary_loops"] = R.topo.boundary_loops.size();
  j["surface"] = R.mesh.is_surface();  // a curved surface (false: a planar domain)
  j["parameters"] = parameters;
  j["energy"] = energy_json(R.mbo.initial_energy, R.mbo.final_energy, R.initial_bands, R.final_bands);
  add_run(j, R.mbo, R.component_solves, R.threads, R.timings_s);
  j["parameters"]["c4"] = R.c4 == C4Form::Paper ? "paper" : "equivariant";  // the form in effect
  j["frames"] = {{"min_angle_deg", R.stats.min_angle_deg},
                 {"mean_angle_deg", R.stats.mean_angle_deg},
                 {"max_angle_deg", R.stats.max_angle_deg},
                 {"degenerate", R.stats.degenerate}};
  j["constraints"] = {{"fixed_directions", R.stats.fixed_directions},
                      {"constrained_facets", R.constraints.constrained_facets()},
                      {"sharp_corners", R.constraints.corner_vertices.size()},
                      {"feature_edges", R.constraints.feature_edges.size()},
                      {"features_from", R.constraints.from_cad ? "cad" : "angle"},
                      {"max_residual", R.stats.max_residual},
                      {"dropped", dropped_json(R.constraints.dropped)}};
  json sing = json::array();
  double sum = 0;
  int pos = 0, neg = 0, boundary = 0;
  for (const auto& s : R.singularities) {
    boundary += s.boundary;
    const Vec3 p = singularity_point_3d(R.mesh, s);
    sing.push_back({{"index", s.index}, {"position", {p.x(), p.y(), p.z()}},
                    {"vertex", R.mesh.raw_vertex[s.vertex]}, {"boundary", s.boundary}});
    sum += s.index;
    (s.index > 0 ? pos : neg)++;
  }
  j["singularities"] = sing;
  j["singularity_summary"] = {{"count", R.singularities.size()}, {"positive", pos},
                              {"negative", neg}, {"boundary", boundary}, {"index_sum", sum},
                              {"corner_terms", R.corner_terms},
                              {"euler_characteristic", R.topo.euler_characteristic()}};
  // Poincare-Hopf: index_sum + corner_terms = euler_characteristic.
  j["euler_characteristic"] = R.topo.euler_characteristic();
  j["index_sum"] = sum;
  return j;
}

nlohmann::json report_3d(const FieldResult3D& R, const nlohmann::json& parameters) {
  using nlohmann::json;
  json j;
  j["dim"] = 3;
  j["input"] = R.mesh.source;
  j["facets"] = R.mesh.num_facets();
  j["vertices"] = R.mesh.num_vertices();
  j["components"] = R.topo.num_components;
  j["component_solves"] = component_solves_json(R.component_solves);
  j["boundary_faces"] = R.topo.boundary_faces.size();
  j["reoriented_tets"] = R.mesh.reoriented;
  j["parameters"] = parameters;
  j["energy"] = energy_json(R.mbo.initial_energy, R.mbo.final_energy, R.initial_bands, R.final_bands);
  add_run(j, R.mbo, R.component_solves, R.threads, R.timings_s);
  {
    auto kind = [](InitKind k) {
      return k == InitKind::PolyVector ? "polyvector" : k == InitKind::Smooth ? "smooth"
             : k == InitKind::RandomOrthogonal ? "random-orthogonal" : "random";
    };
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    j["start"] = {{"requested", kind(R.start.requested)},
                  {"used", kind(R.start.used)},
                  {"energy", R.start.energy},
                  {"orthogonal_energy", num(R.start.orthogonal_energy)},
                  {"polyvector_energy", num(R.start.polyvector_energy)},
                  {"polyvector_fallback_tets", R.start.fallback_tets},
                  {"polyvector_cg_iterations", R.start.cg_iterations},
                  {"polyvector_skipped", R.start.polyvector_skipped
                                             ? json("no tet holds two fixed directions more than 5 deg from perpendicular")
                                             : json(nullptr)}};
  }
  j["continuation"] = {{"lambda", R.continuation_lambda},
                       {"accepted", R.continuation_accepted},
                       {"final_stage_from_continuation_run", R.continued_stage_run},
                       {"final_stage_from_initial_field_run", R.direct_stage_run},
                       {"discarded_final_iterations", R.discarded_iterations},
                       {"final_stage_on_valid_frames", R.valid_frames_stage},
                       {"checkpoints", R.continuation_checkpoints},
                       {"iterations_run", R.continuation_mbo.iterations_run()},
                       {"stop_reason", R.continuation_mbo.stop_reason},
                       {"rejected_steps", R.continuation_mbo.rejected_steps},
                       {"iterations", iterations_json(R.continuation_mbo.iterations)},
                       {"final_energy_at_its_lambda", R.continuation_mbo.final_energy}};
  j["frames"] = {{"min_angle_deg", R.stats.min_angle_deg},
                 {"mean_min_angle_deg", R.stats.mean_min_angle_deg},
                 {"max_min_angle_deg", R.stats.max_min_angle_deg},
                 {"degenerate", R.stats.degenerate}};
  j["constraints"] = {{"fixed_directions", R.stats.fixed_directions},
                      {"constrained_facets", R.constraints.constrained_facets()},
                      {"feature_edges", R.constraints.feature_edges.size()},
                      {"feature_curves", R.constraints.feature_curves},
                      {"features_from", R.constraints.from_cad ? "cad" : "angle"},
                      {"sharp_corners", R.constraints.corner_vertices.size()},
                      // Against the boundary faces themselves (frame_stats_3d.h).
                      {"max_residual", R.alignment.max_residual},
                      {"max_face_deviation_deg", R.alignment.max_deviation_deg},
                      {"faces_over_1deg", R.alignment.faces_over_1deg},
                      {"faces_checked", R.alignment.faces_checked},
                      {"faces_skipped", R.alignment.faces_skipped},
                      // The fixed directions against their (merged) targets: held exactly.
                      {"target_residual", R.stats.max_residual},
                      {"dropped", dropped_json(R.constraints.dropped)}};
  json list = json::array();
  for (const auto& s : R.singular.edges) {
    const auto& e = R.topo.edges[s.edge];
    json entry = {{"vertices", {R.mesh.raw_vertex[e[0]], R.mesh.raw_vertex[e[1]]}},
                  {"valence", static_cast<int>(s.kind)}};
    if (s.kind == EdgeKind::Other) entry["type"] = other_edge_type_name(s.other_type);
    list.push_back(entry);
  }
  // The "other" edges by the type of their composed matching (singular_edges_3d.h).
  json other_by_type = json::object();
  for (int t = static_cast<int>(OtherEdgeType::WholeTurn); t <= static_cast<int>(OtherEdgeType::Jump); ++t)
    other_by_type[other_edge_type_name(static_cast<OtherEdgeType>(t))] = R.singular.other_by_type[t];
  json lines = json::array();
  for (const auto& pl : R.singular.polylines) {
    json pts = json::array();
    for (int v : pl) pts.push_back({R.mesh.vertices[v].x(), R.mesh.vertices[v].y(), R.mesh.vertices[v].z()});
    lines.push_back(pts);
  }
  // Boundary edges on smooth parts of the boundary, by the hexes the field puts around
  // them (2 regular; 1: index +1/4; 3: -1/4), apart from the interior ones.
  json blist = json::array();
  for (const auto& b : R.singular.boundary_edges) {
    const auto& e = R.topo.edges[b.edge];
    blist.push_back({{"vertices", {R.mesh.raw_vertex[e[0]], R.mesh.raw_vertex[e[1]]}},
                     {"hexes", b.hexes},
                     {"kind", b.kind == BoundaryEdgeKind::PlusQuarter    ? "+1/4"
                              : b.kind == BoundaryEdgeKind::MinusQuarter ? "-1/4"
                                                                         : "other"}});
  }
  const json boundary = {{"index_plus_quarter", R.singular.boundary_plus},
                         {"index_minus_quarter", R.singular.boundary_minus},
                         {"other", R.singular.boundary_other},
                         {"checked", R.singular.boundary_checked},
                         {"skipped_sharp_or_pinched", R.singular.boundary_skipped},
                         {"edges", blist}};
  j["singular_edges"] = {{"valence3", R.singular.valence3}, {"valence5", R.singular.valence5},
                         {"other", R.singular.other}, {"other_by_type", other_by_type},
                         {"edges", list}, {"polylines", lines},
                         {"boundary", boundary}};
  return j;
}

}  // namespace skewframe
