// skewframe._core: the Python bindings of the library (pybind11, numpy). They make the
// calls `skewframe field` and `skewframe quad` make (read, check, compute_field_2d /
// compute_field_3d, quad_mesh_2d, the writers of io/field_files.h and the report of
// io/report_json.h), with the command's options as keyword arguments and the same
// defaults (those of the library's option structs). Errors: the library's UsageError
// and InputError become ValueError with the command's message, NumericalError
// ArithmeticError, OutputError OSError. The GIL is released while reading and solving;
// the progress callback takes it back for each call. The Python-facing API is
// skewframe/__init__.py, which documents it.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <ctime>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "skewframe/core/allocator.h"
#include "skewframe/core/errors.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"
#include "skewframe/io/field_files.h"
#include "skewframe/io/output_error.h"
#include "skewframe/io/quad_outputs_2d.h"
#include "skewframe/io/read_mesh.h"
#include "skewframe/analysis/run_warnings.h"
#include "skewframe/io/report_json.h"
#include "skewframe/io/report_quad_json.h"
#include "skewframe/meshing/quad_pipeline_2d.h"
#include "skewframe/representation/sh_3d.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace skewframe;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A Python exception raised inside the progress callback: it unwinds the solver (the
// callback runs between iterations, outside parallel regions) and is raised again once
// the GIL is held.
struct CallbackAbort {};

// ---------------------------------------------------------------------------------
// Options, as the command line takes them (cli/field_command.cpp), checked the same way.

template <class E>
E parse_choice(const std::string& v, const std::map<std::string, E>& m, const char* what) {
  auto it = m.find(v);
  if (it != m.end()) return it->second;
  std::string names;
  for (const auto& [k, e] : m) names += (names.empty() ? "" : ", ") + k;
  throw UsageError(std::string("unknown ") + what + " '" + v + "' (" + names + ")");
}

struct Options {
  std::optional<int> dim;
  std::string size;  // "" default, an absolute length, or "P%"
  std::optional<double> lambda, tau, b;
  // The 3D continuation: the library's defaults (FieldOptions3D, pipeline_3d.h).
  double continuation = FieldOptions3D{}.continuation;
  int continuation_check = FieldOptions3D{}.continuation_check;
  double continuation_tolerance = FieldOptions3D{}.continuation_tolerance;
  std::string c4 = "equivariant", energy = "ours", weights = "uniform", init, solver, descent;
  std::uint64_t seed = 1;
  std::optional<double> feature_angle, tolerance, settle_tolerance, momentum;
  std::string constraints;
  std::optional<int> max_iterations, window, explore_iterations, inner_iterations;
  int threads = 0;
  py::object progress;  // None or a callable(iteration, energy, decrease, seconds)
  bool reject_tets = false;  // quad() without dim: a tet mesh is an input error
  bool surface = false;      // as --surface: a model's surfaces, the 2D field on them
};

// --size: a positive length, or "P%" of the bounding box diagonal.
void parse_size(const std::string& text, ReadOptions& ro) { parse_mesh_size(text, ro, "size"); }

