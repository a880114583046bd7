// Initial 3D fields (Desobry et al. Sec. 2.3 / 3 and Fig. 13; MATH.md sec. 4): the smooth
// octahedral field of Ray, Sokolov and Levy 2016, "Practical 3D frame field generation"
// (their initialization: a band-4 spherical harmonic vector per tet, the boundary
// constraint q = R_n (sqrt(7/12) Y40 + c Y44 + s Y4-4) with (c, s) free, one sparse linear
// solve of the Dirichlet energy, projection onto the nearest rotated reference frame,
// smoothing), and random starts. The pair energy is Desobry et al. Eq. 2 restricted to
// band 4; the band-4 vector of a frame is Eq. 9's c4 (sum of sh4 of its directions).
//
// Formulation chosen here for the linear solve (all unknowns stacked in x):
//   q_k = x_k (9 values)                          tets with no fixed direction,
//   q_k = D(R_n) (h0 + c_k h4 + s_k h_-4)         tets with one fixed direction n,
//   q_k = D(Q_k) ref                              tets with two or three (Q_k: nearest
//                                                 rotation to the fixed directions),
//   minimize  sum_{(i,j)} w_ij |q_i - q_j|^2 + eps sum_k (c_k^2 + s_k^2),
// eps = 1e-9 * mean(w) * |h4|^2 (only makes the normal equations definite when the
// normals of a component leave (c, s) undetermined; its effect on the solution is of
// order eps). The zonal part h0 of boundary tets is held at its full value, so the
// solution cannot collapse to zero and no normalization term is needed (the
// amplitude |(c, s)| may shrink on curved boundaries; the projection is scale-free).
// A component with no constrained tet gets its first tet pinned to the reference frame.
// Normal equations solved by conjugate gradients (Jacobi preconditioner, relative
// residual 1e-10): no CMake change, ~0.1-0.2 s per 10k tets, while Eigen's
// SimplicialLDLT (no supernodes) took ~70 s per 10k tets on this system (fill-in).
#include "skewframe/field/init_3d.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "skewframe/core/errors.h"
#include "skewframe/field/polyvector_init_3d.h"

