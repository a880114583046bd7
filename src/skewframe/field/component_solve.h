// One connected component's MBO run, as the pipelines report it (report.json
// "component_solves"): the pipelines optimize each component of a mesh separately.
#pragma once
#include <string>
#include <vector>

#include "skewframe/field/mbo.h"

namespace skewframe {

struct ComponentSolve {
  int facets = 0;
  double initial_energy = 0, final_energy = 0;
  int iterations = 0;      // iterations of the final stage kept in its history
  int iterations_run = 0;  // every iteration run: continuation stage and rejected steps included
  std::string stop_reason;
};

// The iteration history of several runs as one: entry k sums the energies of every
// run at its iteration min(k, last) (a finished run stays at its final energy), with the
// inner iterations of the runs still going; tau and the phase are those of the longest
// run (descend only when every run still going descends).
std::vector<MboIteration> merge_iterations(const std::vector<std::vector<MboIteration>>& runs,
                                           const std::vector<double>& final_energies);

// "converged" etc. when every run stopped for that reason, else the reasons joined by
// "; " in component order.
std::string merge_stop_reasons(const std::vector<ComponentSolve>& solves);

}  // namespace skewframe
