// The 3D pipeline as one library call: topology, constraints, octahedral start, MBO
// optimization and analysis of a tetrahedral mesh (Desobry et al. Sec. 3).
#pragma once
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "skewframe/analysis/frame_stats_3d.h"
#include "skewframe/analysis/singular_edges_3d.h"
#include "skewframe/field/component_solve.h"
#include "skewframe/field/constraints_3d.h"
#include "skewframe/field/energy_3d.h"
#include "skewframe/field/init_3d.h"
#include "skewframe/field/mbo.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"

namespace skewframe {

inline MboOptions default_mbo_options_3d() {
  MboOptions o;
  o.tau = 1;    // paper, 3D
  o.b = 100;    // paper, 3D
  // The two-phase Gauss-Newton MBO stays the 3D default, ended by the final descent
  // below: MboSolver::Manifold (shorter monotone MBO steps before the same descent)
  // ends lower on most models but higher where frames must be narrow (n13o, a 10 deg
  // wedge: 525 against 443; i11o, a 1.4 deg cusp: 1702 against 1593) and with more
  // unclassified singular edges on s17o_sphere, i10o and s12o (docs/design-3d.md).
  o.solver = MboSolver::GaussNewton;
  // The manifold solver's descent in 3D: L-BFGS. The Gauss-Newton descent's
  // factorizations fill in (notched block, 4.3k tets: 12.9 s against 5.8 s, the same
  // energy).
  o.descend.method = DescendMethod::Lbfgs;
  // Each final stage ends with the Riemannian L-BFGS from the MBO result, to a
  // stationary point; it first repairs the free directions the MBO steps leave within a
  // few degrees of another (i01o_m1 of the HexMe set: 57 frames down to 0.7 deg).
  // docs/design-3d.md.
  o.final_descent = true;
  // The monotone steps' CG starts from the last accepted step (MboOptions::warm_start).
  o.warm_start = true;
  return o;
}

struct FieldOptions3D {
  // Band-2 weight, geometric units (lambda = 1: the L2 distance of the polynomials;
  // printed_lambda = 20.25 lambda in the paper's Eq. 9 convention).
  double lambda = 1.0;
  PairWeighting weights = PairWeighting::Uniform;
  ConstraintOptions3D constraints;
  std::string constraints_file;
  InitOptions2D init{InitKind::PolyVector, 1};  // PolyVector where lower, else Smooth (Ray et al. 2016): StartInfo3D
  MboOptions mbo = default_mbo_options_3d();
  // Continuation in lambda (MATH.md sec. 7: the 3D energy has real local minima). The
  // MBO first runs at continuation * lambda, where skewing the frames costs less, then
  // at lambda from that result. 0 disables it. 0.3 was chosen by measurement (see
  // docs/design-3d.md): on the extruded 30 deg rhombus the direct run stalls at E = 353
  // with 7 singular edges, the continued one reaches the constant skewed field.
  double continuation = 0.3;
  // After 0.3 x this many and after this many iterations (0: never) the continuation
  // stage is abandoned when its field has more faults (degenerate frames, "other"
  // singular edges) than the initial field: such a field is not kept (pipeline_3d.cpp),
  // so running the stage to its end only costs time. Measured (docs/design-3d.md):
  // i10o_simp ran 1,186 continuation iterations of 1,477 and then dropped them; the
  // check at 30 ends it 70 iterations sooner on s17o, i01o and i10o, with the same
  // fields on all 14 CAD models.
  int continuation_check = 100;
  // The window tolerance of the continuation stage (the final stage keeps
  // mbo.tolerance): its field is only a start, so it need not creep to 1e-5. Measured
  // (docs/design-3d.md): s09o_bridge 527 -> 188 continuation iterations, 127 -> 83 s on
  // one thread, at a lower final energy.
  double continuation_tolerance = 1e-4;
  // Where the final stage leaves degenerate frames, run a final stage on valid frames
  // from the initial field (pipeline_3d.cpp, "Frames that flatten"); false: never (for
  // tests that look at the default stage alone).
  bool valid_frames_stage = true;
};

// The 3D defaults over MBO options parsed for either dimension (the CLI's and the
// Python module's options): the solver and the descent unless given, the final descent
// and the warm start, the start (the smooth orthogonal field for the paper's scheme,
// else PolyVector) unless given, tau and b unless given.
inline void apply_mbo_defaults_3d(FieldOptions3D& o, bool solver_given, bool descent_given, bool init_given,
                                  std::optional<double> tau, std::optional<double> b) {
  const MboOptions defaults = default_mbo_options_3d();
  if (!solver_given) o.mbo.solver = defaults.solver;
  if (!descent_given) o.mbo.descend.method = defaults.descend.method;
  o.mbo.final_descent = defaults.final_descent;  // the final L-BFGS descent (repairs degenerate frames)
  o.mbo.warm_start = defaults.warm_start;        // the monotone steps' CG starts warm
  if (!init_given) o.init.kind = o.mbo.solver == MboSolver::Paper ? InitKind::Smooth : InitKind::PolyVector;
  o.mbo.tau = tau ? *tau : defaults.tau;
  o.mbo.b = b ? *b : defaults.b;
}

// Which start the MBO ran from. A requested PolyVector start (polyvector_init_3d.h) is
// kept only when its energy at lambda is clearly below the smooth orthogonal start's
// (by 0.1%, and that one not already ~0): on round parts its fits fail and it is the
// orthogonal field with seams. `used` says which. It is not computed at all
// (polyvector_skipped) when no tet holds two fixed directions more than 5 deg from
// perpendicular: then nothing asks for skew and the orthogonal start fits.
struct StartInfo3D {
  InitKind requested = InitKind::Smooth, used = InitKind::Smooth;
  bool polyvector_skipped = false;
  int fallback_tets = 0;                                       // PolyVector tets holding the orthogonal frame
  int cg_iterations = 0;                                       // of the PolyVector solve (0: not computed)
  double energy = 0;                                           // E_s of the start used, at lambda
  double orthogonal_energy = std::numeric_limits<double>::quiet_NaN();  // E_s of the orthogonal start (when computed)
  double polyvector_energy = std::numeric_limits<double>::quiet_NaN();  // E_s of the PolyVector start (when computed)
};

struct FieldResult3D {
  TetMesh mesh;
  TetTopology topo;
  Constraints3D constraints;
  FrameField3D initial, field;
  StartInfo3D start;
  MboResult mbo;  // the final stage at lambda; mbo.X is cleared (the field is in `field`)
  MboResult continuation_mbo;  // the stage at continuation * lambda (empty when disabled)
  double continuation_lambda = 0;
  // The iterations after which the continuation's fault check ran (continuation_checkpoints;
  // empty: no continuation, or no check).
  std::vector<int> continuation_checkpoints;
  // The kept final stage is the one started from the continuation's field (false: the
  // continuation made faults, or the one started from the initial field was valid where
  // it was not, or lower; or no continuation ran). See pipeline_3d.cpp for which stages
  // run; continued_stage_run / direct_stage_run: a final stage ran from the
  // continuation's field / from the initial field (in any component).
  bool continuation_accepted = false;
  bool continued_stage_run = false, direct_stage_run = false;
  int threads = 0;  // OpenMP threads the computation ran with (read back)
  int discarded_iterations = 0;  // iterations of the final stage run and not kept (summed)
  // The final stage on valid frames (MboOptions::valid_frames), run from the initial
  // field where the final stage left degenerate frames: "none" (not run), "kept" (it
  // had fewer faults, or as few and a lower energy), "rejected" (pipeline_3d.cpp).
  std::string valid_frames_stage = "none";
  EnergyBands initial_bands, final_bands;
  std::vector<double> energy_density;
  SingularEdges3D singular;
  FrameStats3D stats;
  FaceAlignment3D alignment;  // the frames against the boundary faces themselves
  std::map<std::string, double> timings_s;
  // One entry per connected component, each optimized on its own (mbo and
  // continuation_mbo then sum their energies and merge their histories).
  std::vector<ComponentSolve> component_solves;
};

// The iterations of the continuation stage after which its fault check runs, for
// FieldOptions3D::continuation_check = n: 0.3 n (at least 1) and n; none for n = 0.
std::vector<int> continuation_checkpoints(int n);

FieldResult3D compute_field_3d(TetMesh mesh, const FieldOptions3D& opt);

}  // namespace skewframe
