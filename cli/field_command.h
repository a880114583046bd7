// The `skewframe field` command: its options, their checks, and the run (read, compute
// in 2D or 3D, write every output through a staging folder). Shared by `batch`.
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>

#include "skewframe/field/pipeline_2d.h"

namespace skewframe::cli {

struct FieldArgs {
  std::string input, output = "out";
  int dim = 0;
  std::string size;  // "" (default), an absolute length, or "P%" of the bounding box diagonal
  std::string c4 = "equivariant", energy = "ours", weights = "uniform", init;  // init "": the dimension's default
  std::string constraints;
  std::string solver;  // "": the dimension's default (2D manifold, 3D gauss-newton)
  int threads = 0;  // 0: all cores
  std::uint64_t seed = 1;
  int png_px = 1600;
  bool quiet = false;
  bool vtu_ascii = false;  // --vtu-ascii: text VTK files instead of compressed binary
  // Unset: the dimension's default (2D: lambda 1.5, tau 0.5, b 10; 3D: 1, 1, 100).
  std::optional<double> lambda, tau, b;
  double continuation = 0.3;
  FieldOptions2D opt;
};

// Registers the field options on a (sub)command; `with_input` adds the positional input
// and -o (batch supplies them itself).
void add_field_options(CLI::App* cmd, FieldArgs& a, bool with_input);

// The options shared by both dimensions and by `quad`, into a.opt: the named choices
// parsed, the iteration controls checked (UsageError), the thread count set, and the
// progress lines unless quiet.
void apply_common_field_options(FieldArgs& a);

// The 2D options: a.opt (after apply_common_field_options) with the 2D coefficient
// forms and the lambda / tau / b given on the command line.
FieldOptions2D field_options_2d(FieldArgs& a);

// Checks the option values (UsageError), reads, computes and writes; returns 0. Throws
// the library's errors.
int run_field(FieldArgs a);

// Prints the one-line message of the exception being handled and returns its exit code
// (README "Bad input and exit codes").
int report_exception(std::exception_ptr e);

}  // namespace skewframe::cli
