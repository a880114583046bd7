// CHOLMOD (SuiteSparse) settings shared by the sparse Cholesky factorizations of the
// field: the PolyVector and cross-field starts (init_2d, polyvector_init_2d), the
// connection Laplacian of curved surfaces and the descent's slot Laplacian (descend).
//
// CHOLMOD factors simplicially (LDL^T, column by column) or supernodally (LL^T, dense
// blocks through BLAS), by the factor's flops per nonzero of L against
// Common->supernodal_switch (CHOLMOD's default is 40). Debian's CHOLMOD calls the
// system's libblas.so.3, which scripts/build makes OpenBLAS (libopenblas0-serial). The
// switches below were measured on the project's meshes (the figures at each).
#pragma once
#include <Eigen/CholmodSupport>

namespace skewframe {

// The starts' systems (the PolyVector system, two complex unknowns per facet; the cross
// field; the connection Laplacian of curved surfaces) and the Gauss-Newton descent's
// (descend_newton.cpp), factor time simplicial against supernodal, one thread, on the
// bench plate: PolyVector at 36k triangles (ratio 137) 0.26 against 0.35 s, 100k (234)
// 1.27 against 1.07 s, 256k (390) 7.8 against 3.1 s (init phase 8.4 -> 5.0 s); the
// descent at 36k (129) 0.12 against 0.18 s per factorization, 100k (218) 0.61 against
// 0.54 s, 256k (336) 3.1 against 1.5 s (optimize phase 31.3 -> 27.0 s).
constexpr double kSupernodalSwitch = 200;

// The descent's slot Laplacians (descend.cpp; real, mostly 3D), factor time and the
// whole descent, simplicial against supernodal: the 13k notched block (ratio 203) 0.18 /
// 0.79 s against 0.21 / 0.95 s; s11o_cube_cyl (324) 1.63 / 3.92 against 1.30 / 3.92;
// i14o_s7 (429) 1.07 / 3.30 against 0.61 / 3.17; s09o_bridge (457) 1.74 / 2.96 against
// 0.75 / 2.07; s17o_sphere (915, 159k unknowns) 10.0 / 16.4 against 2.6 / 9.7. With the
// reference BLAS the supernodal factor of s17o takes 5.4 s.
constexpr double kSupernodalSwitchSlotLaplacian = 400;

// BLAS (the supernodal factor's dense blocks) on one thread: an OpenBLAS built with
// threads would otherwise start one per core, whatever --threads says, and its sums
// would then depend on that count. Found at run time, since the BLAS behind CHOLMOD is
// whichever the system's libblas.so.3 is. Idempotent.
void single_threaded_blas();

// A CHOLMOD factorization (Eigen's CholmodDecomposition: simplicial LDL^T or supernodal
// LL^T) set up as above: BLAS on one thread, the given supernodal switch, and CHOLMOD
// silent (its supernodal LL^T prints a warning on stderr at an indefinite matrix, which
// the callers detect through info() and handle).
template <class Matrix, int UpLo>
void configure_cholmod(Eigen::CholmodDecomposition<Matrix, UpLo>& solver, double supernodal_switch) {
  single_threaded_blas();
  solver.cholmod().supernodal_switch = supernodal_switch;
  solver.cholmod().print = 0;
}

// A CHOLMOD factorization whose definiteness can be read (the Gauss-Newton descent's
// Newton steps need a positive definite model). A simplicial LDL^T runs through negative
// pivots: by Sylvester's law of inertia the factored matrix is positive definite exactly
// when every pivot D_jj is positive. An LL^T (supernodal) stops at the first pivot that is
// not positive (info() is then NumericalIssue), so a completed one is positive definite.
class DefiniteCholesky : public Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  explicit DefiniteCholesky(double supernodal_switch) { configure_cholmod(*this, supernodal_switch); }
  bool positive_definite() const;
  bool supernodal() const { return m_cholmodFactor != nullptr && m_cholmodFactor->is_super; }
};

}  // namespace skewframe