// The options both dimensions share, into a FieldOptions2D (as the command does).
FieldOptions2D common_options(const Options& a) {
  FieldOptions2D o;
  o.weights = parse_choice<PairWeighting>(a.weights, {{"uniform", PairWeighting::Uniform}, {"geometric", PairWeighting::Geometric}}, "weights");
  if (!a.init.empty())
    o.init.kind = parse_choice<InitKind>(a.init, {{"polyvector", InitKind::PolyVector}, {"smooth", InitKind::Smooth}, {"random-orthogonal", InitKind::RandomOrthogonal}, {"random", InitKind::Random}}, "init");
  o.init.seed = a.seed;
  o.constraints_file = a.constraints;
  if (a.feature_angle) o.constraints.feature_angle_deg = *a.feature_angle;
  if (!a.solver.empty())
    o.mbo.solver = parse_choice<MboSolver>(a.solver, {{"manifold", MboSolver::Manifold}, {"gauss-newton", MboSolver::GaussNewton}, {"lbfgs", MboSolver::Lbfgs}, {"paper", MboSolver::Paper}}, "solver");
  if (!a.descent.empty())
    o.mbo.descend.method = parse_choice<DescendMethod>(a.descent, {{"gauss-newton", DescendMethod::GaussNewton}, {"lbfgs", DescendMethod::Lbfgs}}, "descent");
  if (a.threads < 0) throw UsageError("threads must be >= 0");
  o.mbo.threads = a.threads;
  if (a.max_iterations) o.mbo.max_iterations = *a.max_iterations;
  if (a.tolerance) o.mbo.tolerance = *a.tolerance;
  if (a.window) o.mbo.window = *a.window;
  if (a.explore_iterations) o.mbo.explore_iterations = *a.explore_iterations;
  if (a.settle_tolerance) o.mbo.settle_tolerance = *a.settle_tolerance;
  if (a.momentum) o.mbo.momentum = *a.momentum;
  if (a.inner_iterations) o.mbo.inner_max_iterations = *a.inner_iterations;
  if (o.mbo.max_iterations < 0) throw UsageError("max_iterations must be >= 0");
  if (!(o.mbo.tolerance >= 0)) throw UsageError("tolerance must be >= 0");
  if (o.mbo.window < 1) throw UsageError("window must be >= 1");
  if (o.mbo.explore_iterations < 0) throw UsageError("explore_iterations must be >= 0");
  if (!(o.mbo.settle_tolerance >= 0)) throw UsageError("settle_tolerance must be >= 0");
  if (!(o.mbo.momentum >= 0 && o.mbo.momentum <= 10)) throw UsageError("momentum must be in [0, 10]");
  if (o.mbo.inner_max_iterations < 1) throw UsageError("inner_iterations must be >= 1");
  if (!(a.continuation >= 0 && a.continuation < 1)) throw UsageError("continuation must be in [0, 1)");
  if (a.continuation_check < 0) throw UsageError("continuation_check must be >= 0");
  if (!(a.continuation_tolerance >= 0)) throw UsageError("continuation_tolerance must be >= 0");
  if (a.dim && *a.dim != 2 && *a.dim != 3) throw UsageError("dim must be 2 or 3");
  return o;
}

FieldOptions2D options_2d(const Options& a) {
  FieldOptions2D o = common_options(a);
  o.fourier.c4 = parse_choice<C4Form>(a.c4, {{"paper", C4Form::Paper}, {"equivariant", C4Form::Equivariant}}, "c4 form");
  o.fourier.kind = parse_choice<Coefficients2D>(a.energy, {{"ours", Coefficients2D::Ours}, {"polyvector", Coefficients2D::PolyVector}}, "energy");
  if (a.lambda) o.lambda = *a.lambda;
  if (a.tau) o.mbo.tau = *a.tau;
  if (a.b) o.mbo.b = *a.b;
  return o;
}

FieldOptions3D options_3d(const Options& a) {
  const FieldOptions2D c = common_options(a);
  FieldOptions3D o;
  o.weights = c.weights;
  o.constraints.feature_angle_deg = c.constraints.feature_angle_deg;
  o.constraints_file = c.constraints_file;
  o.init = c.init;
  o.mbo = c.mbo;
  apply_mbo_defaults_3d(o, !a.solver.empty(), !a.descent.empty(), !a.init.empty(), a.tau, a.b);
  if (a.lambda) o.lambda = *a.lambda;
  o.continuation = a.continuation;
  o.continuation_check = a.continuation_check;
  o.continuation_tolerance = a.continuation_tolerance;
  return o;
}

// report.json "parameters", as the command writes them.
nlohmann::json parameters_json(const Options& a, const std::string& input, int dim, double lambda,
                               const MboOptions& mbo, double feature_angle, const std::string& init) {
  nlohmann::json p = mbo_parameters_json(mbo);
  p.update({{"input", input}, {"dim", dim}, {"size", a.size.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.size)},
            {"lambda", lambda}, {"weights", a.weights}, {"init", a.init.empty() ? init : a.init}, {"seed", a.seed},
            {"feature_angle_deg", feature_angle}, {"constraints", a.constraints}});
  if (dim == 2) {
    p["surface"] = a.surface;
    p["c4"] = a.c4;
    p["energy"] = a.energy;
  } else {
    p["printed_lambda"] = kGeometricBand2Weight * lambda;
    p["continuation_check"] = a.continuation_check;
    p["continuation_tolerance"] = a.continuation_tolerance;
    p["repair"] = repair_parameters_json(mbo);
  }
  return p;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// ---------------------------------------------------------------------------------