namespace skewframe {

using Mat3 = Eigen::Matrix3d;

std::vector<TetPair> facet_pairs_3d(const TetMesh& mesh, const TetTopology& topo,
                                    PairWeighting weighting) {
  std::vector<TetPair> pairs;
  pairs.reserve(topo.pairs.size());
  for (int f : topo.pairs) {
    const int i = topo.face_tets[f][0], j = topo.face_tets[f][1];
    SKEWFRAME_CHECK(i >= 0 && j >= 0);
    double w = 1.0;
    if (weighting == PairWeighting::Geometric) {
      const Tri& t = topo.faces[f];
      const Vec3& a = mesh.vertices[t[0]];
      const double area = 0.5 * (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
      const double dist = (mesh.centroid(i) - mesh.centroid(j)).norm();
      SKEWFRAME_CHECK(dist > 0);
      w = area / dist;
    }
    pairs.push_back({i, j, w});
  }
  return pairs;
}

// ---------------------------------------------------------------------------------
// Band-4 building blocks.

namespace {

// Fibonacci sphere directions: generic enough for full-rank fits of band 4 (25 of them),
// and a near-uniform sampling for reading a frame's axes off its polynomial.
Vec3 fibonacci_direction(int k, int n) {
  const double z = 1 - 2 * (k + 0.5) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
  const double phi = k * kPi * (3 - std::sqrt(5.0));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

Mat3 skew(const Vec3& a) {
  Mat3 K;
  K << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return K;
}

// Rotation exp([w]x): angle |w| about w / |w| (Rodrigues).
Mat3 rotation_exp(const Vec3& w) {
  const double th = w.norm();
  const Mat3 K = skew(w);
  if (th < 1e-8) return Mat3::Identity() + K + 0.5 * K * K;
  return Mat3::Identity() + (std::sin(th) / th) * K + ((1 - std::cos(th)) / (th * th)) * K * K;
}

// Minimal rotation taking z to the unit vector n, for n.z > -1 (well conditioned for
// n.z >= -1/2, where it is used).
Mat3 minimal_rotation_from_z(const Vec3& n) {
  const Vec3 a = Vec3::UnitZ().cross(n);
  const double c = n.z();
  const Mat3 K = skew(a);
  return Mat3::Identity() + K + (K * K) / (1 + c);
}

// The band-4 vector of the rotated reference frame Q: D(Q) ref = sum_a sh4(Q e_a)
// (sh4 is rotation-equivariant), three evaluations instead of a fitted D(Q).
Vec9 frame_band4(const Mat3& Q) { return sh4(Q.col(0)) + sh4(Q.col(1)) + sh4(Q.col(2)); }

// Newton ascent on f(Exp(w) Q) = <exp(sum_k w_k L_k) v, q>, v = D(Q) ref:
// gradient g_k = <L_k v, q>, Hessian H_kl = 1/2 <(L_k L_l + L_l L_k) v, q>.
struct FrameProjector {
  Vec9 ref;
  std::array<Mat9, 3> L;
  double curvature;  // |L ref|^2 / 3, the curvature scale at a maximum
  // Sample directions on a hemisphere (f(p) = f(-p)) and their band-4 values.
  std::vector<Vec3> samples;
  Eigen::Matrix<double, Eigen::Dynamic, 9> sample_sh4;

  FrameProjector() : ref(reference_octahedral_band4()), L(band4_generators()) {
    curvature = 0;
    for (int k = 0; k < 3; ++k) curvature += (L[k] * ref).squaredNorm() / 3;
    const int n = 600;
    for (int k = 0; k < n; ++k) {
      const Vec3 p = fibonacci_direction(k, n);
      if (p.z() >= 0) samples.push_back(p);
    }
    sample_sh4.resize(static_cast<Eigen::Index>(samples.size()), 9);
    for (std::size_t k = 0; k < samples.size(); ++k)
      sample_sh4.row(static_cast<Eigen::Index>(k)) = sh4(samples[k]).transpose();
  }

  // Frame read off the polynomial <q, sh4(p)>: its largest value over the samples, then
  // the largest among samples at least 60 deg from that line, Gram-Schmidt.
  Mat3 sample_start(const Vec9& q) const {
    const Eigen::VectorXd f = sample_sh4 * q;
    Eigen::Index best = 0;
    f.maxCoeff(&best);
    const Vec3 a = samples[best];
    int second = -1;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (std::abs(samples[k].dot(a)) > 0.5) continue;
      if (second < 0 || f[static_cast<Eigen::Index>(k)] > f[second]) second = static_cast<int>(k);
    }
    Vec3 b = samples[second] - samples[second].dot(a) * a;
    b.normalize();
    Mat3 Q;
    Q.col(0) = a;
    Q.col(1) = b;
    Q.col(2) = a.cross(b);
    return Q;
  }

  // Newton ascent from Q; returns the final value f(Q), updates Q (and D(Q) ref in v).
  double refine(const Vec9& q, Mat3& Q, Vec9* v_out = nullptr) const {
    const double qn = q.norm();
    Vec9 v = frame_band4(Q);
    double f = v.dot(q);
    if (qn > 0) {
      const double fmax = qn * ref.norm();
      const double delta = 1e-3 * curvature * qn / ref.norm();
      for (int it = 0; it < 50; ++it) {
        std::array<Vec9, 3> Lv;
        Vec3 g;
        for (int k = 0; k < 3; ++k) {
          Lv[k] = L[k] * v;
          g[k] = Lv[k].dot(q);
        }
        // <L_k L_l v, q> = -<L_l v, L_k q> (L_k skew).
        std::array<Vec9, 3> Lq;
        for (int k = 0; k < 3; ++k) Lq[k] = L[k] * q;
        Mat3 H;
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l <= k; ++l) H(k, l) = H(l, k) = -0.5 * (Lv[l].dot(Lq[k]) + Lv[k].dot(Lq[l]));
        // Saddle-free Newton: eigenvalues of H replaced by -max(|lambda|, delta) (an
        // ascent direction, the exact Newton step near a maximum, even a flat one).
        const Eigen::SelfAdjointEigenSolver<Mat3> es(H);
        Vec3 lam = es.eigenvalues();
        for (int k = 0; k < 3; ++k) lam[k] = -std::max(std::abs(lam[k]), delta);
        Vec3 w = -(es.eigenvectors() * (es.eigenvectors().transpose() * g).cwiseQuotient(lam));
        const double wn = w.norm();
        if (wn > 0.4) w *= 0.4 / wn;
        if (w.norm() < 1e-12) break;
        bool accepted = false;
        for (int ls = 0; ls < 12; ++ls) {
          const Mat3 Qn = rotation_exp(w) * Q;
          const Vec9 vn = frame_band4(Qn);
          const double fn = vn.dot(q);
          if (fn >= f - 1e-15 * fmax) {
            // Stop on a negligible gain too (flat maxima, e.g. of axially symmetric q).
            accepted = fn > f + 1e-14 * fmax;
            Q = Qn;
            v = vn;
            f = fn;
            break;
          }
          w *= 0.5;
        }
        if (!accepted || w.norm() < 1e-9) break;
      }
    }
    if (v_out) *v_out = v;
    return f;
  }
};

const FrameProjector& projector() {
  static const FrameProjector P;
  return P;
}

// Best of the given starts: the rotation with the largest <D(Q) ref, q>. Later starts
// are skipped once f >= good * |q| |ref| (the largest possible value is |q| |ref|).
Mat3 best_frame(const Vec9& q, std::initializer_list<Mat3> starts, Vec9* v_out = nullptr,
                double good = std::numeric_limits<double>::infinity()) {
  const FrameProjector& P = projector();
  const double fmax = q.norm() * P.ref.norm();
  Mat3 best = Mat3::Identity();
  double fbest = -std::numeric_limits<double>::infinity();
  Vec9 vbest = P.ref;
  for (const Mat3& s : starts) {
    Mat3 Q = s;
    Vec9 v;
    const double f = P.refine(q, Q, &v);
    if (f > fbest) { fbest = f; best = Q; vbest = v; }
    if (fbest >= good * fmax) break;
  }
  if (v_out) *v_out = vbest;
  return best;
}

}  // namespace

const std::array<Mat9, 3>& band4_generators() {
  static const std::array<Mat9, 3> L = [] {
    // L_k A = B_k with A = [sh4(p)] and B_k = [J4(p) (e_k x p)] on 25 directions;
    // exact (band 4 is invariant), least squares for numerical robustness.
    Eigen::Matrix<double, 9, 25> A;
    std::array<Eigen::Matrix<double, 9, 25>, 3> B;
    for (int s = 0; s < 25; ++s) {
      const Vec3 p = fibonacci_direction(s, 25);
      Vec9 val;
      Mat93 J;
      sh4_with_gradient(p, val, J);
      A.col(s) = val;
      for (int k = 0; k < 3; ++k) B[k].col(s) = J * Vec3::Unit(k).cross(p);
    }
    const Mat9 AAt = A * A.transpose();
    const Eigen::LDLT<Mat9> ldlt(AAt);
    std::array<Mat9, 3> out;
    for (int k = 0; k < 3; ++k) {
      const Mat9 Lk = ldlt.solve(A * B[k].transpose()).transpose();  // B A^T (A A^T)^-1
      out[k] = 0.5 * (Lk - Lk.transpose());
    }
    return out;
  }();
  return L;
}

Mat3 rotation_z_to(const Vec3& n_in) {
  const Vec3 n = n_in.normalized();
  if (n.z() >= -0.5) return minimal_rotation_from_z(n);
  // z -> -z by a half turn about x, then -z -> n (the minimal rotation taking z to -n).
  const Mat3 half_turn_x = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return minimal_rotation_from_z(-n) * half_turn_x;
}

Mat3 rotation_about_z(double t) {
  Mat3 R;
  R << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  return R;
}

const OctahedralZFamily& octahedral_z_family() {
  static const OctahedralZFamily F = [] {
    // D(R_z(t)) ref = h0 + cos 4t h4 + sin 4t h_-4: read off at 4t = 0, pi, pi/2.
    const Vec9 ref = reference_octahedral_band4();
    const Vec9 r0 = ref;
    const Vec9 r_pi4 = band4_rotation(rotation_about_z(kPi / 4)) * ref;
    const Vec9 r_pi8 = band4_rotation(rotation_about_z(kPi / 8)) * ref;
    OctahedralZFamily out;
    out.h0 = 0.5 * (r0 + r_pi4);
    out.h4 = 0.5 * (r0 - r_pi4);
    out.hm4 = r_pi8 - out.h0;
    return out;
  }();
  return F;
}

Vec9 boundary_family_band4(const Vec3& n, double c, double s) {
  const OctahedralZFamily& F = octahedral_z_family();
  return band4_rotation(rotation_z_to(n)) * (F.h0 + c * F.h4 + s * F.hm4);
}

Mat3 project_to_boundary_family(const Vec3& n, const Vec9& q) {
  const OctahedralZFamily& F = octahedral_z_family();
  const Mat3 Rn = rotation_z_to(n);
  const Vec9 qp = band4_rotation(Rn).transpose() * q;
  // Maximize <h0 + cos 4t h4 + sin 4t h_-4, qp> over t.
  const double a = qp.dot(F.h4), b = qp.dot(F.hm4);
  const double t = (a == 0 && b == 0) ? 0.0 : std::atan2(b, a) / 4;
  return Rn * rotation_about_z(t);
}

Mat3 refine_octahedral_frame(const Vec9& q, const Mat3& start) {
  Mat3 Q = start;
  projector().refine(q, Q);
  return Q;
}

Mat3 project_to_octahedral_frame(const Vec9& q) {
  return best_frame(q, {projector().sample_start(q), Mat3::Identity()});
}

Mat3 nearest_rotation_to_directions(const std::array<Vec3, 3>& dirs, int count) {
  SKEWFRAME_CHECK(count >= 2 && count <= 3);
  Mat3 M;
  M.col(0) = dirs[0].normalized();
  M.col(1) = dirs[1].normalized();
  M.col(2) = count == 3 ? dirs[2].normalized() : Vec3(M.col(0).cross(M.col(1)).normalized());
  if (M.determinant() < 0) M.col(2) = -M.col(2);  // lines are sign-free
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {  // only for a (rejected) singular M; stay a rotation
    Mat3 U = svd.matrixU();
    U.col(2) = -U.col(2);
    R = U * svd.matrixV().transpose();
  }
  return R;
}

// ---------------------------------------------------------------------------------
// Constraints.

namespace {

const double kDegenerateAngle = deg2rad(kDegenerateFrameDeg);

bool degenerate_frame(const Vec3& u, const Vec3& v, const Vec3& w) {
  return degenerate_frame_3d({u, v, w}, kDegenerateAngle);
}

Vec3 safe_normalized(const Vec3& v) {
  const double n = v.norm();
  return n > 0 && std::isfinite(n) ? Vec3(v / n) : Vec3::UnitX();
}

// apply_constraints_3d; with `orthogonal`, the free directions are always completed
// orthogonally (the random orthogonal start stays orthonormal where the fixed
// directions are).
void impose_constraints(FrameField3D& F, const Constraints3D& C, bool orthogonal) {
  SKEWFRAME_CHECK(C.facets.size() == F.dirs.size());
  for (int k = 0; k < F.size(); ++k) {
    const FacetConstraint3D& c = C.facets[k];
    if (c.count == 0) continue;
    std::array<Vec3, 3>& d = F.dirs[k];
    for (auto& x : d) x = safe_normalized(x);
    std::array<Vec3, 3> fixed;
    for (int i = 0; i < c.count; ++i) fixed[i] = c.dir[i].normalized();
    if (c.count >= 3) {
      d = fixed;
    } else if (c.count == 2) {
      // The free direction: the field's one most transversal to the fixed plane.
      int r = 0;
      for (int i = 1; i < 3; ++i)
        if (sin_to_plane(d[i], fixed[0], fixed[1]) > sin_to_plane(d[r], fixed[0], fixed[1])) r = i;
      Vec3 w = d[r];
      if (orthogonal || sin_to_plane(w, fixed[0], fixed[1]) < std::sin(kDegenerateAngle)) {
        const Vec3 cr = fixed[0].cross(fixed[1]).normalized();
        w = cr.dot(w) < 0 ? Vec3(-cr) : cr;
      }
      d = {fixed[0], fixed[1], w};
    } else {
      const Vec3& n = fixed[0];
      // Drop the field's direction most aligned with n; keep the other two, in order.
      int r = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(d[i].dot(n)) > std::abs(d[r].dot(n))) r = i;
      Vec3 a = d[(r + 1) % 3], b = d[(r + 2) % 3];
      if (r == 1) std::swap(a, b);  // keep the field's order (0, 2)
      if (orthogonal || degenerate_frame(n, a, b)) {
        // Nearest orthonormal pair in the plane perpendicular to n (2D Procrustes).
        const Mat3 Rn = rotation_z_to(n);
        const Eigen::Matrix<double, 3, 2> E = Rn.leftCols<2>();
        Eigen::Matrix2d M;
        M.col(0) = E.transpose() * a;
        M.col(1) = E.transpose() * b;
        const Eigen::JacobiSVD<Eigen::Matrix2d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Matrix2d O = svd.matrixU() * svd.matrixV().transpose();
        a = E * O.col(0);
        b = E * O.col(1);
      }
      d = {n, a, b};
    }
  }
}

}  // namespace

