// The skewframe command: parse, dispatch to a subcommand (field, batch, quad, hex), exit with a
// documented code (README "Exit codes"): 0 ok, 2 bad usage or parameter, 3 bad input (or
// unwritable output; batch: a model failed), 4 numerical failure, 1 internal error,
// 130 / 143 interrupted by SIGINT / SIGTERM.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/batch_command.h"
#include "cli/field_command.h"
#include "cli/hex_command.h"
#include "cli/quad_command.h"
#include "cli/run_control.h"
#include "skewframe/core/allocator.h"
#include "skewframe/core/errors.h"

using namespace skewframe;

namespace {

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> d(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = d[0];
    d[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

// The long option names of a (sub)command, "--lambda" etc.
std::vector<std::string> option_names(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app->get_options()) {
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  }
  return names;
}

// "unknown option --lamda; did you mean --lambda?" for the first argument CLI11 did not
// expect, or "" when none is close.
std::string suggestion(const CLI::App* app, const std::vector<std::string>& extras) {
  for (const std::string& x : extras) {
    if (x.size() < 2 || x[0] != '-') continue;
    const std::string opt = x.substr(0, x.find('='));
    std::string best;
    std::size_t bd = 100;
    for (const std::string& n : option_names(app)) {
      const std::size_t d = edit_distance(opt, n);
      if (d < bd) { bd = d; best = n; }
    }
    if (!best.empty() && bd <= std::max<std::size_t>(2, opt.size() / 4))
      return "unknown option " + opt + "; did you mean " + best + "?";
    return "unknown option " + opt;
  }
  return "";
}

const CLI::App* parsed_subcommand(const CLI::App& app) {
  for (const CLI::App* s : app.get_subcommands()) return s;
  return &app;
}

}  // namespace

int main(int argc, char** argv) {
  // First, before any thread exists: every thread inherits the blocked signals.
  cli::start_signal_watch();
  cli::set_invocation(argc, argv);
  keep_freed_memory_for_reuse();
  CLI::App app{"skewframe: smooth non-orthogonal frame fields on triangle and tetrahedral meshes (Desobry et al.), and quad and hex meshes that follow them"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("skewframe ") + cli::version());
  app.footer(
      "Examples:\n"
      "  skewframe field data/plate.geo -o out/plate          2D field of a planar model\n"
      "  skewframe field data/bracket.geo -o out/bracket      3D field of a solid\n"
      "  skewframe field part.step --size 1.5% -o out/part    mesh a CAD file finer\n"
      "  skewframe quad data/plate.geo --edge-length 0.45 -o out/plate_quad\n"
      "  skewframe hex block.geo --edge-length 0.2 -o out/block_hex\n"
      "  skewframe batch models/ -o results --jobs 2 --timeout 600\n"
      "Each command: skewframe COMMAND --help. Exit codes: 0 ok, 2 bad usage, 3 bad input or output folder,\n"
      "4 numerical failure, 1 internal error, 130 / 143 interrupted (SIGINT / SIGTERM).");
  cli::FieldArgs a;
  auto* field = app.add_subcommand("field", "Compute a frame field (2D: planar triangle mesh; 3D: tet mesh) and write report.json, field.png, result.pvd (field.vtu, frames.vtp, features.vtu and singularities.vtu in 2D / singular_edges.vtu in 3D), field.msh (with field.msh.opt and frames.pos), mesh.msh and field.txt");
  cli::add_field_options(field, a, cli::OptionSet::Field);
  field->footer(
      "Examples:\n"
      "  skewframe field data/plate.geo -o out/plate                  2D, default lambda 1.5\n"
      "  skewframe field data/plate.geo --lambda 0.1 -o out/skewed     frames skew more\n"
      "  skewframe field data/bracket.geo --size 3% -o out/bracket     3D, coarser mesh\n"
      "  skewframe field mesh.msh --constraints c.txt --history -o out/run\n"
      "The output folder is replaced whole; Ctrl-C leaves nothing behind (--save-on-interrupt: the best field so far).");
  cli::BatchArgs batch_args;
  auto* batch = app.add_subcommand("batch", "Run the field (or quad, or hex) command on every mesh and model file in a folder, each into OUT/<name>/, and write OUT/summary.csv and OUT/summary.md; exit 3 when a model failed");
  cli::add_batch_options(batch, batch_args);
  batch->footer(
      "Examples:\n"
      "  skewframe batch models/ -o results                       field of each model, one after the other\n"
      "  skewframe batch models/ -o results --jobs 2 --timeout 300 --lambda 1\n"
      "  skewframe batch plates/ -o quads --command quad");
  cli::QuadArgs quad_args;
  auto* quad = app.add_subcommand("quad", "Compute the 2D field (or read it, --field) and an all-quad mesh aligned with it; write quad.obj, quad.msh, quad.vtu, quad.png and report.json (planar domains and curved surfaces; a volume model with --surface)");
  cli::add_quad_options(quad, quad_args);
  quad->footer(
      "Examples:\n"
      "  skewframe quad data/plate.geo -o out/plate_quad                     edge length: 3 x the mean triangle edge\n"
      "  skewframe quad data/plate.geo --edge-length 0.45 -o out/plate_quad\n"
      "  skewframe quad out/plate/mesh.msh --field out/plate/field.txt -o out/plate_quad   reuse a field run\n"
      "Volumes are not quad meshed: for a solid use skewframe field.");
  cli::HexArgs hex_args;
  auto* hex = app.add_subcommand("hex", "Compute the 3D field of a solid (or read it, --field) and an all-hex mesh aligned with it; write hex.mesh (MEDIT), hex.msh, hex.vtu, hex.png and report.json; exit 4 and write nothing when no valid hex mesh results");
  cli::add_hex_options(hex, hex_args);
  hex->footer(
      "Examples:\n"
      "  skewframe hex block.geo --size 0.1 --edge-length 0.2 -o out/block_hex\n"
      "  skewframe hex block.geo --lambda 100 -o out/block_hex_orthogonal       a nearly orthogonal field\n"
      "  skewframe hex out/block/mesh.msh --field out/block/field.txt -o out/block_hex   reuse a field run\n"
      "Exit 4 (nothing written): the parametrization flips tets (sizes 0.85 H to 1.15 H are tried) or the hexes\n"
      "fail the checks (a corner with scaled Jacobian <= 0, volume off by more than 1%, a boundary vertex off the surface).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    const CLI::App* sub = parsed_subcommand(app);
    std::vector<std::string> extras = sub->remaining();
    if (extras.empty()) {  // from the message: "The following argument was not expected: --lamda"
      const std::string m = e.what();
      std::size_t p = m.find(": ");
      if (p != std::string::npos) {
        for (std::size_t q = p + 2; q < m.size();) {
          std::size_t r = m.find(' ', q);
          if (r == std::string::npos) r = m.size();
          extras.push_back(m.substr(q, r - q));
          q = r + 1;
        }
      }
    }
    const std::string s = suggestion(sub, extras);
    const std::string name = sub == &app ? "skewframe" : "skewframe " + sub->get_name();
    if (!s.empty()) std::fprintf(stderr, "skewframe: %s (see %s --help)\n", s.c_str(), name.c_str());
    else std::fprintf(stderr, "skewframe: %s (see %s --help)\n", e.what(), name.c_str());
    return kExitUsage;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "skewframe: %s (see skewframe --help)\n", e.what());
    return kExitUsage;
  }
  try {
    if (quad->parsed()) return cli::run_quad(quad_args);
    if (hex->parsed()) return cli::run_hex(hex_args);
    return batch->parsed() ? cli::run_batch(batch_args) : cli::run_field(a);
  } catch (...) {
    return cli::report_exception(std::current_exception());
  }
}
