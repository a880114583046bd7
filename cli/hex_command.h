// The `skewframe hex` command: compute (or read, --field) the 3D frame field of a solid,
// then an all-hex mesh aligned with it (3D integer-grid map + lattice extraction), and
// write hex.mesh, hex.msh, hex.vtu, hex.png and report.json (with a `hex` section)
// through a staging folder; exit 4 and write nothing when no valid hex mesh results.
// Field options are those of `skewframe field` (3D).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "cli/field_command.h"

namespace skewframe::cli {

struct HexArgs {
  FieldArgs field;
  double edge_length = 0;   // 0: 3 x the mean tet edge length
  std::string field_file;   // field.txt of a previous run (INPUT is then its mesh.msh)
};

void add_hex_options(CLI::App* cmd, HexArgs& a);

// Checks the options (UsageError), reads, computes and writes; returns 0. Throws the
// library's errors (report_exception maps them to exit codes).
int run_hex(HexArgs a);

}  // namespace skewframe::cli