void apply_constraints_3d(FrameField3D& F, const Constraints3D& C) { impose_constraints(F, C, false); }

// ---------------------------------------------------------------------------------
// Smooth initialization (Ray et al. 2016).

namespace {

constexpr int kSmoothingSweeps = 10;
// A projection reaching this fraction of the largest possible value |q| |ref| is kept
// without trying further starts.
constexpr double kGoodFit = 0.9;
// Relative residual of the conjugate gradient solve (an initialization; on a box the
// constant field comes out exact to ~1e-12 deg after projection).
constexpr double kSolveTolerance = 1e-10;

enum TetKind : char { kFree = 0, kBoundary = 1, kFixed = 2 };

FrameField3D smooth_octahedral_field(int nk, const std::vector<TetPair>& pairs, const Constraints3D& C) {
  const FrameProjector& P = projector();
  const OctahedralZFamily& Fam = octahedral_z_family();

  std::vector<char> kind(nk, kFree);
  std::vector<Mat3> frame(nk, Mat3::Identity());  // fixed rotation / R_n
  for (int k = 0; k < nk; ++k) {
    const int c = C.facets[k].count;
    if (c == 1) {
      kind[k] = kBoundary;
      frame[k] = rotation_z_to(C.facets[k].dir[0]);
    } else if (c >= 2) {
      kind[k] = kFixed;
      frame[k] = nearest_rotation_to_directions(C.facets[k].dir, c);
    }
  }
  // A component without any constrained tet: pin its first tet to the reference frame.
  std::vector<int> parent(nk);
  for (int i = 0; i < nk; ++i) parent[i] = i;
  auto root = [&](int x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
  for (const auto& p : pairs) parent[root(p.i)] = root(p.j);
  std::vector<char> has_data(nk, 0);
  for (int k = 0; k < nk; ++k) has_data[root(k)] |= kind[k] != kFree;
  for (int k = 0; k < nk; ++k) {
    if (!has_data[root(k)]) { has_data[root(k)] = 1; kind[k] = kFixed; frame[k] = Mat3::Identity(); }
  }

  // q_k = A_k x_k + b_k.
  std::vector<int> offset(nk, -1), nvar(nk, 0);
  int n = 0;
  for (int k = 0; k < nk; ++k) {
    nvar[k] = kind[k] == kFree ? 9 : kind[k] == kBoundary ? 2 : 0;
    offset[k] = n;
    n += nvar[k];
  }
  std::vector<Eigen::Matrix<double, 9, Eigen::Dynamic>> A(nk);
  std::vector<Vec9> b(nk);
  for (int k = 0; k < nk; ++k) {
    if (kind[k] == kFree) {
      A[k] = Mat9::Identity();
      b[k].setZero();
    } else if (kind[k] == kBoundary) {
      const Mat9 D = band4_rotation(frame[k]);
      A[k].resize(9, 2);
      A[k].col(0) = D * Fam.h4;
      A[k].col(1) = D * Fam.hm4;
      b[k] = D * Fam.h0;
    } else {
      A[k].resize(9, 0);
      b[k] = band4_rotation(frame[k]) * P.ref;
    }
  }
  std::vector<Vec9> q(b);
  if (n > 0) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(pairs.size() * 4 * 81 / 2);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    auto add_block = [&](int r0, int c0, const Eigen::MatrixXd& M) {
      for (int cc = 0; cc < M.cols(); ++cc)
        for (int rr = 0; rr < M.rows(); ++rr)
          if (M(rr, cc) != 0) trip.emplace_back(r0 + rr, c0 + cc, M(rr, cc));
    };
    double wsum = 0;
    for (const auto& p : pairs) {
      const int i = p.i, j = p.j;
      wsum += p.w;
      const Vec9 db = b[i] - b[j];
      if (nvar[i] > 0) {
        add_block(offset[i], offset[i], p.w * A[i].transpose() * A[i]);
        rhs.segment(offset[i], nvar[i]) -= p.w * A[i].transpose() * db;
      }
      if (nvar[j] > 0) {
        add_block(offset[j], offset[j], p.w * A[j].transpose() * A[j]);
        rhs.segment(offset[j], nvar[j]) += p.w * A[j].transpose() * db;
      }
      if (nvar[i] > 0 && nvar[j] > 0) {
        const Eigen::MatrixXd Aij = -p.w * A[i].transpose() * A[j];
        add_block(offset[i], offset[j], Aij);
        add_block(offset[j], offset[i], Aij.transpose());
      }
    }
    const double mean_w = pairs.empty() ? 1.0 : wsum / static_cast<double>(pairs.size());
    const double eps = 1e-9 * mean_w * Fam.h4.squaredNorm();
    for (int k = 0; k < nk; ++k)
      if (kind[k] == kBoundary)
        for (int m = 0; m < 2; ++m) trip.emplace_back(offset[k] + m, offset[k] + m, eps);
    Eigen::SparseMatrix<double> H(n, n);
    H.setFromTriplets(trip.begin(), trip.end());
    trip.clear();
    trip.shrink_to_fit();
    // Conjugate gradients, Jacobi preconditioner (a sparse Cholesky factorization of this
    // 9-unknowns-per-tet system fills in badly: SimplicialLDLT took ~70 s per 10k tets).
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(kSolveTolerance);
    cg.setMaxIterations(std::max(1000, 2 * n));
    cg.compute(H);
    const Eigen::VectorXd x = cg.solve(rhs);  // used even at the iteration cap: a start
    if (!x.allFinite()) throw NumericalError("3D frame field initialization: the solve produced NaN");
    for (int k = 0; k < nk; ++k)
      if (nvar[k] > 0) q[k] = A[k] * x.segment(offset[k], nvar[k]) + b[k];
  }

  // Projection onto the nearest frames, then smoothing sweeps (Jacobi, so the result
  // does not depend on the numbering of the tets beyond rounding).
  std::vector<Mat3> Q(nk);
  std::vector<Vec9> v(nk);
  auto project = [&](int k, const Vec9& target, const Mat3* warm) {
    if (kind[k] == kFixed) {
      Q[k] = frame[k];
      v[k] = b[k];
    } else if (kind[k] == kBoundary) {
      // Within the family: t = atan2(<q, D(R_n) h_-4>, <q, D(R_n) h4>) / 4.
      const double cc = A[k].col(0).dot(target), ss = A[k].col(1).dot(target);
      Q[k] = frame[k] * rotation_about_z(cc == 0 && ss == 0 ? 0.0 : std::atan2(ss, cc) / 4);
      v[k] = frame_band4(Q[k]);
    } else if (warm) {
      // The sample start only when the warm start is not clearly the nearest frame.
      Q[k] = best_frame(target, {*warm, P.sample_start(target)}, &v[k], kGoodFit);
    } else {
      Q[k] = best_frame(target, {P.sample_start(target), Mat3::Identity()}, &v[k], kGoodFit);
    }
  };
  // Each tet's projection is its own (the projector is shared read-only), so these
  // loops run on the OpenMP team with results independent of the thread count.
#pragma omp parallel for schedule(dynamic, 64)
  for (int k = 0; k < nk; ++k) project(k, q[k], nullptr);

  std::vector<double> W(nk, 0.0);
  for (const auto& p : pairs) { W[p.i] += p.w; W[p.j] += p.w; }
  for (int sweep = 0; sweep < kSmoothingSweeps; ++sweep) {
    std::vector<Vec9> acc(nk, Vec9::Zero());
    for (const auto& p : pairs) {
      acc[p.i] += p.w * v[p.j];
      acc[p.j] += p.w * v[p.i];
    }
    const std::vector<Mat3> Qold = Q;
#pragma omp parallel for schedule(dynamic, 64)
    for (int k = 0; k < nk; ++k) {
      if (kind[k] == kFixed || W[k] == 0) continue;
      project(k, v[k] + acc[k] / W[k], &Qold[k]);
    }
  }

  FrameField3D F;
  F.dirs.resize(nk);
  for (int k = 0; k < nk; ++k) F.dirs[k] = {Vec3(Q[k].col(0)), Vec3(Q[k].col(1)), Vec3(Q[k].col(2))};
  return F;
}

Vec3 random_unit(std::mt19937_64& rng, std::normal_distribution<double>& g) {
  for (;;) {
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = g(rng);  // sequenced: same stream on every compiler
    const double n = v.norm();
    if (n > 1e-9) return v / n;
  }
}

}  // namespace