// Input: a path, or numpy arrays.

constexpr const char* kArraysSource = "<arrays>";

// points (N x 3, or N x 2 for z = 0) and elements (M x 3 triangles or M x 4 tets).
RawMesh raw_from_arrays(const py::array& points_in, const py::array& elements_in) {
  if (points_in.ndim() != 2 || (points_in.shape(1) != 2 && points_in.shape(1) != 3))
    throw UsageError(std::string(kArraysSource) + ": points must be an array of shape (N, 3) or (N, 2), not " +
                     py::str(py::object(points_in.attr("shape"))).cast<std::string>());
  if (elements_in.ndim() != 2 || (elements_in.shape(1) != 3 && elements_in.shape(1) != 4))
    throw UsageError(std::string(kArraysSource) +
                     ": elements must be an array of shape (M, 3) (triangles) or (M, 4) (tetrahedra), not " +
                     py::str(py::object(elements_in.attr("shape"))).cast<std::string>());
  const char kind = elements_in.dtype().kind();
  if (kind != 'i' && kind != 'u' && !(kind == 'b' && elements_in.shape(0) == 0))
    throw UsageError(std::string(kArraysSource) + ": elements must be integers (vertex indices), not " +
                     py::str(py::object(elements_in.dtype())).cast<std::string>());
  const char pkind = points_in.dtype().kind();
  if (pkind != 'f' && pkind != 'i' && pkind != 'u')
    throw UsageError(std::string(kArraysSource) + ": points must be real numbers, not " +
                     py::str(py::object(points_in.dtype())).cast<std::string>());
  const auto P = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points_in);
  const auto E = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(elements_in);
  if (!P || !E) throw UsageError(std::string(kArraysSource) + ": cannot read the arrays as numbers");
  RawMesh raw;
  raw.source = kArraysSource;
  const py::ssize_t np = P.shape(0), dp = P.shape(1), ne = E.shape(0), de = E.shape(1);
  if (np > 2000000000 || ne > 2000000000) throw UsageError(std::string(kArraysSource) + ": too many points or elements");
  auto p = P.unchecked<2>();
  auto e = E.unchecked<2>();
  raw.points.resize(np);
  for (py::ssize_t i = 0; i < np; ++i) raw.points[i] = Vec3(p(i, 0), p(i, 1), dp == 3 ? p(i, 2) : 0.0);
  const char* what = de == 3 ? "triangle " : "tet ";
  for (py::ssize_t i = 0; i < ne; ++i)
    for (py::ssize_t k = 0; k < de; ++k)
      if (e(i, k) < 0 || e(i, k) >= np)
        throw InputError(std::string(kArraysSource) + ": " + what + std::to_string(i) + ": vertex index " +
                         std::to_string(e(i, k)) + " out of range (" + std::to_string(np) + " points)");
  if (de == 3) {
    raw.triangles.resize(ne);
    for (py::ssize_t i = 0; i < ne; ++i) raw.triangles[i] = {int(e(i, 0)), int(e(i, 1)), int(e(i, 2))};
  } else {
    raw.tets.resize(ne);
    for (py::ssize_t i = 0; i < ne; ++i) raw.tets[i] = {int(e(i, 0)), int(e(i, 1)), int(e(i, 2)), int(e(i, 3))};
  }
  return raw;
}

// The mesh of `source` (a path, a pathlib.Path, or a points array with `elements`).
RawMesh read_input(const py::object& source, const py::object& elements, const Options& a, std::string& input) {
  ReadOptions ro;
  parse_size(a.size, ro);
  if (a.reject_tets) ro.min_elements = kMeshingMinElements;  // quad(): as the command
  if (a.surface && a.dim && *a.dim == 3) throw UsageError("surface computes a 2D field on a surface: it excludes dim=3");
  ro.dim = (a.dim && *a.dim == 2) || a.surface ? 2 : 3;  // a model without volumes meshes to triangles only
  const bool is_path = py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__");
  if (is_path) {
    if (!elements.is_none()) throw UsageError("elements must not be given with a path");
    input = py::str(py::module_::import("os").attr("fspath")(source)).cast<std::string>();
    py::gil_scoped_release release;  // gmsh may mesh a model for a while
    return read_mesh(input, ro);
  }
  if (elements.is_none()) throw UsageError("give a mesh path, or points and elements arrays");
  input = kArraysSource;
  const py::array points = py::array::ensure(source), elems = py::array::ensure(elements);
  if (!points || !elems) throw UsageError(std::string(kArraysSource) + ": points and elements must be arrays");
  return raw_from_arrays(points, elems);
}

