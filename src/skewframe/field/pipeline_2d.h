// The 2D pipeline as one library call: topology, constraints, initialization, MBO
// optimization and analysis of a triangle mesh: a planar domain or a curved surface
// (TriMesh2D::is_surface; one code path, the surface's pairs carry connection angles). The CLI only fills the options,
// reads, calls this, and writes.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "skewframe/analysis/frame_stats_2d.h"
#include "skewframe/analysis/singularities_2d.h"
#include "skewframe/field/component_solve.h"
#include "skewframe/field/constraints_2d.h"
#include "skewframe/field/energy_2d.h"
#include "skewframe/field/init_2d.h"
#include "skewframe/field/mbo_2d.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace skewframe {

struct FieldOptions2D {
  double lambda = 1.5;                 // band-2 weight; 1 = geometric L2 distance (paper: 1.5)
  FourierOptions fourier;              // c4 form and ours / PolyVector coefficients
  PairWeighting weights = PairWeighting::Uniform;
  ConstraintOptions2D constraints;
  std::string constraints_file;        // optional user constraints (see constraints_2d.h)
  InitOptions2D init;
  MboOptions2D mbo;
};

struct FieldResult2D {
  TriMesh2D mesh;
  TriTopology topo;
  Constraints2D constraints;
  FrameField2D initial, field;
  MboResult2D mbo;
  EnergyBands initial_bands, final_bands;
  std::vector<double> energy_density;  // #F
  std::vector<Singularity2D> singularities;
  // Sum of the terms (2 - n) / 4 the field gives the sharp corners (n quads at each;
  // a surface's feature corners: their index): Poincare-Hopf is
  // index_sum() + corner_terms = chi (topo.euler_characteristic()).
  double corner_terms = 0;
  double index_sum() const {
    double s = 0;
    for (const auto& x : singularities) s += x.index;
    return s;
  }
  FrameStats2D stats;
  std::map<std::string, double> timings_s;  // constraints, init, optimize, analysis
  int threads = 0;      // OpenMP threads the computation ran with (read back)
  C4Form c4 = C4Form::Equivariant;  // the c4 form in effect (--solver paper: Eq. 5)
  // One entry per connected component, each optimized on its own (mbo then sums their
  // energies and merges their histories, see component_solve.h).
  std::vector<ComponentSolve> component_solves;
};

FieldResult2D compute_field_2d(TriMesh2D mesh, const FieldOptions2D& opt);

}  // namespace skewframe
