// MBO optimization of a 2D field: the generic scheme of field/mbo.h on the state of
// energy_2d.h (4 values per facet; direction slots 2t (ub) and 2t+1 (vb)).
#pragma once
#include <string>
#include <vector>

#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/energy_2d.h"
#include "skewframe/field/frame_field_2d.h"
#include "skewframe/field/mbo.h"

namespace skewframe {

using MboOptions2D = MboOptions;

struct MboResult2D {
  FrameField2D field;
  double initial_energy = 0;
  double final_energy = 0;
  std::vector<MboIteration> iterations;
  int rejected_steps = 0;
  int evaluations = 0;
  int factorizations = 0, cg_iterations = 0;  // see MboResult
  int held_facets = 0, repaired_facets = 0;
  std::string repair = "none";  // the 3D repair descent (MboResult::repair); 2D: always "none"
  double initial_gradient_norm = 0, gradient_norm = 0;  // see MboResult
  std::string stop_reason;  // see MboResult
};

MboResult2D optimize_mbo_2d(const FrameField2D& start, const SmoothnessEnergy2D& energy,
                            const std::vector<int>& boundary_slots, const Constraints2D& constraints,
                            const MboOptions2D& opt, std::vector<int> factor_order = {});

}  // namespace skewframe