bool is_3d(const RawMesh& raw, const Options& a) {
  return (a.dim && *a.dim == 3) || (!a.dim && !a.surface && has_volume(raw));
}

// ---------------------------------------------------------------------------------
// Results.

struct Field {
  std::variant<FieldResult2D, FieldResult3D> result;
  nlohmann::json report;
  Clock::time_point start;
  bool three_d() const { return result.index() == 1; }
  const FieldResult2D& r2() const { return std::get<0>(result); }
  const FieldResult3D& r3() const { return std::get<1>(result); }
};

// Installs the progress hook: Ctrl-C is honoured between iterations, and the callback,
// if any, is called with the GIL held. A Python exception in either stops the solve.
// The hook holds the callable as a borrowed pointer (the caller's Options keeps it
// alive): the solver copies its options without the GIL, which must not touch a
// reference count.
void install_progress(MboOptions& mbo, const py::object& progress, std::shared_ptr<py::error_already_set>& raised) {
  PyObject* callback = progress.is_none() ? nullptr : progress.ptr();
  mbo.on_iteration = [callback, &raised](int it, double e, double rel, double s) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback) {
        const py::handle f(callback);
        f(it, e, rel, s);
      }
    } catch (py::error_already_set& err) {
      raised = std::make_shared<py::error_already_set>(std::move(err));
      throw CallbackAbort{};
    }
  };
}

// Runs `solve` without the GIL; a Python exception of the callback is raised again, a
// NumericalError is renamed after the input like the command does.
template <class Solve>
void run_solver(Solve solve, std::shared_ptr<py::error_already_set>& raised, const std::string& input) {
  try {
    py::gil_scoped_release release;
    solve();
  } catch (const CallbackAbort&) {
  } catch (const NumericalError& e) {
    throw NumericalError(input + ": " + e.what());
  }
  if (raised) {
    raised->restore();
    throw py::error_already_set();
  }
}

