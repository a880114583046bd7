// Micro-benchmarks (Google Benchmark) of the smoothness energies with their gradient:
// SmoothnessEnergy2D::evaluate(X, &grad) and SmoothnessEnergy3D::evaluate(X, &grad),
// the kernel every diffusion step calls many times. The meshes are the benchmark
// models (bench/models/plate.geo, twisted_bar.geo) meshed in-process by gmsh at a few
// target edge lengths; X holds random unit directions (fixed seed). Each benchmark
// reports `facets`, `pairs` and `ns_per_facet` (time of one evaluate divided by the
// number of facets) besides the usual time per call.
//
//   build/bench/skewframe_energy_bench [--benchmark_filter=...] [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "skewframe/field/energy_2d.h"
#include "skewframe/core/allocator.h"
#include "skewframe/core/threads.h"
#include "skewframe/field/energy_3d.h"
#include "skewframe/field/gauss_newton.h"
#include "skewframe/field/init_3d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/mesh/tet_mesh.h"
#include "skewframe/mesh/tet_topology.h"
#include "skewframe/mesh/tri_mesh.h"
#include "skewframe/mesh/tri_topology.h"

namespace {

using namespace skewframe;

const std::string kModels = SKEWFRAME_BENCH_MODELS;

struct Problem2D {
  int facets = 0;
  std::size_t pairs = 0;
  std::unique_ptr<SmoothnessEnergy2D> energy;
  Eigen::VectorXd X;
};

struct Problem3D {
  int facets = 0;
  std::size_t pairs = 0;
  std::unique_ptr<SmoothnessEnergy3D> energy;
  Eigen::VectorXd X;
};

// The plate meshed with edge length h (h = 0.15: about 5.9k triangles), the energy with
// the CLI's defaults (lambda 1.5, uniform weights, equivariant c4), X = random unit
// double-angle vectors. Cached per h: meshing is not part of the measurement.
const Problem2D& problem_2d(double h) {
  static std::map<double, Problem2D> cache;
  auto it = cache.find(h);
  if (it != cache.end()) return it->second;
  ReadOptions ro;
  ro.size = h;
  ro.dim = 2;
  const TriMesh2D mesh = planar_tri_mesh(read_mesh(kModels + "/plate.geo", ro));
  const TriTopology topo = build_tri_topology(mesh);
  Problem2D p;
  p.facets = mesh.num_facets();
  auto pairs = facet_pairs_2d(mesh, topo, PairWeighting::Uniform);
  p.pairs = pairs.size();
  p.energy = std::make_unique<SmoothnessEnergy2D>(std::move(pairs), p.facets, 1.5, FourierOptions{});
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI);
  p.X.resize(4 * p.facets);
  for (int i = 0; i < 2 * p.facets; ++i) {
    const double a = angle(rng);
    p.X[2 * i] = std::cos(a);
    p.X[2 * i + 1] = std::sin(a);
  }
  return cache.emplace(h, std::move(p)).first->second;
}

// The twisted bar meshed with edge length h (h = 0.1: about 19k tets), lambda 1,
// uniform weights, X = three random unit directions per tet.
const Problem3D& problem_3d(double h) {
  static std::map<double, Problem3D> cache;
  auto it = cache.find(h);
  if (it != cache.end()) return it->second;
  ReadOptions ro;
  ro.size = h;
  ro.dim = 3;
  const TetMesh mesh = build_tet_mesh(read_mesh(kModels + "/twisted_bar.geo", ro));
  const TetTopology topo = build_tet_topology(mesh);
  Problem3D p;
  p.facets = mesh.num_facets();
  auto pairs = facet_pairs_3d(mesh, topo, PairWeighting::Uniform);
  p.pairs = pairs.size();
  p.energy = std::make_unique<SmoothnessEnergy3D>(std::move(pairs), p.facets, 1.0);
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  p.X.resize(9 * p.facets);
  for (int i = 0; i < 3 * p.facets; ++i) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    p.X.segment<3>(3 * i) = d.normalized();
  }
  return cache.emplace(h, std::move(p)).first->second;
}

