// Merging per-component MBO histories (see component_solve.h).
#include "skewframe/field/component_solve.h"

#include <algorithm>

namespace skewframe {

std::vector<MboIteration> merge_iterations(const std::vector<std::vector<MboIteration>>& runs,
                                           const std::vector<double>& final_energies) {
  std::size_t longest = 0, n = 0;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (runs[r].size() > n) { n = runs[r].size(); longest = r; }
  std::vector<MboIteration> out;
  for (std::size_t k = 0; k < n; ++k) {
    MboIteration m = runs[longest][k];
    m.energy = 0;
    m.inner_iterations = 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      if (k < runs[r].size()) {
        m.energy += runs[r][k].energy;
        m.inner_iterations += runs[r][k].inner_iterations;
        m.descend = m.descend && runs[r][k].descend;
      } else {
        m.energy += runs[r].empty() ? final_energies[r] : runs[r].back().energy;
      }
    }
    out.push_back(m);
  }
  return out;
}

std::string merge_stop_reasons(const std::vector<ComponentSolve>& solves) {
  if (solves.empty()) return "";
  const bool same = std::all_of(solves.begin(), solves.end(),
                                [&](const ComponentSolve& s) { return s.stop_reason == solves[0].stop_reason; });
  if (same) return solves[0].stop_reason;
  std::string all;
  for (const auto& s : solves) all += (all.empty() ? "" : "; ") + s.stop_reason;
  return all;
}

}  // namespace skewframe