std::shared_ptr<Field> compute(const py::object& source, const py::object& elements, const Options& a) {
  const auto t_start = Clock::now();
  std::string input;
  FieldOptions2D o2 = options_2d(a);  // checks every option before reading
  RawMesh raw = read_input(source, elements, a, input);
  if (a.reject_tets && has_volume(raw))
    throw InputError(input + ": the mesh has " + volume_kind(raw) + ": quad meshing is 2D only");
  auto F = std::make_shared<Field>();
  F->start = t_start;
  std::vector<std::string> warnings;
  std::string started_at;
  {
    std::tm tm{};
    const std::time_t now = std::time(nullptr);
    gmtime_r(&now, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    started_at = buf;
  }
  std::shared_ptr<py::error_already_set> raised;
  if (is_3d(raw, a)) {
    FieldOptions3D o = options_3d(a);
    install_progress(o.mbo, a.progress, raised);
    FieldResult3D R;
    run_solver([&] {
      TetMesh mesh = build_tet_mesh(raw);
      const double t_read = seconds_since(t_start);
      R = compute_field_3d(std::move(mesh), o);
      R.timings_s["read"] = t_read;
    }, raised, input);
    R.timings_s["total"] = seconds_since(t_start);
    nlohmann::json params = parameters_json(a, input, 3, o.lambda, o.mbo, o.constraints.feature_angle_deg, o.init.kind == InitKind::Smooth ? "smooth" : "polyvector");
    add_mesh_size(params, raw.mesh_size, raw.mesh_size_rule);
    F->report = report_3d(R, params);
    warnings = input_warnings(input, raw, 3);
    for (auto& m : size_warnings(3, R.mesh.num_facets())) warnings.push_back(std::move(m));
    for (auto& m : result_warnings_3d(R, input, o.mbo.solver, o.mbo.max_iterations)) warnings.push_back(std::move(m));
    F->result = std::move(R);
  } else {
    install_progress(o2.mbo, a.progress, raised);
    FieldResult2D R;
    run_solver([&] {
      TriMesh2D mesh = build_tri_mesh(raw);  // a planar domain or a curved surface
      const double t_read = seconds_since(t_start);
      R = compute_field_2d(std::move(mesh), o2);
      R.timings_s["read"] = t_read;
    }, raised, input);
    R.timings_s["total"] = seconds_since(t_start);
    nlohmann::json params = parameters_json(a, input, 2, o2.lambda, o2.mbo, o2.constraints.feature_angle_deg, "polyvector");
    add_mesh_size(params, raw.mesh_size, raw.mesh_size_rule);
    F->report = report_2d(R, params);
    warnings = input_warnings(input, raw, 2);
    for (auto& m : size_warnings(2, R.mesh.num_facets())) warnings.push_back(std::move(m));
    for (auto& m : result_warnings_2d(R, input, o2.mbo.solver, o2.mbo.max_iterations)) warnings.push_back(std::move(m));
    F->result = std::move(R);
  }
  F->report["solver"] = F->report["parameters"]["solver"];
  F->report["memory"] = {{"peak_rss_mb", peak_rss_mb()}};
  // The trace of report.json: the version, the Python command line (sys.argv), the
  // start time and the run's warnings (the texts the command prints). The module keeps
  // the per-iteration history (the command only with --history).
  F->report["version"] = SKEWFRAME_VERSION;
  nlohmann::json argv = nlohmann::json::array();
  for (const auto& x : py::module_::import("sys").attr("argv")) argv.push_back(py::str(x).cast<std::string>());
  F->report["command"] = argv;
  F->report["started_at"] = started_at;
  F->report["warnings"] = warnings;
  F->report["interrupted"] = false;
  return F;
}

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

py::array_t<double> directions(const Field& F) {
  if (F.three_d()) {
    const auto& d = F.r3().field.dirs;
    py::array_t<double> out({py::ssize_t(d.size()), py::ssize_t(3), py::ssize_t(3)});
    auto o = out.mutable_unchecked<3>();
    for (std::size_t k = 0; k < d.size(); ++k)
      for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) o(k, i, c) = d[k][i][c];
    return out;
  }
  const FieldResult2D& R = F.r2();
  const int nf = R.field.size();
  py::array_t<double> out({py::ssize_t(nf), py::ssize_t(2), py::ssize_t(3)});
  auto o = out.mutable_unchecked<3>();
  for (int t = 0; t < nf; ++t)
    for (int i = 0; i < 2; ++i) {
      const Vec3 d = R.mesh.dir3d(t, line_direction(i == 0 ? R.field.ub[t] : R.field.vb[t]));
      for (int c = 0; c < 3; ++c) o(t, i, c) = d[c];
    }
  return out;
}

template <class Facets>
py::array_t<std::int32_t> fixed_counts(const Facets& facets, int n) {
  py::array_t<std::int32_t> out(n);
  auto o = out.mutable_unchecked<1>();
  for (int t = 0; t < n; ++t) o(t) = facets.empty() ? 0 : facets[t].count;
  return out;
}