template <class P>
void report(benchmark::State& state, const P& p) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * p.facets);
  state.counters["facets"] = p.facets;
  state.counters["pairs"] = static_cast<double>(p.pairs);
  // seconds per facet per evaluate, shown in ns by the kInvert flag on a rate
  state.counters["ns_per_facet"] = benchmark::Counter(
      1e-9 * p.facets, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The energy with its gradient, and its value alone, on problem(h); state.range(0) is
// the target edge length h in units of 1e-3.
template <class P>
void evaluate_with_gradient(benchmark::State& state, const P& p) {
  Eigen::VectorXd grad(p.X.size());
  for (auto _ : state) {
    grad.setZero();
    benchmark::DoNotOptimize(p.energy->evaluate(p.X, &grad));
    benchmark::ClobberMemory();
  }
  report(state, p);
}

template <class P>
void evaluate_value_only(benchmark::State& state, const P& p) {
  for (auto _ : state) benchmark::DoNotOptimize(p.energy->evaluate(p.X, nullptr));
  report(state, p);
}

void BM_Energy2D_EvaluateWithGradient(benchmark::State& state) {
  evaluate_with_gradient(state, problem_2d(state.range(0) * 1e-3));
}
void BM_Energy2D_EvaluateValueOnly(benchmark::State& state) {
  evaluate_value_only(state, problem_2d(state.range(0) * 1e-3));
}
void BM_Energy3D_EvaluateWithGradient(benchmark::State& state) {
  evaluate_with_gradient(state, problem_3d(state.range(0) * 1e-3));
}
void BM_Energy3D_EvaluateValueOnly(benchmark::State& state) {
  evaluate_value_only(state, problem_3d(state.range(0) * 1e-3));
}

// One Gauss-Newton diffusion step (field/gauss_newton.h: an evaluation with the
// Jacobians, the preconditioned CG, the line search) from X, every direction free, at
// tau = 0.5 and the CLI's default CG settings; state.range(0) is h in units of 1e-3,
// state.range(1) the thread count. Reports the CG iterations of a step. 2D on the plate,
// 3D on the twisted bar (as above).
template <class P>
void gauss_newton_step(benchmark::State& state, const P& p, int dim) {
  const ScopedThreads threads(static_cast<int>(state.range(1)));
  std::vector<int> free_slots(dim * p.facets);
  for (int s = 0; s < dim * p.facets; ++s) free_slots[s] = s;
  const GaussNewtonDiffusion gn(p.energy->model(), p.facets, dim, free_slots, {}, 10.0);
  int cg = 0;
  for (auto _ : state) {
    Eigen::VectorXd X = p.X;
    cg = gn.solve(X, 0.5, GaussNewtonOptions{});
    benchmark::DoNotOptimize(X.data());
  }
  report(state, p);
  state.counters["cg_iterations"] = cg;
  state.counters["threads"] = threads.used();
}
void BM_GaussNewtonStep2D(benchmark::State& state) { gauss_newton_step(state, problem_2d(state.range(0) * 1e-3), 2); }
void BM_GaussNewtonStep3D(benchmark::State& state) { gauss_newton_step(state, problem_3d(state.range(0) * 1e-3), 3); }

// 2D: h = 0.15, 0.06, 0.03 (about 5.9k, 37k, 150k triangles).
// 3D: h = 0.2, 0.1, 0.07, 0.05 (about 2.7k, 19k, 55k, 148k tets).
BENCHMARK(BM_Energy2D_EvaluateWithGradient)->Arg(150)->Arg(60)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Energy2D_EvaluateValueOnly)->Arg(150)->Arg(60)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GaussNewtonStep2D)->Args({60, 1})->Args({60, 2})->Args({30, 1})->Args({30, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GaussNewtonStep3D)->Args({100, 1})->Args({100, 2})->Args({70, 1})->Args({70, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Energy3D_EvaluateWithGradient)->Arg(200)->Arg(100)->Arg(70)->Arg(50)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Energy3D_EvaluateValueOnly)->Arg(200)->Arg(100)->Arg(70)->Arg(50)->Unit(benchmark::kMicrosecond);

}  // namespace

// The allocator setting of the command line tool (core/allocator.h), so that the
// kernels are measured as the tool runs them.
int main(int argc, char** argv) {
  skewframe::keep_freed_memory_for_reuse();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
