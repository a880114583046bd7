// The `skewframe batch` command: the field of every mesh or model file directly in a
// folder, each into its own output folder, then summary.csv and summary.md (README
// "skewframe batch").
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "cli/field_command.h"
#include "cli/hex_command.h"
#include "cli/quad_command.h"

namespace skewframe::cli {

struct BatchArgs {
  std::string dir, output;
  FieldArgs field;  // every field option; input, output and quiet are set per model
  std::string command = "field";  // field | quad (hex: not implemented, a usage error)
  double edge_length = 0;         // --command quad: --edge-length
  int jobs = 1;                   // models run at once, each in its own process
  double timeout = 0;             // seconds per model (0: none); a model over it is stopped
};

// Registers DIR, -o OUT and every field option on a subcommand.
void add_batch_options(CLI::App* cmd, BatchArgs& a);

// Runs the field (or quad) command on each model of a.dir (sorted by name), each in a
// child process (a.jobs at once, each stopped by SIGTERM past a.timeout), keeping going
// past failures, and writes the summaries. Returns 0 when every model succeeded, 3 when one failed.
// Throws InputError (DIR missing, not a folder, without model files), OutputError (OUT
// or a summary cannot be written) and UsageError (a bad field option: the first model
// that reaches the check stops the batch).
int run_batch(const BatchArgs& a);

}  // namespace skewframe::cli