py::array_t<double> vec3_rows(const std::vector<Vec3>& v) {
  py::array_t<double> out({py::ssize_t(v.size()), py::ssize_t(3)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) o(i, c) = v[i][c];
  return out;
}

template <std::size_t N>
py::array_t<std::int64_t> index_rows(const std::vector<std::array<int, N>>& v) {
  py::array_t<std::int64_t> out({py::ssize_t(v.size()), py::ssize_t(N)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t c = 0; c < N; ++c) o(i, c) = v[i][c];
  return out;
}

std::vector<Vec3> mesh_points(const Field& F) {
  if (F.three_d()) return F.r3().mesh.vertices;
  std::vector<Vec3> p;
  for (int v = 0; v < F.r2().mesh.num_vertices(); ++v) p.push_back(F.r2().mesh.point3d(v));
  return p;
}

// Writes the command's files into `outdir` through a staging folder beside it (a failed
// write leaves no partial output; result files already in outdir are replaced).
void save(Field& F, const std::string& outdir, int png_size, bool vtu_ascii) {
  if (png_size < 200 || png_size > 20000) throw UsageError("png_size must be in [200, 20000]");
  const auto t_write = Clock::now();
  const fs::path out = fs::absolute(outdir);
  std::error_code ec;
  fs::create_directories(out.parent_path(), ec);
  const fs::path staging = out.parent_path() / (".skewframe-partial-py-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  if (!fs::create_directories(staging, ec) || ec)
    throw OutputError(outdir, "cannot create the output folder (" + ec.message() + ")");
  struct Cleanup {
    fs::path p;
    ~Cleanup() { std::error_code e; fs::remove_all(p, e); }
  } cleanup{staging};
  const FieldFileOptions fo{png_size, vtu_ascii ? VtkEncoding::Ascii : VtkEncoding::Binary};
  nlohmann::json report = F.report;
  {
    py::gil_scoped_release release;
    if (F.three_d()) write_field_files_3d(staging.string(), F.r3(), fo);
    else write_field_files_2d(staging.string(), F.r2(), fo);
  }
  report["timings_s"]["write"] = seconds_since(t_write);
  report["timings_s"]["total"] = seconds_since(F.start);
  {
    const std::string path = (staging / "report.json").string();
    std::ofstream js = open_output_file(path);
    js << report.dump(2) << "\n";
    close_output_file(js, path);
  }
  fs::create_directories(out, ec);
  if (!fs::is_directory(out)) throw OutputError(outdir, "cannot create the output folder");
  for (const auto& e : fs::directory_iterator(staging)) {
    fs::rename(e.path(), out / e.path().filename(), ec);
    if (ec) throw OutputError((out / e.path().filename()).string(), ec.message());
  }
}

Options options_from(const py::kwargs& kw) {
  Options a;
  for (const auto& [key, handle] : kw) {
    const std::string k = py::str(key).cast<std::string>();
    const py::object value = py::reinterpret_borrow<py::object>(handle);
    if (value.is_none() && k != "progress") continue;
    auto num = [&] { return py::float_(value).cast<double>(); };
    auto integer = [&]() -> long long {
      if (py::isinstance<py::bool_>(value) || !py::hasattr(value, "__index__"))
        throw UsageError(k + " must be an integer");
      return py::int_(value).cast<long long>();
    };
    auto text = [&] {
      if (!py::isinstance<py::str>(value)) throw UsageError(k + " must be a string");
      return value.cast<std::string>();
    };
    if (k == "dim") a.dim = static_cast<int>(integer());
    else if (k == "surface") a.surface = value.cast<bool>();
    else if (k == "size") {
      if (py::isinstance<py::str>(value)) a.size = value.cast<std::string>();
      else {
        const double v = num();
        if (!(v > 0) || !std::isfinite(v)) throw UsageError("size must be a positive length or a percentage such as 2.5%");
        a.size = py::str(py::float_(v)).cast<std::string>();
      }
    } else if (k == "lambda_") a.lambda = num();
    else if (k == "tau") a.tau = num();
    else if (k == "boundary_weight") a.b = num();
    else if (k == "continuation") a.continuation = num();
    else if (k == "continuation_check") a.continuation_check = static_cast<int>(integer());
    else if (k == "continuation_tolerance") a.continuation_tolerance = num();
    else if (k == "c4") a.c4 = text();
    else if (k == "energy") a.energy = text();
    else if (k == "weights") a.weights = text();
    else if (k == "init") a.init = text();
    else if (k == "solver") a.solver = text();
    else if (k == "descent") a.descent = text();
    else if (k == "seed") {
      const long long s = integer();
      if (s < 0) throw UsageError("seed must be >= 0");
      a.seed = static_cast<std::uint64_t>(s);
    } else if (k == "feature_angle") a.feature_angle = num();
    else if (k == "constraints") a.constraints = py::str(py::module_::import("os").attr("fspath")(value)).cast<std::string>();
    else if (k == "threads") a.threads = static_cast<int>(integer());
    else if (k == "max_iterations") a.max_iterations = static_cast<int>(integer());
    else if (k == "tolerance") a.tolerance = num();
    else if (k == "window") a.window = static_cast<int>(integer());
    else if (k == "explore_iterations") a.explore_iterations = static_cast<int>(integer());
    else if (k == "settle_tolerance") a.settle_tolerance = num();
    else if (k == "momentum") a.momentum = num();
    else if (k == "inner_iterations") a.inner_iterations = static_cast<int>(integer());
    else if (k == "progress") {
      if (!value.is_none() && !PyCallable_Check(value.ptr())) throw UsageError("progress must be callable");
      a.progress = value;
    } else throw UsageError("unknown option '" + k + "'");
  }
  if (!a.progress) a.progress = py::none();
  return a;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "skewframe bindings (use the skewframe package)";
  m.attr("__version__") = SKEWFRAME_VERSION;
  skewframe::keep_freed_memory_for_reuse();

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const NumericalError& e) {
      PyErr_SetString(PyExc_ArithmeticError, (std::string("numerical failure: ") + e.what()).c_str());
    } catch (const OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  m.def("read_mesh", [](const py::object& path, const py::kwargs& kw) {
    Options a = options_from(kw);
    std::string input;
    RawMesh raw = read_input(path, py::none(), a, input);
    const bool three = is_3d(raw, a);
    {
      py::gil_scoped_release release;  // the command's checks, so that errors are the same
      if (three) (void)build_tet_mesh(raw);
      else (void)build_tri_mesh(raw);
    }
    py::array_t<std::int64_t> elements = three ? index_rows(raw.tets) : index_rows(raw.triangles);
    return py::make_tuple(vec3_rows(raw.points), elements);
  }, py::arg("path"));

  py::class_<Field, std::shared_ptr<Field>>(m, "Field")
      .def("__repr__", [](const Field& F) {
        const int n = F.three_d() ? F.r3().mesh.num_facets() : F.r2().mesh.num_facets();
        return "<skewframe.Field: " + std::to_string(F.three_d() ? 3 : 2) + "D, " + std::to_string(n) +
               (F.three_d() ? " tets" : " triangles") + ", E_s " + std::to_string(F.three_d() ? F.r3().mbo.final_energy : F.r2().mbo.final_energy) + ">";
      })
      .def_property_readonly("dim", [](const Field& F) { return F.three_d() ? 3 : 2; })
      .def_property_readonly("directions", &directions)
      .def_property_readonly("fixed", [](const Field& F) {
        return F.three_d() ? fixed_counts(F.r3().constraints.facets, F.r3().mesh.num_facets())
                           : fixed_counts(F.r2().constraints.facets, F.r2().mesh.num_facets());
      })
      .def_property_readonly("energy", [](const Field& F) {
        return F.three_d() ? F.r3().mbo.final_energy : F.r2().mbo.final_energy;
      })
      .def_property_readonly("initial_energy", [](const Field& F) {
        return F.three_d() ? F.r3().mbo.initial_energy : F.r2().mbo.initial_energy;
      })
      .def_property_readonly("energy_density", [](const Field& F) {
        const auto& e = F.three_d() ? F.r3().energy_density : F.r2().energy_density;
        return py::array_t<double>(py::ssize_t(e.size()), e.data());
      })
      .def_property_readonly("points", [](const Field& F) { return vec3_rows(mesh_points(F)); })
      .def_property_readonly("elements", [](const Field& F) {
        return F.three_d() ? index_rows(F.r3().mesh.tets) : index_rows(F.r2().mesh.triangles);
      })
      .def_property_readonly("point_ids", [](const Field& F) {
        const auto& r = F.three_d() ? F.r3().mesh.raw_vertex : F.r2().mesh.raw_vertex;
        py::array_t<std::int64_t> out(py::ssize_t(r.size()));
        auto o = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < r.size(); ++i) o(i) = r[i];
        return out;
      })
      .def_property_readonly("centroids", [](const Field& F) {
        std::vector<Vec3> c;
        if (F.three_d())
          for (int k = 0; k < F.r3().mesh.num_facets(); ++k) c.push_back(F.r3().mesh.centroid(k));
        else
          for (int t = 0; t < F.r2().mesh.num_facets(); ++t) c.push_back(F.r2().mesh.centroid3d(t));
        return vec3_rows(c);
      })
      .def_property_readonly("singularities", [](const Field& F) -> py::object {
        if (F.three_d()) return py::none();
        const FieldResult2D& R = F.r2();
        const auto& s = R.singularities;
        py::array_t<std::int64_t> vertex(py::ssize_t(s.size()));
        py::array_t<double> index(py::ssize_t(s.size()));
        py::array_t<bool> boundary(py::ssize_t(s.size()));
        std::vector<Vec3> pos;
        for (std::size_t i = 0; i < s.size(); ++i) {
          vertex.mutable_at(i) = R.mesh.raw_vertex[s[i].vertex];
          index.mutable_at(i) = s[i].index;
          boundary.mutable_at(i) = s[i].boundary;
          pos.push_back(singularity_point_3d(R.mesh, s[i]));
        }
        py::dict d;
        d["vertex"] = vertex;
        d["index"] = index;
        d["position"] = vec3_rows(pos);
        d["boundary"] = boundary;
        return d;
      })
      .def_property_readonly("singular_edges", [](const Field& F) -> py::object {
        if (!F.three_d()) return py::none();
        const FieldResult3D& R = F.r3();
        const auto& s = R.singular.edges;
        py::array_t<std::int64_t> vertices({py::ssize_t(s.size()), py::ssize_t(2)});
        py::array_t<std::int32_t> valence(py::ssize_t(s.size())), other_type(py::ssize_t(s.size()));
        auto v = vertices.mutable_unchecked<2>();
        for (std::size_t i = 0; i < s.size(); ++i) {
          const Seg& e = R.topo.edges[s[i].edge];
          v(i, 0) = R.mesh.raw_vertex[e[0]];
          v(i, 1) = R.mesh.raw_vertex[e[1]];
          valence.mutable_at(i) = static_cast<int>(s[i].kind);
          other_type.mutable_at(i) = static_cast<int>(s[i].other_type);
        }
        py::dict d;
        d["vertices"] = vertices;
        d["valence"] = valence;
        d["other_type"] = other_type;  // OtherEdgeType codes, as singular_edges.vtu
        return d;
      })
      .def_property_readonly("report", [](const Field& F) { return to_python(F.report); })
      .def("save", [](Field& F, const py::object& outdir, int png_size, bool vtu_ascii) {
        save(F, py::str(py::module_::import("os").attr("fspath")(outdir)).cast<std::string>(), png_size, vtu_ascii);
      }, py::arg("outdir"), py::kw_only(), py::arg("png_size") = 1600, py::arg("vtu_ascii") = false);

  m.def("field", [](const py::object& source, const py::object& elements, const py::kwargs& kw) {
    return compute(source, elements, options_from(kw));
  }, py::arg("source"), py::arg("elements") = py::none());

  m.def("quad", [](const py::object& source, const py::object& elements, py::object edge_length, const py::kwargs& kw) {
    Options a = options_from(kw);
    double h = 0;
    if (!edge_length.is_none()) {
      h = py::float_(edge_length).cast<double>();
      if (!std::isfinite(h) || !(h > 0)) throw UsageError("edge_length must be a positive length");
    }
    if (a.dim && *a.dim == 3) throw UsageError("quad meshing is 2D only (dim=3 given)");
    a.reject_tets = !a.dim;  // as `skewframe quad`: tets are an error unless dim=2 is given
    a.dim = 2;
    std::shared_ptr<Field> F = compute(source, elements, a);
    const FieldResult2D& R = F->r2();
    QuadOptions2D qo;
    qo.edge_length = h;
    qo.feature_edges = R.constraints.feature_edges;
    QuadResult2D Q;
    {
      py::gil_scoped_release release;
      Q = quad_mesh_or_fail(R.mesh.source, R.mesh, R.topo, R.field, R.constraints.corner_vertices, qo,
                            kMeshingMinElements, "edge_length", "size=");
    }
    const QuadMesh2D& M = Q.extraction.mesh;
    std::vector<Vec3> pts;
    for (int i = 0; i < M.num_vertices(); ++i) pts.push_back(M.point3d(i));
    std::vector<std::array<int, 4>> quads(M.quads.begin(), M.quads.end());
    const auto val = quad_valences(M);
    py::dict out;
    out["points"] = vec3_rows(pts);
    out["quads"] = index_rows(quads);
    out["valence"] = py::array_t<std::int32_t>(py::ssize_t(val.size()), val.data());
    nlohmann::json report = quad_report_json(Q, R.mesh.total_area());
    report["surface"] = R.mesh.is_surface();
    report["warnings"] = quad_mesh_warnings(Q, R.mesh.total_area(), static_cast<int>(R.singularities.size()));
    out["report"] = to_python(report);
    out["field"] = F;
    return out;
  }, py::arg("source"), py::arg("elements") = py::none(), py::kw_only(), py::arg("edge_length") = py::none());
}
