// The `skewframe field` command: its options, their checks, and the run (read, compute
// in 2D or 3D, write every output through a staging folder). Shared by `batch`.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <exception>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/run_control.h"
#include "skewframe/field/pipeline_2d.h"
#include "skewframe/field/pipeline_3d.h"

namespace skewframe::cli {

struct FieldArgs {
  std::string input, output = "out";
  int dim = 0;
  bool surface = false;  // --surface: a model's boundary surface (its surfaces meshed by gmsh), 2D field on it
  std::string size;  // "" (default), an absolute length, or "P%" of the bounding box diagonal
  std::string c4 = "equivariant", energy = "ours", weights = "uniform", init;  // init "": the dimension's default
  std::string constraints;
  std::string solver;  // "": the dimension's default (2D manifold, 3D gauss-newton)
  std::string descent;  // "": the dimension's default (2D gauss-newton, 3D lbfgs)
  int threads = 0;  // 0: all cores
  std::uint64_t seed = 1;
  int png_px = 1600;
  bool quiet = false;
  bool vtu_ascii = false;  // --vtu-ascii: text VTK files instead of compressed binary
  bool force = false;              // replace a non-empty OUTDIR without report.json
  bool save_on_interrupt = false;  // SIGINT / SIGTERM while optimizing: write the best field so far
  bool history = false;            // per-iteration arrays in report.json
  // Unset: the dimension's default (2D: lambda 1.5, tau 0.5, b 10; 3D: 1, 1, 100).
  std::optional<double> lambda, tau, b;
  // The 3D continuation: the library's defaults (FieldOptions3D, pipeline_3d.h).
  double continuation = FieldOptions3D{}.continuation;
  int continuation_check = FieldOptions3D{}.continuation_check;
  double continuation_tolerance = FieldOptions3D{}.continuation_tolerance;
  FieldOptions2D opt;
};

// Which command the options are registered on: each lists only its own.
enum class OptionSet { Field, Batch, Quad, Hex };

// Registers the field options on a (sub)command; Field and Quad add the positional
// input and -o (batch supplies them itself); Quad leaves out the 3D-only ones.
void add_field_options(CLI::App* cmd, FieldArgs& a, OptionSet set);

// Progress lines, stage names and the interrupt's stop request on the optimizer.
std::shared_ptr<Progress> install_progress(MboOptions& m, const FieldArgs& a, int dim, long facets, bool continuation);

// The checks of lambda, tau, b and the feature angle the pipelines make, before any work.
void check_weights(const FieldArgs& a);

// The warnings of a finished field computation: degenerate frames, the iteration cap,
// a plateau stop, boundary constraints replaced by user ones (see run_control.h).
void field_warnings_2d(const FieldResult2D& R, const FieldArgs& a, Warnings& w);

// Element count, estimated time and size warnings before optimizing.
void announce_size(const FieldArgs& a, int dim, long facets, long vertices, double estimate_s, Warnings& w);

// The keys every report.json gets: version, command, started_at, warnings, interrupted;
// the iteration arrays unless --history.
void add_trace(nlohmann::json& report, const FieldArgs& a, const Warnings& w);

// The options shared by both dimensions and by `quad`, into a.opt: the named choices
// parsed, the iteration controls checked (UsageError) and the thread count set.
void apply_common_field_options(FieldArgs& a);

// The 2D options: a.opt (after apply_common_field_options) with the 2D coefficient
// forms and the lambda / tau / b given on the command line.
FieldOptions2D field_options_2d(FieldArgs& a);

// The 3D options: a.opt (after apply_common_field_options) with the 3D defaults of
// lambda, tau, b, the start and the solver unless given on the command line.
FieldOptions3D field_options_3d(const FieldArgs& a);

// The report's "parameters" of a field run.
nlohmann::json field_parameters_json(const FieldArgs& a, int dim, double lambda, const MboOptions& mbo, double feature_angle);

// Checks the option values (UsageError), reads, computes and writes; returns 0. Throws
// the library's errors.
int run_field(FieldArgs a);

// Prints the one-line message of the exception being handled and returns its exit code
// (README "Exit codes").
int report_exception(std::exception_ptr e);

}  // namespace skewframe::cli
