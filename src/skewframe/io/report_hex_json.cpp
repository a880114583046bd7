// The `hex` section of report.json (see report_hex_json.h).
#include "skewframe/io/report_hex_json.h"

#include "skewframe/io/report_quad_json.h"  // valence_counts_json

namespace skewframe {


nlohmann::json hex_quality_json(const HexQuality3D& q) {
  nlohmann::json hist = nlohmann::json::array();
  for (std::size_t i = 0; i < q.sj_histogram.size(); ++i) {
    const double hi = q.sj_histogram[i].first;
    hist.push_back({{"from", i == 0 ? -1.0 : q.sj_histogram[i - 1].first}, {"to", hi}, {"count", q.sj_histogram[i].second}});
  }
  return {{"counts",
           {{"hexes", q.hexes},
            {"vertices", q.vertices},
            {"boundary_vertices", q.boundary_vertices},
            {"irregular_edges", {{"interior", q.irregular_interior_edges()}, {"interior_by_valence", valence_counts_json(q.interior_irregular_edges)}}},
            {"boundary_edges_by_valence", valence_counts_json(q.boundary_edge_valence)}}},
          {"quality",
           {{"scaled_jacobian", {{"min", q.sj_min}, {"mean", q.sj_mean}, {"non_positive_corners", q.non_positive_corners}, {"histogram", hist}}},
            {"non_manifold_faces", q.non_manifold_faces}}},
          {"fit",
           {{"volume", q.volume},
            {"model_volume", q.reference_volume},
            {"volume_error", q.volume_error},
            {"boundary_distance", q.boundary_distance}}}};
}

nlohmann::json hex_report_json(const HexResult3D& r) {
  nlohmann::json j = hex_quality_json(r.quality);
  j["quality"]["valid"] = r.valid;
  j["edge_length"] = r.edge_length;
  j["requested_edge_length"] = r.requested_edge_length;
  j["attempts"] = r.attempts;
  j["cut_faces"] = r.map.cut_faces;
  j["mean_edge_length"] = r.mean_edge_length;
  j["parametrization"] = {{"singular_edges", r.map.singular_edges.size()},
                          {"boundary_patches", r.map.patches},
                          {"rounding_steps", r.map.rounding_steps},
                          {"flipped_tets", r.map.flipped_tets},
                          {"degenerate_tets", r.map.degenerate_tets},
                          {"max_constraint_residual", r.map.max_constraint_residual}};
  j["extraction"] = {{"lattice_points", r.extraction.lattice_points},
                     {"cells_inside", r.extraction.cells_inside},
                     {"incomplete_cells", r.extraction.incomplete_cells}};
  j["time_s"] = r.timings_s;
  if (!r.valid) j["failure"] = r.failure;
  return j;
}

}  // namespace skewframe
