// The skewframe command: parse, dispatch to a subcommand (field, batch), exit with a
// documented code (README "Bad input and exit codes"): 0 ok, 2 bad usage or parameter, 3 bad input (or
// unwritable output; batch: a model failed), 4 numerical failure, 1 internal error.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/batch_command.h"
#include "cli/field_command.h"
#include "cli/quad_command.h"
#include "skewframe/core/errors.h"

using namespace skewframe;

int main(int argc, char** argv) {
  CLI::App app{"skewframe: smooth non-orthogonal frame fields on triangle and tetrahedral meshes (Desobry et al.)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "skewframe 0.1.0");
  cli::FieldArgs a;
  auto* field = app.add_subcommand("field", "Compute a frame field (2D: planar triangle mesh; 3D: tet mesh) and write report.json, field.vtu, field.msh, field.txt, field.png and singularities.vtu (2D) / singular_edges.vtu, features.vtu (3D)");
  cli::add_field_options(field, a, true);
  cli::BatchArgs batch_args;
  auto* batch = app.add_subcommand("batch", "Compute the field of every mesh and model file in a folder, each into OUT/<name>/, and write OUT/summary.csv and OUT/summary.md; exit 3 when a model failed");
  cli::add_batch_options(batch, batch_args);
  cli::QuadArgs quad_args;
  auto* quad = app.add_subcommand("quad", "Compute the 2D field (or read it, --field) and an all-quad mesh aligned with it; write quad.obj, quad.msh, quad.vtu, quad.png and report.json");
  cli::add_quad_options(quad, quad_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "skewframe: %s (see skewframe --help)\n", e.what());
    return kExitUsage;
  }
  try {
    if (quad->parsed()) return cli::run_quad(quad_args);
    return batch->parsed() ? cli::run_batch(batch_args) : cli::run_field(a);
  } catch (...) {
    return cli::report_exception(std::current_exception());
  }
}