FrameField3D init_field_3d(const TetMesh& mesh, const TetTopology& /*topo*/,
                           const std::vector<TetPair>& pairs, const Constraints3D& C,
                           const InitOptions2D& opt) {
  const int nk = mesh.num_facets();
  SKEWFRAME_CHECK(static_cast<int>(C.facets.size()) == nk);
  FrameField3D F;
  if (opt.kind == InitKind::Smooth || opt.kind == InitKind::PolyVector) {
    F = smooth_octahedral_field(nk, pairs, C);
    if (opt.kind == InitKind::PolyVector) {
      apply_constraints_3d(F, C);
      return polyvector_start_3d(nk, pairs, C, F).field;
    }
  } else {
    F.dirs.resize(nk);
    std::mt19937_64 rng(opt.seed);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int k = 0; k < nk; ++k) {
      if (opt.kind == InitKind::RandomOrthogonal) {
        // Uniform random rotation: a normalized Gaussian quaternion.
        Eigen::Vector4d a;
        do {
          for (int i = 0; i < 4; ++i) a[i] = g(rng);
        } while (a.norm() < 1e-9);
        a.normalize();
        const Mat3 R = Eigen::Quaterniond(a[0], a[1], a[2], a[3]).toRotationMatrix();
        F.dirs[k] = {Vec3(R.col(0)), Vec3(R.col(1)), Vec3(R.col(2))};
      } else {
        F.dirs[k][0] = random_unit(rng, g);
        F.dirs[k][1] = random_unit(rng, g);
        F.dirs[k][2] = random_unit(rng, g);
      }
    }
  }
  // The random orthogonal start: random rotations about the fixed direction (and
  // orthogonal completions of two fixed ones) on constrained tets.
  if (opt.kind == InitKind::RandomOrthogonal) impose_constraints(F, C, true);
  apply_constraints_3d(F, C);
  return F;
}

}  // namespace skewframe
