// The `skewframe quad` command: compute (or read, --field) the 2D frame field, then an
// all-quad mesh aligned with it (integer-grid map + iso-line extraction), and write
// quad.obj, quad.msh, quad.vtu, quad.png and report.json (with a `quad` section) through
// a staging folder. Field options are those of `skewframe field`.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "cli/field_command.h"

namespace skewframe::cli {

struct QuadArgs {
  FieldArgs field;
  double edge_length = 0;   // 0: 3 x the mean triangle edge length
  std::string field_file;   // field.txt of a previous run (INPUT is then its mesh.msh)
};

void add_quad_options(CLI::App* cmd, QuadArgs& a);

// Checks the options (UsageError), reads, computes and writes; returns 0. Throws the
// library's errors (report_exception maps them to exit codes).
int run_quad(QuadArgs a);

}  // namespace skewframe::cli
